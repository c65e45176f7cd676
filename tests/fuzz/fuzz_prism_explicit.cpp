// libFuzzer target: PRISM's explicit files. The input is a .tra text, optionally followed by a
// .lab, .srew, .trew and .sta text, each after a line "====". None may crash, hang or allocate
// without bound; a chain the .tra reader accepts must survive write -> read unchanged.
#include <dtplan/io/prism.hpp>

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace {
std::vector<std::string_view> parts(std::string_view text) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t cut = text.find("\n====\n");
    if (cut == std::string_view::npos || out.size() == 4) break;
    out.push_back(text.substr(0, cut));
    text.remove_prefix(cut + 6);
  }
  out.push_back(text);
  return out;
}

template <class F>
void diagnosed(F&& f) {
  try {
    f();
  } catch (const dtplan::error&) {  // a diagnosed bad input: fine
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto files = parts(std::string_view(reinterpret_cast<const char*>(data), size));
  dtplan::prism_read_options options;
  options.max_states = std::size_t{1} << 16;  // keeps each run fast; the bound itself is what is tested
  options.max_transitions = std::size_t{1} << 18;
  dtplan::sparse_dtmc chain;
  try {
    chain = dtplan::parse_prism_tra(files[0], "fuzz.tra", options);
  } catch (const dtplan::error&) {
    return 0;
  }
  std::ostringstream written;
  dtplan::write_prism_tra(written, chain);
  const dtplan::sparse_dtmc back = dtplan::parse_prism_tra(written.str(), "written.tra", options);
  // The same chain: the same non-zero transitions (the writer leaves out explicit zeros, as PRISM does).
  if (back.num_states() != chain.num_states()) std::abort();
  for (dtplan::state_index s = 0; s < chain.num_states(); ++s) {
    std::vector<std::pair<dtplan::state_index, dtplan::real>> a, b;
    for (auto [t, p] : chain.successors(s))
      if (p > 0.0) a.emplace_back(t, p);
    for (auto [t, p] : back.successors(s)) b.emplace_back(t, p);
    if (a != b) std::abort();  // shortest round-trip decimals: exact
  }
  if (files.size() > 1) diagnosed([&] { (void)dtplan::parse_prism_lab(files[1], "fuzz.lab", chain.num_states()); });
  if (files.size() > 2) diagnosed([&] { (void)dtplan::parse_prism_srew(files[2], "fuzz.srew", chain.num_states()); });
  if (files.size() > 3) diagnosed([&] { (void)dtplan::parse_prism_trew(files[3], "fuzz.trew", chain); });
  if (files.size() > 4)
    diagnosed([&] {
      std::vector<std::string> variables;
      std::vector<std::int64_t> valuations;
      dtplan::parse_prism_sta(files[4], "fuzz.sta", chain.num_states(), variables, valuations);
    });
  return 0;
}
