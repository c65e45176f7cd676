#pragma once
/// \file
/// Module header: explicit models (sparse_mdp, sparse_pomdp, sparse_dtmc), their builders, check_model;
/// composed tasks (mdp<Config>, pomdp<Config>), materialise and learn.
#include <dtplan/model/check_model.hpp>
#include <dtplan/model/compact_mdp.hpp>
#include <dtplan/model/human_model.hpp>
#include <dtplan/model/learn.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/model/model_metadata.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/small_distribution.hpp>
#include <dtplan/model/sparse_pomdp.hpp>
#include <dtplan/model/task_layout.hpp>
#include <dtplan/model/task_mdp.hpp>
#include <dtplan/model/task_pomdp.hpp>
#include <dtplan/model/task_state.hpp>
#include <dtplan/model/unroll_horizon.hpp>
