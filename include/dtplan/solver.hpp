#pragma once
/// \file
/// Module header: solvers. MDPs: value iteration (Jacobi, Gauss–Seidel; over a compact float copy), topological value
/// iteration, policy iteration (modified, exact), finite-horizon backward induction.
#include <dtplan/solver/absorption.hpp>
#include <dtplan/solver/bellman.hpp>
#include <dtplan/solver/compact_value_iteration.hpp>
#include <dtplan/solver/finite_horizon.hpp>
#include <dtplan/solver/mdp_solution.hpp>
#include <dtplan/solver/policy_evaluation.hpp>
#include <dtplan/solver/policy_iteration.hpp>
#include <dtplan/solver/successor_graph.hpp>
#include <dtplan/solver/topological_value_iteration.hpp>
#include <dtplan/solver/value_iteration.hpp>
// POMDPs: beliefs, bounds (blind, QMDP, FIB, sawtooth), SARSOP-like point-based solver, PBVI, Perseus, POMCP, evaluation.
#include <dtplan/solver/belief.hpp>
#include <dtplan/solver/pbvi.hpp>
#include <dtplan/solver/point_based_backup.hpp>
#include <dtplan/solver/point_based_result.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>
#include <dtplan/solver/pomcp.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>
#include <dtplan/solver/sarsop.hpp>
#include <dtplan/solver/sawtooth_bound.hpp>
#include <dtplan/solver/undiscounted_pomdp.hpp>
