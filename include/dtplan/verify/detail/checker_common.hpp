#pragma once
/// \file
/// What the single-process checker (check.hpp) and the distributed one (distributed/check.hpp) share, so
/// that both decide a bound, refine the precision, name a reward structure and report a result alike.
#include <dtplan/core/error.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/verify/check_result.hpp>
#include <dtplan/verify/pctl.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace dtplan::detail {

/// An error at the column of `f` in the property text.
[[nodiscard]] inline error located(const pctl::state_formula& f, std::string message, std::string expected = "",
                                   std::string hint = "") {
  return error({.message = std::move(message), .where = source_location{"property", 1, f.column}, .expected = std::move(expected),
                .hint = std::move(hint)});
}

/// The reward structure `R{"name"}` / `R{i}` (1-based) / `R` (the first) names among `all` (non-empty,
/// each with a `name`).
template <class Structure>
[[nodiscard]] const Structure& chosen_reward_structure(std::span<const Structure> all, const pctl::state_formula& f) {
  if (!f.name.empty()) {
    const Structure* named = nullptr;  // the last of a repeated name, as PRISM's later definition overrides
    for (const Structure& r : all)
      if (r.name == f.name) named = &r;
    if (named) return *named;
    std::string known;
    for (const Structure& r : all) known += (known.empty() ? "\"" : ", \"") + r.name + "\"";
    throw located(f, "unknown reward structure \"" + f.name + "\"", "one of " + known);
  }
  if (f.reward_index) {
    if (*f.reward_index > all.size() || *f.reward_index == 0)
      throw located(f, "reward structure index out of range", "an index from 1 to " + std::to_string(all.size()));
    return all[*f.reward_index - 1];
  }
  return all.front();
}

/// Sound bounds on a quantity, per state.
struct interval_values {
  std::vector<real> lo, hi;
};

[[nodiscard]] inline real midpoint(real lo, real hi) { return lo == hi ? lo : lo + (hi - lo) / 2; }
/// Zero for [∞, ∞]: an infinite expected reward is exact.
[[nodiscard]] inline real half_width(real lo, real hi) {
  if (std::isinf(lo) && std::isinf(hi)) return 0.0;
  return (hi - lo) / 2;
}

/// The exact intervals [1, 1] / [0, 0] of a Boolean formula's truth.
[[nodiscard]] inline interval_values indicator(const state_set& yes) {
  interval_values v;
  v.lo.resize(yes.size());
  for (std::size_t s = 0; s < yes.size(); ++s) v.lo[s] = yes.contains(s) ? 1.0 : 0.0;
  v.hi = v.lo;
  return v;
}

/// Expected rewards before the maybe states are solved: 0 where ψ is reached surely (`sure`), infinite
/// elsewhere (PRISM's semantics of R[F ψ] where P(F ψ) < 1).
[[nodiscard]] inline interval_values unreached_reward(const state_set& sure) {
  interval_values v;
  v.lo.assign(sure.size(), std::numeric_limits<real>::infinity());
  sure.for_each([&](std::size_t s) { v.lo[s] = 0.0; });
  v.hi = v.lo;
  return v;
}

/// Some state's interval contains the bound of `f` (a `P~p` / `R~r`): its truth is not proved there.
[[nodiscard]] inline bool straddles(const interval_values& v, const pctl::state_formula& f) {
  for (std::size_t s = 0; s < v.lo.size(); ++s)
    if (pctl::satisfies(v.lo[s], f.cmp, f.bound) != pctl::satisfies(v.hi[s], f.cmp, f.bound)) return true;
  return false;
}

/// `solve()` at the current precision, then again with the precision divided by 1000 (down to
/// `min_precision`) while `straddles(v)` says some state is undecided. `straddles` is called after every
/// solve (the distributed checker reduces it over the ranks, a collective call).
template <class Solve, class Straddles>
[[nodiscard]] interval_values refine(Solve&& solve, Straddles&& straddles, real& precision, real min_precision) {
  for (;;) {
    interval_values v = solve();
    if (!straddles(v) || precision <= min_precision) return v;
    precision = std::max(precision / 1000, min_precision);
  }
}

/// A `P~p` / `R~r` per state in three values: `yes` as the bounds decide it, by the midpoint where they
/// straddle the bound; `unknown` those states, `undecided` their number.
struct decision {
  state_set yes, unknown;
  std::size_t undecided = 0;
};

[[nodiscard]] inline decision decide(const interval_values& v, const pctl::state_formula& f) {
  const std::size_t n = v.lo.size();
  decision out{state_set(n), state_set(n)};
  for (std::size_t s = 0; s < n; ++s) {
    const bool lo_holds = pctl::satisfies(v.lo[s], f.cmp, f.bound), hi_holds = pctl::satisfies(v.hi[s], f.cmp, f.bound);
    bool holds = lo_holds;
    if (lo_holds != hi_holds) {
      ++out.undecided;
      out.unknown.insert(s);
      holds = pctl::satisfies(midpoint(v.lo[s], v.hi[s]), f.cmp, f.bound);
    }
    if (holds) out.yes.insert(s);
  }
  return out;
}

/// Midpoints of the intervals: `check_result::values`.
[[nodiscard]] inline std::vector<real> midpoints(const interval_values& v) {
  std::vector<real> out(v.lo.size());
  for (std::size_t s = 0; s < out.size(); ++s) out[s] = midpoint(v.lo[s], v.hi[s]);
  return out;
}

/// One initial state of probability p > 0: its share of `value` and `error_bound`; `fails` (the formula
/// is false there) clears `holds`, `unsure` (not proved there) sets `undecided`.
inline void add_initial_state(check_result& r, real p, real value, real width, bool fails, bool unsure) {
  r.value += p * value;
  r.error_bound += p * width;
  if (fails) r.holds = false;
  if (unsure) r.undecided = true;
}

/// The rest of a result once the initial states are added: bounds, precision used, status and time.
inline void finish_result(check_result& r, interval_values v, real precision, check_status status,
                          std::size_t iterations, std::chrono::steady_clock::time_point start) {
  // An infinite expected reward at some initial state is infinite exactly, whatever the other widths.
  if (std::isinf(r.value) && std::isfinite(r.error_bound)) r.error_bound = 0.0;
  r.lower = std::move(v.lo);
  r.upper = std::move(v.hi);
  r.precision = precision;
  r.status = status;
  r.iterations = iterations;
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace dtplan::detail
