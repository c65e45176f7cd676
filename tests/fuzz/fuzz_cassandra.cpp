// libFuzzer target: the Cassandra .pomdp/.mdp reader must never crash, hang or allocate without
// bound; anything it accepts must survive write -> read with the same sizes and non-zeros.
#include <dtplan/io/cassandra.hpp>

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string_view>

namespace {
template <class M>
void round_trip(const M& m) {
  std::ostringstream out;
  if constexpr (std::is_same_v<M, dtplan::sparse_pomdp>) dtplan::write_pomdp(m, out);
  else dtplan::write_mdp(m, out);
  dtplan::cassandra_options options;
  options.max_entries = std::size_t{1} << 24;
  const auto back = std::get<M>(dtplan::parse_cassandra(out.str(), "written", options).model);
  if (back.num_states() != m.num_states() || back.num_actions() != m.num_actions() ||
      back.num_transitions() != m.num_transitions())
    std::abort();
  if constexpr (std::is_same_v<M, dtplan::sparse_pomdp>)
    if (back.num_observation_entries() != m.num_observation_entries()) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dtplan::cassandra_options options;
  options.max_entries = std::size_t{1} << 16;  // keeps each run fast; the bound itself is what is tested
  dtplan::cassandra_model m;
  try {
    m = dtplan::parse_cassandra(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz", options);
  } catch (const dtplan::error&) {
    return 0;  // a diagnosed bad input: fine
  }
  std::visit([](const auto& model) { round_trip(model); }, m.model);
  return 0;
}
