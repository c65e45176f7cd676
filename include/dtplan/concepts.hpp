#pragma once
/// \file
/// Module header: every concept of dtplan.
#include <dtplan/concepts/controller.hpp>
#include <dtplan/concepts/discretiser.hpp>
#include <dtplan/concepts/distribution.hpp>
#include <dtplan/concepts/dtmc.hpp>
#include <dtplan/concepts/mdp.hpp>
#include <dtplan/concepts/policy.hpp>
#include <dtplan/concepts/pomdp.hpp>
#include <dtplan/concepts/reward.hpp>
#include <dtplan/concepts/trajectory.hpp>
