#pragma once
/// \file
/// `read_model(path)`: reads any model file dtplan knows, choosing the reader by extension and content;
/// `read_model_with_slices` and `read_appl_policy_for`: a POMDPX model with its observed variables' slices, and
/// an APPL policy (plain or MOMDP) for it.
///
/// `.pomdpx` (or text starting with '<') → POMDPX → `sparse_pomdp`; otherwise Cassandra's format:
/// a file with `observations:` → `sparse_pomdp`, without → `sparse_mdp` (so `.pomdp`, `.POMDP` and
/// `.mdp` all work, whatever their case).
#include <dtplan/io/appl_policy.hpp>
#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/pomdpx.hpp>

#include <filesystem>
#include <memory>
#include <variant>

namespace dtplan {

[[nodiscard]] inline std::variant<sparse_mdp, sparse_pomdp> read_model(const std::filesystem::path& path,
                                                                       const cassandra_options& options = {}) {
  io_detail::mapped_text mapped(path);
  const std::string_view text = mapped.view();
  const auto first = text.find_first_not_of(" \t\r\n");
  if (io_detail::lower_extension(path) == ".pomdpx" || (first != std::string_view::npos && text[first] == '<'))
    return parse_pomdpx(text, path.string(), options);
  cassandra_model m = io_detail::cassandra_parser(text, path.string(), options,
                                                  [&mapped](const char* p) { mapped.release_before(p); })
                          .parse();
  return std::move(m.model);
}

/// A model read with the slices its observed variables make (a POMDPX file's fully observed variables,
/// `pomdpx_slices`; null for other files or without such variables), so that an APPL MOMDP policy of
/// the file can act on the flat model (`read_appl_policy_for`).
struct model_with_slices {
  std::variant<sparse_mdp, sparse_pomdp> model;
  std::shared_ptr<const state_slices> slices;
};

[[nodiscard]] inline model_with_slices read_model_with_slices(const std::filesystem::path& path,
                                                              const cassandra_options& options = {}) {
  if (io_detail::lower_extension(path) != ".pomdpx") return {read_model(path, options), nullptr};
  const auto doc = read_factored_pomdpx(path, options);
  model_with_slices out{flatten_pomdpx(doc, path.string(), options), nullptr};
  if (auto x = pomdpx_slices(doc); x.num_slices() > 1) out.slices = std::make_shared<const state_slices>(std::move(x));
  return out;
}

/// An APPL `.policy` for `m`: a MOMDP policy (vectors over the hidden part per obsValue, as pomdpsol and
/// `dtplan solve` write them for a POMDPX file with observed variables) is put onto the flat model through
/// `slices`; a plain policy is returned as read.
[[nodiscard]] inline alpha_vector_policy read_appl_policy_for(const std::filesystem::path& policy_path,
                                                              const sparse_pomdp& m,
                                                              const std::shared_ptr<const state_slices>& slices) {
  alpha_vector_policy policy = read_appl_policy(policy_path);
  if (slices && policy.num_states() != m.num_states())
    policy = momdp_policy_over_slices(policy, slices, worst_plan_value(m));
  return policy;
}

}  // namespace dtplan
