// libFuzzer target: the PCTL parser must never crash or recurse without bound; a property it
// accepts, printed back, must parse to the same printed text.
#include <dtplan/verify/pctl_parser.hpp>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;  // properties are short; longer inputs only slow the search
  dtplan::pctl::property p;
  try {
    p = dtplan::pctl::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
  } catch (const dtplan::error&) {
    return 0;
  }
  const std::string printed = dtplan::pctl::to_string(p);
  const std::string again = dtplan::pctl::to_string(dtplan::pctl::parse(printed, "printed"));
  if (again != printed) std::abort();
  return 0;
}
