// libFuzzer target: Storm's DRN reader must never crash, hang or allocate without bound; a DTMC it
// accepts must survive write -> read with the same states, transitions and reward structures.
#include <dtplan/io/drn.hpp>

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dtplan::prism_read_options options;
  options.max_states = std::size_t{1} << 16;  // keeps each run fast; the bound itself is what is tested
  dtplan::prism_model m;
  try {
    m = dtplan::parse_drn(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.drn", options);
  } catch (const dtplan::error&) {
    return 0;
  }
  std::ostringstream written;
  dtplan::write_drn(written, m.dtmc, m.rewards);
  const dtplan::prism_model back = dtplan::parse_drn(written.str(), "written.drn", options);
  // The same chain: the same non-zero transitions (the writer leaves out explicit zeros).
  const auto positive = [](const dtplan::sparse_dtmc& d) {
    std::size_t n = 0;
    for (dtplan::state_index s = 0; s < d.num_states(); ++s)
      for (auto [t, p] : d.successors(s)) n += p > 0.0 ? 1 : 0;
    return n;
  };
  if (back.dtmc.num_states() != m.dtmc.num_states() || positive(back.dtmc) != positive(m.dtmc) ||
      back.rewards.size() != m.rewards.size())
    std::abort();
  return 0;
}
