#pragma once
// Writing a DTMC (a sparse_dtmc or a policy-induced chain) in the format its file name names.
#include <dtplan/core/error.hpp>
#include <dtplan/io/atomic_file.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/drn.hpp>
#include <dtplan/io/prism.hpp>

#include <filesystem>
#include <span>
#include <string>

namespace dtplan::python {

/// .drn (Storm), .tra with its .lab beside it (PRISM explicit), or .pm (PRISM language); each file
/// whole or not at all (atomic_ofstream, as the library's own writers).
template <class D>
void write_chain(const D& chain, const std::filesystem::path& path, std::span<const prism_reward_structure> rewards) {
  const std::string ext = io_detail::lower_extension(path);
  if (ext == ".drn") {
    atomic_ofstream out(path);
    write_drn(out, chain, rewards);
    out.commit();
  } else if (ext == ".tra") {
    atomic_ofstream tra(path);
    write_prism_tra(tra, chain);
    std::filesystem::path lab_path = path;
    atomic_ofstream lab(lab_path.replace_extension(".lab"));
    write_prism_lab(lab, chain);
    tra.commit();
    lab.commit();
  } else if (ext == ".pm") {
    atomic_ofstream out(path);
    write_prism_pm(out, chain, "dtplan_chain",
                   rewards.empty() ? std::span<const real>() : std::span<const real>(rewards[0].state_rewards));
    out.commit();
  } else {
    throw error({.message = "cannot tell the format of " + path.string(),
                 .expected = "a DTMC file name ending in .drn, .tra (with .lab beside it) or .pm", .found = ext});
  }
}

/// Writes `model` when it is an InducedDtmc (verify.cpp) and says whether it was one.
bool write_if_induced(const pybind11::object& model, const std::filesystem::path& path);

}  // namespace dtplan::python
