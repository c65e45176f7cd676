#pragma once
/// \file
/// Module header: the MPI back end (built and usable only with MPI; CMake option DTPLAN_WITH_MPI, target
/// dtplan::distributed). Block-partitioned explicit or generated models with a halo exchange, Jacobi
/// value iteration with McQueen's bounds, DTMC checking by interval iteration with distributed prob0/prob1.
#include <dtplan/distributed/check.hpp>
#include <dtplan/distributed/communicator.hpp>
#include <dtplan/distributed/halo.hpp>
#include <dtplan/distributed/local_model.hpp>
#include <dtplan/distributed/precompute.hpp>
#include <dtplan/distributed/value_iteration.hpp>
