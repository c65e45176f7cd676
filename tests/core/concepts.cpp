// Every concept has an archetype that models it and a near miss that does not.
#include <dtplan/concepts.hpp>
#include <dtplan/model.hpp>
#include <dtplan/discretise.hpp>

#include <doctest/doctest.h>

#include <array>
#include <vector>

namespace archetype {
using namespace dtplan;

struct distribution {
  std::size_t size() const { return 1; }
  std::uint32_t index(std::size_t) const { return 0; }
  real probability(std::size_t) const { return 1.0; }
  const weighted_index* begin() const { return &entry; }
  const weighted_index* end() const { return &entry + 1; }
  weighted_index entry{0, 1.0};
};
struct distribution_without_iteration {
  std::size_t size() const { return 1; }
  std::uint32_t index(std::size_t) const { return 0; }
  real probability(std::size_t) const { return 1.0; }
};

struct mdp {
  std::size_t num_states() const { return 1; }
  std::size_t num_actions() const { return 1; }
  real discount() const { return 0.9; }
  real reward(state_index, action_index) const { return 0.0; }
  distribution transition(state_index, action_index) const { return {}; }
  state_index initial_state() const { return 0; }
};
struct mdp_without_discount {
  std::size_t num_states() const { return 1; }
  std::size_t num_actions() const { return 1; }
  real reward(state_index, action_index) const { return 0.0; }
  distribution transition(state_index, action_index) const { return {}; }
  state_index initial_state() const { return 0; }
};
struct mdp_with_dense_rows : mdp {  // a transition that is not a Distribution
  std::vector<real> transition(state_index, action_index) const { return {1.0}; }
};
struct tabular_mdp : mdp {
  std::span<const nnz_index> row_offsets() const { return {}; }
  std::span<const state_index> columns() const { return {}; }
  std::span<const real> probabilities() const { return {}; }
  std::span<const real> rewards() const { return {}; }
  distribution initial_distribution() const { return {}; }
};
struct pomdp : mdp {
  std::size_t num_observations() const { return 1; }
  distribution observation(action_index, state_index) const { return {}; }
  distribution initial_belief() const { return {}; }
};
struct pomdp_without_belief : mdp {
  std::size_t num_observations() const { return 1; }
  distribution observation(action_index, state_index) const { return {}; }
};
struct dtmc {
  std::size_t num_states() const { return 1; }
  distribution successors(state_index) const { return {}; }
  distribution initial_distribution() const { return {}; }
  bool has_label(std::string_view) const { return false; }
  const state_set& label(std::string_view) const { return set; }
  std::span<const real> state_rewards() const { return {}; }
  state_set set{1};
};
struct dtmc_without_labels {
  std::size_t num_states() const { return 1; }
  distribution successors(state_index) const { return {}; }
  distribution initial_distribution() const { return {}; }
  std::span<const real> state_rewards() const { return {}; }
};
struct discretiser {
  using point_type = std::array<real, 2>;
  std::size_t size() const { return 1; }
  bool contains(const point_type&) const { return true; }
  std::size_t index(const point_type&) const { return 0; }
  point_type representative(std::size_t) const { return {}; }
};
struct discretiser_without_point_type {
  std::size_t size() const { return 1; }
};
struct trajectory {
  using point_type = std::array<real, 3>;
  std::size_t num_samples() const { return 10; }
  point_type position(std::size_t) const { return {}; }
};
struct trajectory_without_samples {
  using point_type = std::array<real, 3>;
  point_type position(std::size_t) const { return {}; }
};
struct noise {
  std::vector<offset_weight> offsets() const { return {{0, 1.0}}; }
  real sample(std::mt19937_64&) const { return 0.0; }
};
struct noise_with_int_offsets {
  std::vector<int> offsets() const { return {0}; }
  real sample(std::mt19937_64&) const { return 0.0; }
};
struct controller {
  using state_type = std::size_t;
  using action_type = std::size_t;
  sparse_distribution apply(std::size_t, std::size_t) const { return sparse_distribution::point(0); }
};
struct controller_returning_index {
  using state_type = std::size_t;
  using action_type = std::size_t;
  std::size_t apply(std::size_t, std::size_t) const { return 0; }
};
struct reward {
  real operator()(int, int, int) const { return 0.0; }
};
struct reward_without_next_state {
  real operator()(int, int) const { return 0.0; }
};
struct policy {};
action_index action(const policy&, state_index) { return 0; }
struct not_a_policy {};
}  // namespace archetype

using namespace dtplan;
static_assert(Distribution<archetype::distribution>);
static_assert(Distribution<sparse_distribution>);
static_assert(Distribution<sparse_row_view>);
static_assert(!Distribution<archetype::distribution_without_iteration>);
static_assert(!Distribution<std::vector<real>>);

static_assert(Mdp<archetype::mdp>);
static_assert(!Mdp<archetype::mdp_without_discount>);
static_assert(!Mdp<archetype::mdp_with_dense_rows>);
static_assert(TabularMdp<archetype::tabular_mdp>);
static_assert(!TabularMdp<archetype::mdp>);
static_assert(Pomdp<archetype::pomdp>);
static_assert(!Pomdp<archetype::pomdp_without_belief>);
static_assert(!Pomdp<archetype::mdp>);
static_assert(Dtmc<archetype::dtmc>);
static_assert(!Dtmc<archetype::dtmc_without_labels>);
static_assert(!Dtmc<archetype::mdp>);

static_assert(TabularMdp<sparse_mdp> && !Pomdp<sparse_mdp>);
static_assert(TabularPomdp<sparse_pomdp>);
static_assert(TabularDtmc<sparse_dtmc> && !Mdp<sparse_dtmc>);

static_assert(Discretiser<archetype::discretiser>);
static_assert(Discretiser<uniform_grid<3>>);
static_assert(!Discretiser<archetype::discretiser_without_point_type>);
static_assert(Trajectory<archetype::trajectory>);
static_assert(!Trajectory<archetype::trajectory_without_samples>);
static_assert(Noise<archetype::noise>);
static_assert(!Noise<archetype::noise_with_int_offsets>);
static_assert(Controller<archetype::controller>);
static_assert(!Controller<archetype::controller_returning_index>);
static_assert(Reward<archetype::reward, int, int>);
static_assert(!Reward<archetype::reward_without_next_state, int, int>);
static_assert(PolicyFor<archetype::policy, state_index>);
static_assert(!PolicyFor<archetype::not_a_policy, state_index>);

TEST_CASE("concept archetypes are checked at compile time") {
  // The static_asserts above are the test; this case makes the suite report it ran.
  CHECK(Mdp<archetype::mdp>);
  CHECK_FALSE(Mdp<archetype::mdp_without_discount>);
}
