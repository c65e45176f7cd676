#pragma once
// Writing a DTMC (a sparse_dtmc or a policy-induced chain) in the format its file name names.
#include <dtplan/core/error.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/drn.hpp>
#include <dtplan/io/prism.hpp>

#include <filesystem>
#include <fstream>
#include <span>
#include <string>

namespace dtplan::python {

inline std::ofstream open_output(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out)
    throw error({.message = "cannot write " + path.string(), .hint = "check that the directory exists and is writable"});
  return out;
}

/// .drn (Storm), .tra with its .lab beside it (PRISM explicit), or .pm (PRISM language).
template <class D>
void write_chain(const D& chain, const std::filesystem::path& path, std::span<const prism_reward_structure> rewards) {
  const std::string ext = io_detail::lower_extension(path);
  if (ext == ".drn") {
    auto out = open_output(path);
    write_drn(out, chain, rewards);
  } else if (ext == ".tra") {
    {
      auto out = open_output(path);
      write_prism_tra(out, chain);
    }
    std::filesystem::path lab = path;
    auto out = open_output(lab.replace_extension(".lab"));
    write_prism_lab(out, chain);
  } else if (ext == ".pm") {
    auto out = open_output(path);
    write_prism_pm(out, chain, "dtplan_chain",
                   rewards.empty() ? std::span<const real>() : std::span<const real>(rewards[0].state_rewards));
  } else {
    throw error({.message = "cannot tell the format of " + path.string(),
                 .expected = "a DTMC file name ending in .drn, .tra (with .lab beside it) or .pm", .found = ext});
  }
}

/// Writes `model` when it is an InducedDtmc (verify.cpp) and says whether it was one.
bool write_if_induced(const pybind11::object& model, const std::filesystem::path& path);

}  // namespace dtplan::python
