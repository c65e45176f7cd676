#pragma once
/// \file
/// Module header: policies.
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/policy/finite_state_controller.hpp>
#include <dtplan/policy/tabular_policy.hpp>
