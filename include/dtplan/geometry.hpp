#pragma once
/// \file
/// Module header: convex shapes on libccd, signed distance, penetration, the arms as shapes.
#include <dtplan/geometry/arm_shapes.hpp>
#include <dtplan/geometry/distance.hpp>
#include <dtplan/geometry/human_forearm.hpp>
#include <dtplan/geometry/min_distance.hpp>
#include <dtplan/geometry/penetration.hpp>
#include <dtplan/geometry/shape.hpp>
