// libFuzzer target: the POMDPX reader (Boost.PropertyTree's XML parser underneath) must never crash,
// hang or allocate without bound; anything it accepts must survive write -> read with the same sizes, and
// its factored document must write back to a document that reads and flattens to the same model sizes.
#include <dtplan/io/pomdpx.hpp>

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dtplan::cassandra_options options;
  options.max_entries = std::size_t{1} << 16;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  dtplan::sparse_pomdp m;
  try {
    m = dtplan::parse_pomdpx(text, "fuzz", options);
  } catch (const dtplan::error&) {
    return 0;
  }
  // The factored path: a file that flattens also reads as a document; written back (unless the writer
  // refuses a name it cannot write, with an error), it reads again and flattens to the same sizes.
  const auto doc = dtplan::parse_factored_pomdpx(text, "fuzz", options);
  std::ostringstream factored;
  bool written = true;
  try {
    dtplan::write_pomdpx(doc, factored);
  } catch (const dtplan::error&) {
    written = false;
  }
  if (written) {
    const auto again = dtplan::flatten_pomdpx(dtplan::parse_factored_pomdpx(factored.str(), "factored", options));
    if (again.num_states() != m.num_states() || again.num_actions() != m.num_actions() ||
        again.num_observations() != m.num_observations() || again.num_transitions() != m.num_transitions() ||
        again.num_observation_entries() != m.num_observation_entries())
      std::abort();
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
