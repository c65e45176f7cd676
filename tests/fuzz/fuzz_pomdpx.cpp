// libFuzzer target: the POMDPX reader (Boost.PropertyTree's XML parser underneath) must never crash,
// hang or allocate without bound; anything it accepts must survive write -> read with the same sizes.
#include <dtplan/io/pomdpx.hpp>

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dtplan::cassandra_options options;
  options.max_entries = std::size_t{1} << 16;
  dtplan::sparse_pomdp m;
  try {
    m = dtplan::parse_pomdpx(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz", options);
  } catch (const dtplan::error&) {
    return 0;
  }
  std::ostringstream out;
  dtplan::write_pomdpx(m, out);
  options.max_entries = std::size_t{1} << 24;
  const auto back = dtplan::parse_pomdpx(out.str(), "written", options);
  if (back.num_states() != m.num_states() || back.num_actions() != m.num_actions() ||
      back.num_observations() != m.num_observations() || back.num_transitions() != m.num_transitions() ||
      back.num_observation_entries() != m.num_observation_entries())
    std::abort();
  return 0;
}
