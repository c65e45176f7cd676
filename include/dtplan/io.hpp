#pragma once
/// \file
/// Module header of io/: model and policy files.
#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/controller_dot.hpp>
#include <dtplan/io/drn.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/io/read_model.hpp>
#include <dtplan/io/state_labels.hpp>
