#pragma once
/// \file
/// Umbrella header: all of dtplan's public modules.
#include <dtplan/concepts.hpp>
#include <dtplan/core.hpp>
#include <dtplan/discretise.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/model.hpp>
#include <dtplan/policy.hpp>
#include <dtplan/space.hpp>
