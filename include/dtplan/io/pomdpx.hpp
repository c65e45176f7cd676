#pragma once
/// \file
/// POMDPX (APPL/SARSOP's factored XML format): read as its factored document or into an enumerated
/// `sparse_pomdp`, and write any explicit model, including the fully observable form of an MDP.
///
/// Reading handles the format as SARSOP's examples use it: state variables (`vnamePrev` /
/// `vnameCurr`, `fullyObs`), observation, action and reward variables with `ValueEnum` or
/// `NumValues` (values then named s0, s1, ... / o0, ... / a0, ...), `CondProb` and `Func` tables
/// of type TBL whose `Instance` strings use `*` (every value, the same number) and `-` (every value,
/// numbers in row-major order over the `-` positions), and `uniform` / `identity` tables. Later
/// entries override earlier ones.
///
/// Flattening (the documented order): a joint value of several variables is the mixed-radix number
/// with the first declared variable most significant. States are joint values of the state
/// variables in declaration order; actions of the action variables. Observations are joint
/// values of the observation variables followed by the *fully observed* state variables (after the
/// transition), so that the flat POMDP keeps what a MOMDP agent sees: |O| = Π|obs vars| · Π|fullyObs vars|.
/// Rewards: the sum of all `Func` tables; a table that depends on current-state variables is
/// averaged under T, giving R(s, a). Transition tables may depend on actions and previous-state
/// variables, observation tables on actions and current-state variables.
///
/// Reading is in two steps: the XML becomes a `factored_pomdpx` document (the file's variables,
/// tables and entries as written; `read_factored_pomdpx` stops here, after checking what they mean,
/// so a 400 KB RockSample_11_11 stays 400 KB), and `flatten_pomdpx` enumerates it.
///
/// The XML is parsed by Boost.PropertyTree's XML reader; errors name the element and what was
/// wrong. Writing emits one state variable, one observation variable and one action variable with
/// single-entry tables of the non-zeros (values shortest-exact).
///
/// This header is the API; each step has its own under io/detail/: pomdpx_document.hpp (XML to the
/// document), pomdpx_compile.hpp (its meaning checked, one reader for transition and observation
/// tables), pomdpx_flatten.hpp (the enumeration) and pomdpx_writer.hpp.
#include <dtplan/fwd.hpp>
#include <dtplan/io/cassandra_model.hpp>
#include <dtplan/io/detail/pomdpx_compile.hpp>
#include <dtplan/io/detail/pomdpx_diagnostics.hpp>
#include <dtplan/io/detail/pomdpx_document.hpp>
#include <dtplan/io/detail/pomdpx_flatten.hpp>
#include <dtplan/io/detail/pomdpx_writer.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/factored_pomdpx.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>
#include <dtplan/policy/state_slices.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtplan {

namespace io_detail {

/// The three steps of reading POMDPX over one budget of cells: `document` (XML to the document),
/// `compile` (what it means) and `build` (the enumerated model).
class pomdpx_reader {
 public:
  pomdpx_reader(std::string file, const cassandra_options& options) : diagnostics_{.file = std::move(file), .options = options} {}

  /// The XML text as a document: elements, names, instances and numbers as written (the syntax is
  /// checked here, what the names and numbers mean by `compile`).
  factored_pomdpx document(std::string_view text) { return pomdpx_document_reader(diagnostics_).read(text); }

  /// Checks what the document means (names, values, table shapes, probabilities) and keeps its
  /// tables for `build`, without enumerating the joint state space.
  void compile(const factored_pomdpx& d) { pomdpx_compiler(diagnostics_, compiled_).compile(d); }

  sparse_pomdp read(std::string_view text) {
    compile(document(text));
    return build();
  }

  /// The enumerated model of the compiled document.
  sparse_pomdp build() { return flatten_compiled(compiled_, diagnostics_); }

 private:
  pomdpx_diagnostics diagnostics_;
  pomdpx_compiled compiled_;
};

}  // namespace io_detail

/// Parses POMDPX text; `file_name` is used in error messages. See the file comment for the flattening.
[[nodiscard]] inline sparse_pomdp parse_pomdpx(std::string_view text, const std::string& file_name = {},
                                               const cassandra_options& options = {}) {
  return io_detail::pomdpx_reader(file_name, options).read(text);
}

/// Reads a POMDPX file into an enumerated POMDP.
[[nodiscard]] inline sparse_pomdp read_pomdpx(const std::filesystem::path& path, const cassandra_options& options = {}) {
  const std::string text = io_detail::read_whole_file(path);
  return parse_pomdpx(text, path.string(), options);
}

/// Parses POMDPX text into its factored document, checked as `parse_pomdpx` checks it (names,
/// values, table shapes, probabilities) but not enumerated: the size of the text, not of the joint
/// state space. `write_pomdpx` writes it back entry for entry.
[[nodiscard]] inline factored_pomdpx parse_factored_pomdpx(std::string_view text, const std::string& file_name = {},
                                                           const cassandra_options& options = {}) {
  io_detail::pomdpx_reader reader(file_name, options);
  auto doc = reader.document(text);
  reader.compile(doc);
  return doc;
}

/// Reads a POMDPX file into its factored document (see `parse_factored_pomdpx`).
[[nodiscard]] inline factored_pomdpx read_factored_pomdpx(const std::filesystem::path& path,
                                                          const cassandra_options& options = {}) {
  const std::string text = io_detail::read_whole_file(path);
  return parse_factored_pomdpx(text, path.string(), options);
}

/// The enumerated POMDP of a factored document (the flattening of the file comment); `name` is
/// used in error messages and as the model's source.
[[nodiscard]] inline sparse_pomdp flatten_pomdpx(const factored_pomdpx& doc, const std::string& name = {},
                                                 const cassandra_options& options = {}) {
  io_detail::pomdpx_reader reader(name, options);
  reader.compile(doc);
  return reader.build();
}

/// The sizes of a factored document: joint values of its state variables, split into observed
/// (fullyObs) and hidden ones, of its observation and action variables.
struct pomdpx_sizes {
  std::size_t states = 1, observed_states = 1, hidden_states = 1, observations = 1, actions = 1;
};
[[nodiscard]] inline pomdpx_sizes sizes_of(const factored_pomdpx& doc) {
  pomdpx_sizes z;
  for (const auto& v : doc.states) (v.observed ? z.observed_states : z.hidden_states) *= v.values.size();
  z.states = z.observed_states * z.hidden_states;
  for (const auto& v : doc.observations) z.observations *= v.values.size();
  for (const auto& v : doc.actions) z.actions *= v.values.size();
  return z;
}

/// The slices of the flat model that the document's observed (fullyObs) variables make: slice = the
/// joint value of the observed variables (APPL's obsValue), position within it = the joint value of
/// the hidden ones (APPL's MOMDP vector index), both with the first declared variable slowest.
[[nodiscard]] inline state_slices pomdpx_slices(const factored_pomdpx& doc) {
  const auto z = sizes_of(doc);
  std::vector<std::uint32_t> labels(z.states);
  for (std::size_t s = 0; s < z.states; ++s) {
    std::size_t rest = s, x = 0, x_scale = 1;
    for (std::size_t i = doc.states.size(); i-- > 0;) {
      const std::size_t n = doc.states[i].values.size(), v = rest % n;
      rest /= n;
      if (doc.states[i].observed) x += v * x_scale, x_scale *= n;
    }
    labels[s] = static_cast<std::uint32_t>(x);
  }
  return slices_from_labels(std::move(labels));
}

/// Writes a POMDP as POMDPX (one state, one observation and one action variable).
inline void write_pomdpx(const sparse_pomdp& m, std::ostream& out) { io_detail::write_pomdpx_impl(m.as_mdp(), &m, out); }
/// Writes the fully observable form of an MDP: its state variable has fullyObs="true" and the one
/// observation variable a single value, so APPL solves it as a MOMDP with nothing hidden.
inline void write_pomdpx(const sparse_mdp& m, std::ostream& out) { io_detail::write_pomdpx_impl(m, nullptr, out); }
inline void write_pomdpx(const sparse_pomdp& m, const std::filesystem::path& path) {
  io_detail::write_file_atomically(path, [&](std::ostream& out) { write_pomdpx(m, out); });
}
inline void write_pomdpx(const sparse_mdp& m, const std::filesystem::path& path) {
  io_detail::write_file_atomically(path, [&](std::ostream& out) { write_pomdpx(m, out); });
}

}  // namespace dtplan
