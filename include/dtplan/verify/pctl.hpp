#pragma once
/// \file
/// The PCTL abstract syntax tree (state formulas, path formulas, reward formulas)
/// in the fragment of PRISM's property language that dtplan checks, and
/// `to_string`, which prints a formula back in PRISM's syntax.
///
/// State formulas: `true`, `false`, `"label"`, `!φ`, `φ & ψ`, `φ | ψ`, `φ => ψ`,
/// `φ <=> ψ`, `P⋈p [ path ]`, `P=? [ path ]`, `R{"name"}⋈r [ reward ]`, `R=? [ reward ]`.
/// Path formulas: `X φ`, `φ U ψ`, `φ U<=k ψ`, `F φ` (= true U φ), `F<=k φ`, `G φ`, `G<=k φ`.
/// Reward formulas: `F φ` (expected reward to reach φ), `C<=k` (cumulative), `I=k` (instantaneous).
/// Every node remembers the column where it starts, for errors found while checking.
#include <dtplan/fwd.hpp>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace dtplan::pctl {

/// `⋈` of `P⋈p`, `R⋈r`; `query` is `=?`.
enum class comparison { query, less, less_equal, greater, greater_equal };

struct state_formula;
using formula_ptr = std::shared_ptr<const state_formula>;

struct path_formula {
  enum class kind { next, until, globally };
  kind op = kind::until;
  formula_ptr left;                     ///< φ of `φ U ψ` (`true` for F); null for X and G
  formula_ptr right;                    ///< ψ of `φ U ψ`, the operand of X, F and G
  std::optional<std::uint64_t> bound;   ///< k of `U<=k`, `F<=k`, `G<=k` (a strict `<k` is stored as k-1)
  bool eventually = false;              ///< written `F` (printing only)
};

struct reward_formula {
  enum class kind { reachability, cumulative, instantaneous };
  kind op = kind::reachability;
  formula_ptr target;                   ///< φ of `F φ`
  std::uint64_t steps = 0;              ///< k of `C<=k`, `I=k`
};

struct state_formula {
  enum class kind { constant, label, negation, conjunction, disjunction, implication, equivalence, probability, reward };
  kind op = kind::constant;
  bool value = false;                   ///< constant
  std::string name;                     ///< label name; reward structure name (empty: unnamed)
  std::optional<std::size_t> reward_index;  ///< `R{2}`: 1-based index of the reward structure
  formula_ptr left, right;              ///< operands of the Boolean operators (negation: left)
  comparison cmp = comparison::query;   ///< P and R
  real bound = 0.0;                     ///< p or r of `P⋈p`, `R⋈r`
  path_formula path;                    ///< P
  reward_formula reward;                ///< R
  std::size_t column = 0;               ///< 1-based column of the first character
};

/// Whether x ⋈ bound for the comparison of a `P⋈p` / `R⋈r` (false for a query).
[[nodiscard]] inline bool satisfies(real x, comparison c, real bound) {
  switch (c) {
    case comparison::less: return x < bound;
    case comparison::less_equal: return x <= bound;
    case comparison::greater: return x > bound;
    case comparison::greater_equal: return x >= bound;
    case comparison::query: return false;
  }
  return false;
}

/// A parsed property: its formula and its text.
struct property {
  formula_ptr formula;
  std::string text;
  /// `P=?` or `R=?` at the top: the answer is a number rather than true/false.
  [[nodiscard]] bool is_query() const {
    return formula && (formula->op == state_formula::kind::probability || formula->op == state_formula::kind::reward) &&
           formula->cmp == comparison::query;
  }
};

namespace detail {
inline std::string number_text(real x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}
inline const char* comparison_text(comparison c) {
  switch (c) {
    case comparison::query: return "=?";
    case comparison::less: return "<";
    case comparison::less_equal: return "<=";
    case comparison::greater: return ">";
    case comparison::greater_equal: return ">=";
  }
  return "";
}
}  // namespace detail

std::string to_string(const state_formula& f);

/// PRISM syntax with the parentheses the parse of the printed text needs to give the same tree.
inline std::string to_string(const path_formula& p) {
  const std::string bound = p.bound ? "<=" + std::to_string(*p.bound) : "";
  switch (p.op) {
    case path_formula::kind::next: return "X " + to_string(*p.right);
    case path_formula::kind::globally: return "G" + bound + " " + to_string(*p.right);
    case path_formula::kind::until:
      if (p.eventually) return "F" + bound + " " + to_string(*p.right);
      return to_string(*p.left) + " U" + bound + " " + to_string(*p.right);
  }
  return "";
}

inline std::string to_string(const reward_formula& r) {
  switch (r.op) {
    case reward_formula::kind::reachability: return "F " + to_string(*r.target);
    case reward_formula::kind::cumulative: return "C<=" + std::to_string(r.steps);
    case reward_formula::kind::instantaneous: return "I=" + std::to_string(r.steps);
  }
  return "";
}

namespace detail {
/// Binding levels of the parser (verify/pctl_parser.hpp): 1 `=>` `<=>` (right-nested), 2 `|`, 3 `&`
/// (both left-nested), 4 `!` and atoms.
inline int level(const state_formula& f) {
  using k = state_formula::kind;
  switch (f.op) {
    case k::implication:
    case k::equivalence: return 1;
    case k::disjunction: return 2;
    case k::conjunction: return 3;
    default: return 4;
  }
}
/// f printed where the parser reads a formula of at least `needed`: parenthesised only when it
/// binds less tightly, so that the printed text nests no deeper than any text that parses to f.
inline std::string printed_at(const state_formula& f, int needed) {
  const std::string text = to_string(f);
  return level(f) < needed ? "(" + text + ")" : text;
}
}  // namespace detail

inline std::string to_string(const state_formula& f) {
  using k = state_formula::kind;
  // left-nested operators take their own level on the left, right-nested ones on the right
  auto bin = [&](const char* op, int own, bool right_nested) {
    return detail::printed_at(*f.left, right_nested ? own + 1 : own) + " " + op + " " +
           detail::printed_at(*f.right, right_nested ? own : own + 1);
  };
  auto bound = [&] {
    return std::string(detail::comparison_text(f.cmp)) + (f.cmp == comparison::query ? "" : detail::number_text(f.bound));
  };
  switch (f.op) {
    case k::constant: return f.value ? "true" : "false";
    case k::label: return "\"" + f.name + "\"";
    case k::negation: return "!" + detail::printed_at(*f.left, 4);
    case k::conjunction: return bin("&", 3, false);
    case k::disjunction: return bin("|", 2, false);
    case k::implication: return bin("=>", 1, true);
    case k::equivalence: return bin("<=>", 1, true);
    case k::probability: return "P" + bound() + " [ " + to_string(f.path) + " ]";
    case k::reward: {
      std::string r = "R";
      if (!f.name.empty()) r += "{\"" + f.name + "\"}";
      else if (f.reward_index) r += "{" + std::to_string(*f.reward_index) + "}";
      return r + bound() + " [ " + to_string(f.reward) + " ]";
    }
  }
  return "";
}

inline std::string to_string(const property& p) { return p.formula ? to_string(*p.formula) : std::string(); }

}  // namespace dtplan::pctl
