#pragma once
/// \file
/// Module header: the catch task of the paper (components, defaults, the static-ball POMDP).
#include <dtplan/problems/authors_protocol.hpp>
#include <dtplan/problems/catch_labels.hpp>
#include <dtplan/problems/catch_task.hpp>
#include <dtplan/problems/forearm_cylinder.hpp>
#include <dtplan/problems/icub_task.hpp>
#include <dtplan/problems/paper_task.hpp>
#include <dtplan/problems/static_ball.hpp>
