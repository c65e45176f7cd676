#pragma once
/// \file
/// Module header: solvers. MDPs: value iteration (Jacobi, Gauss–Seidel), topological value
/// iteration, policy iteration, finite-horizon backward induction.
#include <dtplan/solver/absorption.hpp>
#include <dtplan/solver/bellman.hpp>
#include <dtplan/solver/mdp_solution.hpp>
#include <dtplan/solver/policy_evaluation.hpp>
#include <dtplan/solver/value_iteration.hpp>
