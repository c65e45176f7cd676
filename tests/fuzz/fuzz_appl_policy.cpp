// libFuzzer target: the APPL .policy reader must never crash, hang or allocate without bound; a
// policy it accepts must survive write -> read with the same vectors.
#include <dtplan/io/appl_policy.hpp>

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dtplan::appl_policy_read_options options;
  options.max_entries = std::size_t{1} << 16;  // keeps each run fast; the bound itself is what is tested
  dtplan::alpha_vector_policy p;
  try {
    p = dtplan::parse_appl_policy(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.policy", options);
  } catch (const dtplan::error&) {
    return 0;
  }
  std::ostringstream written;
  dtplan::write_appl_policy(p, written);
  const dtplan::alpha_vector_policy back = dtplan::parse_appl_policy(written.str(), "written.policy", options);
  if (back.vectors().size() != p.vectors().size()) std::abort();
  for (std::size_t i = 0; i < p.vectors().size(); ++i)
    if (back.vectors()[i].values != p.vectors()[i].values || back.vectors()[i].action != p.vectors()[i].action)
      std::abort();
  return 0;
}
