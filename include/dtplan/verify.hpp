#pragma once
/// \file
/// Module header of verify/: the policy-induced DTMC (a Boost.Graph adapter), PCTL
/// formulas and their parser, prob0/prob1, and checking with sound error bounds (the numerical
/// engines in verify/engine/, behind engine/fixpoint_system.hpp).
#include <dtplan/verify/belief_exploration.hpp>
#include <dtplan/verify/check.hpp>
#include <dtplan/verify/check_result.hpp>
#include <dtplan/verify/check_policy.hpp>
#include <dtplan/verify/controller_product.hpp>
#include <dtplan/verify/dtmc_graph.hpp>
#include <dtplan/verify/induced_dtmc.hpp>
#include <dtplan/verify/min_risk.hpp>
#include <dtplan/verify/path_enumerator.hpp>
#include <dtplan/verify/pctl.hpp>
#include <dtplan/verify/pctl_parser.hpp>
#include <dtplan/verify/policy_graph.hpp>
#include <dtplan/verify/precompute.hpp>
#include <dtplan/verify/constrained.hpp>
#include <dtplan/verify/counterexample.hpp>
#include <dtplan/verify/repair.hpp>
