#pragma once
/// \file
/// Module header: explicit models (sparse_mdp, sparse_pomdp, sparse_dtmc), their builders, check_model.
#include <dtplan/model/check_model.hpp>
#include <dtplan/model/model_metadata.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>
