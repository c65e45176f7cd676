#pragma once
/// \file
/// Module header: policies.
#include <dtplan/policy/tabular_policy.hpp>
