#pragma once
/// \file
/// Named state sets of a chain (PRISM's labels), as the explicit and the induced DTMCs hold them: the
/// lookup by name and the error that names the labels there are.
#include <dtplan/core/error.hpp>
#include <dtplan/core/state_set.hpp>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtplan {

/// (name, states) pairs in the order they were declared.
using label_list = std::vector<std::pair<std::string, state_set>>;

/// The states labelled `name`, or null.
[[nodiscard]] inline const state_set* find_label(const label_list& labels, std::string_view name) {
  for (const auto& [n, s] : labels)
    if (n == name) return &s;
  return nullptr;
}

/// The states labelled `name`; throws `error` naming the known labels (and `hint`, when given) otherwise.
[[nodiscard]] inline const state_set& label_or_throw(const label_list& labels, std::string_view name,
                                                     std::string hint = {}) {
  if (const state_set* set = find_label(labels, name)) return *set;
  std::string known;
  for (const auto& [n, s] : labels) known += (known.empty() ? "" : ", ") + ("\"" + n + "\"");
  throw error({.message = "unknown label \"" + std::string(name) + "\"",
               .expected = known.empty() ? "a label (the chain has none)" : "one of " + known,
               .hint = std::move(hint)});
}

}  // namespace dtplan
