#pragma once
/// \file
/// Module header: how the agent executes an action (ideal grid moves, Cartesian control of a chain).
#include <dtplan/controller/cartesian_controller.hpp>
#include <dtplan/controller/ideal_controller.hpp>
