#pragma once
/// \file
/// Index and scalar aliases shared by every room.
///
/// Indices are 32-bit unsigned: the largest models dtplan targets (tens of
/// millions of states, 16 actions, a few hundred observations) fit, and halving
/// the index width halves the bandwidth of the CSR column arrays that the
/// solvers stream. Offsets into non-zero arrays are `std::size_t` (`nnz_index`),
/// because a model with 2^32 states-actions fits in memory long before its
/// non-zeros do.
#include <cstddef>
#include <cstdint>

namespace dtplan {

using state_index = std::uint32_t;        ///< a state of an MDP, POMDP or DTMC
using action_index = std::uint32_t;       ///< an action (a choice of the agent)
using observation_index = std::uint32_t;  ///< an observation of a POMDP
using nnz_index = std::size_t;            ///< an offset into the non-zero arrays of a sparse table
using real = double;                      ///< probabilities, rewards and values

class sparse_distribution;
class sparse_mdp;
class sparse_pomdp;
class sparse_dtmc;
class state_set;

}  // namespace dtplan
