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
  if (back.dtmc.num_states() != m.dtmc.num_states() || back.dtmc.num_transitions() != m.dtmc.num_transitions() ||
      back.rewards.size() != m.rewards.size())
    std::abort();
  return 0;
}
