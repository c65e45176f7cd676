#pragma once
/// \file
/// Module header: sparse distributions, errors, stop criteria, progress, state sets.
#include <dtplan/core/error.hpp>
#include <dtplan/core/labels.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/core/solver_status.hpp>
#include <dtplan/core/sparse_distribution.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/core/stop_criteria.hpp>
