#pragma once
/// \file
/// Module header: the continuous-space policy simulator (the paper's Policy Simulator with its
/// Agent and Object Controllers), Monte-Carlo statistics and traces.
#include <dtplan/sim/agent_pose.hpp>
#include <dtplan/sim/grid_agent.hpp>
#include <dtplan/sim/icub_agent.hpp>
#include <dtplan/sim/policy_simulator.hpp>
#include <dtplan/sim/sim_statistics.hpp>
#include <dtplan/sim/trace_csv.hpp>
