#pragma once
/// \file
/// Module header: how the object moves (line, ellipse, polyline trajectories; noise models).
#include <dtplan/trajectory/ellipse_trajectory.hpp>
#include <dtplan/trajectory/gaussian_neighbours.hpp>
#include <dtplan/trajectory/line_trajectory.hpp>
#include <dtplan/trajectory/polyline_trajectory.hpp>
