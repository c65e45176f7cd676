#pragma once
/// \file
/// Module header: reward terms (distance cost, unsafe penalty, goal bonus), their weighted sum, and the state-reward scheme.
#include <dtplan/reward/distance_cost.hpp>
#include <dtplan/reward/goal_bonus.hpp>
#include <dtplan/reward/norm.hpp>
#include <dtplan/reward/state_reward.hpp>
#include <dtplan/reward/unsafe_penalty.hpp>
#include <dtplan/reward/weighted_sum.hpp>
