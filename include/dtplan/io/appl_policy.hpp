#pragma once
/// \file
/// APPL's `.policy` files (what SARSOP's `pomdpsol` writes and `pomdpsim` / `pomdpeval` read): alpha
/// vectors with their actions and, for MOMDPs, the observed-state value each applies to.
///
/// Schema (as pomdpsol 0.96 writes it):
///
///     <?xml version="1.0" encoding="ISO-8859-1"?>
///     <Policy version="0.1" type="value" model="FILE" xmlns:xsi=... xsi:noNamespaceSchemaLocation="policyx.xsd">
///     <AlphaVector vectorLength="|S|" numObsValue="K" numVectors="N">
///     <Vector action="a" obsValue="x">v_0 v_1 ... </Vector>                       (dense), or
///     <SparseVector action="a" obsValue="x"><Entry>i v</Entry> ...</SparseVector> (sparse)
///     </AlphaVector> </Policy>
///
/// For a plain POMDP numObsValue is 1 and every obsValue 0; dtplan reads those vectors as applying
/// everywhere (`no_observed_state`). For a MOMDP vectorLength is the size of the hidden part and
/// obsValue the index of the observed part.
#include <dtplan/core/error.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/io/detail/xml.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace dtplan {

/// How `write_appl_policy` writes.
struct appl_policy_options {
  std::string model = "model";   ///< the `model` attribute (the model file the policy is for)
  bool sparse = false;           ///< `<SparseVector>` entries instead of dense `<Vector>`s
  int precision = 0;             ///< 0: shortest exact decimals; otherwise `%.<precision>g`
  std::uint32_t num_observed_values = 0;  ///< MOMDP: numObsValue; 0: the largest observed value + 1
  /// For a policy over `state_slices` (the SARSOP-like solver's on a model with mixed
  /// observability): true writes APPL's MOMDP form, slice = obsValue and vectors over a slice's
  /// members (right when the slices are a POMDPX file's observed values, as `pomdpx_slices` gives
  /// them, all of one size: pomdpsim then reads the file beside that model); false writes each
  /// vector over every state, `off_slice_value()` off its slice (a plain POMDP policy, for a flat model).
  bool momdp = false;
};

/// How `parse_appl_policy` reads.
struct appl_policy_read_options {
  /// vectorLength × numVectors above this is refused before any vector is allocated (2^28 values
  /// are 2 GB): a sparse vector is stored dense, so its declared length, not its text, costs memory.
  std::size_t max_entries = std::size_t{1} << 28;
};

namespace io_detail {

class appl_policy_reader {
 public:
  using ptree = boost::property_tree::ptree;
  explicit appl_policy_reader(std::string file, appl_policy_read_options options = {})
      : file_(std::move(file)), options_(options) {}

  alpha_vector_policy read(std::string_view text) {
    const ptree doc = read_xml_tree(text, file_);
    const auto policy = doc.get_child_optional("Policy");
    if (!policy) fail("the document", "no <Policy> root element", "an APPL .policy file");
    const auto set = policy->get_child_optional("AlphaVector");
    if (!set) fail("<Policy>", "no <AlphaVector> element", "<AlphaVector vectorLength=... numObsValue=... numVectors=...>");
    const std::size_t length = count(*set, "vectorLength", "<AlphaVector>", 1);
    const std::size_t num_obs_values = count(*set, "numObsValue", "<AlphaVector>", 1);
    const std::size_t declared = count(*set, "numVectors", "<AlphaVector>", 0);
    if (length > options_.max_entries / std::max<std::size_t>(declared, 1))
      throw error({.message = "in <AlphaVector>: the policy declares more values than the limit", .where = source_location{.file = file_},
                   .expected = "vectorLength × numVectors at most " + std::to_string(options_.max_entries) +
                               " (appl_policy_read_options::max_entries)",
                   .found = std::to_string(length) + " × " + std::to_string(declared),
                   .hint = "raise appl_policy_read_options::max_entries if the policy is genuine"});
    std::vector<alpha_vector> vectors;
    vectors.reserve(declared);
    for (const auto& [key, v] : *set) {
      if (key == "<xmlattr>" || key == "<xmlcomment>") continue;
      const std::string where = "<" + key + "> " + std::to_string(vectors.size() + 1);
      if (vectors.size() == declared)  // before allocating the vector beyond the checked total
        fail("<AlphaVector>", "more vectors than numVectors", std::to_string(declared) + " vectors",
             "at least " + std::to_string(declared + 1));
      if (key != "Vector" && key != "SparseVector")
        fail("<AlphaVector>", "unexpected <" + key + ">", "<Vector> or <SparseVector>");
      alpha_vector alpha;
      alpha.action = static_cast<action_index>(count(v, "action", where, 0));
      const std::size_t obs = count(v, "obsValue", where, 0);
      if (obs >= num_obs_values)
        fail(where, "obsValue out of range", "a value below numObsValue = " + std::to_string(num_obs_values),
             std::to_string(obs));
      alpha.observed_state = num_obs_values == 1 ? no_observed_state : static_cast<std::uint32_t>(obs);
      if (key == "Vector") {
        alpha.values = numbers(v.data(), where);
        if (alpha.values.size() != length)
          fail(where, "wrong number of values", std::to_string(length) + " (vectorLength)",
               std::to_string(alpha.values.size()));
      } else {
        alpha.values.assign(length, 0.0);
        for (const auto& [ek, e] : v) {
          if (ek == "<xmlattr>" || ek == "<xmlcomment>") continue;
          if (ek != "Entry") fail(where, "unexpected <" + ek + ">", "<Entry>index value</Entry>");
          const auto pair = numbers(e.data(), where + " <Entry>");
          if (pair.size() != 2 || pair[0] < 0 || pair[0] != std::floor(pair[0]) || pair[0] >= static_cast<real>(length))
            fail(where + " <Entry>", "invalid entry", "an index below vectorLength = " + std::to_string(length) + " and a value",
                 "'" + trimmed(e.data()) + "'");
          alpha.values[static_cast<std::size_t>(pair[0])] = pair[1];
        }
      }
      vectors.push_back(std::move(alpha));
    }
    if (vectors.size() != declared)
      fail("<AlphaVector>", "numVectors does not match the vectors", std::to_string(declared) + " vectors",
           std::to_string(vectors.size()));
    if (vectors.empty()) fail("<AlphaVector>", "no vectors", "at least one <Vector>");
    return alpha_vector_policy(std::move(vectors));
  }

 private:
  [[noreturn]] void fail(const std::string& element, std::string message, std::string expected = {},
                         std::string found = {}) const {
    fail_in_element(file_, element, std::move(message), std::move(expected), std::move(found));
  }
  std::size_t count(const ptree& t, const char* attribute, const std::string& where, std::size_t minimum) const {
    const auto text = t.get_optional<std::string>(std::string("<xmlattr>.") + attribute);
    if (!text) fail(where, std::string("no ") + attribute + " attribute", "a non-negative integer");
    const std::string v = trimmed(*text);
    std::uint64_t n = 0;
    const auto r = std::from_chars(v.data(), v.data() + v.size(), n);
    if (v.empty() || r.ec != std::errc() || r.ptr != v.data() + v.size() || n < minimum || n > (std::uint64_t{1} << 31))
      fail(where, std::string("invalid ") + attribute,
           "an integer from " + std::to_string(minimum) + " to 2^31", "'" + v.substr(0, 40) + "'");
    return static_cast<std::size_t>(n);
  }
  std::vector<real> numbers(const std::string& text, const std::string& where) const {
    std::vector<real> out;
    const char* p = text.data();
    const char* end = p + text.size();
    while (p != end) {
      while (p != end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) ++p;
      if (p == end) break;
      const char* b = p;
      while (p != end && !(*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) ++p;
      std::string_view w(b, static_cast<std::size_t>(p - b));
      if (w.front() == '+') w.remove_prefix(1);
      real x = 0.0;
      const auto r = std::from_chars(w.data(), w.data() + w.size(), x);
      if (w.empty() || r.ec != std::errc() || r.ptr != w.data() + w.size() || !std::isfinite(x))
        fail(where, "invalid number", "a finite number", "'" + std::string(b, std::min<std::size_t>(40, p - b)) + "'");
      out.push_back(x);
    }
    return out;
  }
  std::string file_;
  appl_policy_read_options options_;
};

}  // namespace io_detail

/// Parses the text of an APPL `.policy` file; `file_name` is used in error messages.
[[nodiscard]] inline alpha_vector_policy parse_appl_policy(std::string_view text, const std::string& file_name = {},
                                                           const appl_policy_read_options& options = {}) {
  return io_detail::appl_policy_reader(file_name, options).read(text);
}

/// Reads an APPL `.policy` file.
[[nodiscard]] inline alpha_vector_policy read_appl_policy(const std::filesystem::path& path) {
  const std::string text = io_detail::read_whole_file(path);
  return parse_appl_policy(text, path.string());
}

/// Writes alpha vectors in APPL's `.policy` XML. Vectors with an observed-state value make the file
/// a MOMDP policy (numObsValue = the largest value + 1); all without, a plain POMDP policy
/// (numObsValue 1, obsValue 0), as pomdpsol writes them.
inline void write_appl_policy(const alpha_vector_policy& policy, std::ostream& out,
                              const appl_policy_options& options = {});

namespace io_detail {

/// A policy over slices as APPL reads it: the MOMDP form (vectors per obsValue over a slice) or flat.
inline alpha_vector_policy appl_form(const alpha_vector_policy& policy, bool momdp) {
  const state_slices& slices = *policy.slices();
  std::vector<alpha_vector> out;
  if (momdp) {
    const std::size_t width = slices.members.empty() ? 0 : slices.members[0].size();
    for (const auto& m : slices.members)
      if (m.size() != width)
        throw error({.message = "an APPL MOMDP policy needs slices of one size (the hidden part)",
                     .expected = std::to_string(width) + " states in every slice", .found = std::to_string(m.size()),
                     .hint = "write it as a plain policy (appl_policy_options::momdp = false)"});
    for (const auto& v : policy.vectors()) {
      if (v.observed_state != no_observed_state) {
        out.push_back(v);
        continue;
      }
      for (std::uint32_t c = 0; c < slices.num_slices(); ++c) {
        alpha_vector part{.action = v.action, .values = {}, .observed_state = c};
        for (state_index s : slices.members[c]) part.values.push_back(v.values[s]);
        out.push_back(std::move(part));
      }
    }
  } else {
    for (const auto& v : policy.vectors()) {
      alpha_vector full{.action = v.action, .values = {}, .observed_state = no_observed_state};
      if (v.observed_state == no_observed_state) full.values = v.values;
      else {
        full.values.assign(slices.num_states(), policy.off_slice_value());
        for (std::size_t i = 0; i < slices.members[v.observed_state].size(); ++i)
          full.values[slices.members[v.observed_state][i]] = v.values[i];
      }
      out.push_back(std::move(full));
    }
  }
  return alpha_vector_policy(std::move(out));
}

}  // namespace io_detail

inline void write_appl_policy(const alpha_vector_policy& policy, std::ostream& out,
                              const appl_policy_options& options) {
  if (policy.slices()) {
    auto o = options;
    if (options.momdp) o.num_observed_values = static_cast<std::uint32_t>(policy.slices()->num_slices());
    o.momdp = false;
    write_appl_policy(io_detail::appl_form(policy, options.momdp), out, o);
    return;
  }
  std::uint32_t num_obs_values = std::max<std::uint32_t>(1, options.num_observed_values);
  for (const auto& v : policy.vectors())
    if (v.observed_state != no_observed_state) num_obs_values = std::max(num_obs_values, v.observed_state + 1);
  std::string model;
  for (char c : options.model) {
    if (c == '&') model += "&amp;";
    else if (c == '<') model += "&lt;";
    else if (c == '"') model += "&quot;";
    else model += c;
  }
  out << "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n"
      << "<Policy version=\"0.1\" type=\"value\" model=\"" << model
      << "\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:noNamespaceSchemaLocation=\"policyx.xsd\">\n"
      << "<AlphaVector vectorLength=\"" << policy.num_states() << "\" numObsValue=\"" << num_obs_values
      << "\" numVectors=\"" << policy.size() << "\">\n";
  for (const auto& v : policy.vectors()) {
    const std::uint32_t obs = v.observed_state == no_observed_state ? 0 : v.observed_state;
    if (options.sparse) {
      out << "<SparseVector action=\"" << v.action << "\" obsValue=\"" << obs << "\">";
      for (std::size_t i = 0; i < v.values.size(); ++i)
        if (v.values[i] != 0.0) out << "<Entry>" << i << ' ' << io_detail::format_real(v.values[i], options.precision) << "</Entry>";
      out << "</SparseVector>\n";
    } else {
      out << "<Vector action=\"" << v.action << "\" obsValue=\"" << obs << "\">";
      for (real x : v.values) out << io_detail::format_real(x, options.precision) << ' ';
      out << "</Vector>\n";
    }
  }
  out << "</AlphaVector> </Policy>\n";
  if (!out) throw error("error while writing an APPL policy");
}

/// An APPL MOMDP policy (vectors per obsValue over the hidden states, as pomdpsol writes for a POMDPX
/// file with fully observed variables) as a policy over the flat model's slices, so that it takes flat
/// beliefs: `slices` from `pomdpx_slices` of that file, `off_slice_value` a lower bound on any plan's
/// value (min R / (1 − γ)). A plain policy (numObsValue 1) is returned as it is. Throws when a vector's
/// length or obsValue does not fit the slices.
[[nodiscard]] inline alpha_vector_policy momdp_policy_over_slices(const alpha_vector_policy& appl,
                                                                  std::shared_ptr<const state_slices> slices,
                                                                  real off_slice_value) {
  bool momdp = false;
  for (const auto& v : appl.vectors()) momdp = momdp || v.observed_state != no_observed_state;
  if (!momdp) return appl;
  std::vector<alpha_vector> vectors = appl.vectors();
  for (auto& v : vectors)
    if (v.observed_state == no_observed_state) v.observed_state = 0;  // obsValue 0 of a one-slice file
  return alpha_vector_policy(std::move(vectors), std::move(slices), off_slice_value);
}

/// Writes an APPL `.policy` file through a temporary file renamed into place.
inline void write_appl_policy(const alpha_vector_policy& policy, const std::filesystem::path& path,
                              const appl_policy_options& options = {}) {
  io_detail::write_file_atomically(path, [&](std::ostream& out) { write_appl_policy(policy, out, options); });
}

}  // namespace dtplan
