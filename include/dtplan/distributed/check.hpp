#pragma once
/// \file
/// `check(comm, local_dtmc, property, options)`: PCTL checking of a DTMC over the ranks, with the sound
/// error bound of the single-process checker (verify/check.hpp).
///
/// Supported: a top-level `P=?`, `P~p`, `R=?` or `R~r` over `φ U ψ`, `F ψ`, `G φ` (unbounded or bounded)
/// and `R[F ψ]`, where φ, ψ are Boolean combinations of labels and constants. Anything else (a nested
/// P/R, X, C<=k, I=k) throws `unsupported_property` on every rank alike, before any communication, so a
/// caller can fall back to the single-process checker.
///
/// Method (the single-process one without the decomposition into strongly connected components, which
/// is sequential):
/// - prob0 / prob1 by distributed backward search (precompute.hpp): states decided exactly;
/// - probabilities: interval iteration on the maybe states, Jacobi sweeps of a lower vector from 0 and an
///   upper vector from 1, both sound (a monotone operator from sound starts; the fixed point is unique on
///   the maybe states after the precomputation), the two interleaved in one halo exchange per sweep;
///   stopped when max (upper − lower) ≤ 2·precision over all states (one MPI_Allreduce), the midpoint
///   then within `precision` of the exact value. When neither vector moves (rounding), `iteration_limit`.
/// - expected reward to reach ψ: infinite where P(F ψ) < 1; on the maybe states sound value iteration on
///   the whole maybe set as one component (Quatmann & Katoen 2018, as check.hpp does per component):
///   x_k and y_k = Aᵏ1 in one exchange, bounds x_k + y_k·min x_k/(1−y_k) ≤ x* ≤ x_k + y_k·max x_k/(1−y_k),
///   the min and max reduced over all ranks.
/// - bounded operators: k Jacobi steps, exact in floating point (status `exact`), stopped early when no
///   value changes anywhere.
/// - `P~p` / `R~r`: when some state's interval straddles the bound, solved again with the precision divided
///   by 1000 down to `min_precision`, as check.hpp does; then `holds` over the initial states.
/// Iteration counts and the status can differ from the single-process answer (it solves acyclic parts
/// exactly, component by component); the values agree within the two error bounds.
#include <dtplan/core/error.hpp>
#include <dtplan/core/state_set.hpp>
#include <dtplan/distributed/communicator.hpp>
#include <dtplan/distributed/local_model.hpp>
#include <dtplan/distributed/precompute.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/verify/check_result.hpp>
#include <dtplan/verify/detail/checker_common.hpp>
#include <dtplan/verify/pctl.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dtplan::distributed {

/// A property outside what the distributed checker supports (see the file comment).
struct unsupported_property : error {
  using error::error;
};

/// `check_result` with the per-state vectors (`values`, `lower`, `upper`, `satisfied`) over the owned
/// states; the figures at the initial distribution, `undecided_states` and `num_states` are global.
struct check_block_result {
  check_result result;
  double comm_s = 0.0;            ///< this rank's seconds in halo exchanges and reductions
  std::uint64_t halo_values = 0;  ///< states whose values are received per exchange, summed over ranks
};

namespace detail {

namespace common = dtplan::detail;  // what the single-process checker shares (verify/detail/checker_common.hpp)
using common::interval_values;

/// Throws `unsupported_property` unless `property` is of the supported shape. Local: the same on every rank.
inline void require_supported(const pctl::property& property) {
  using k = pctl::state_formula::kind;
  const auto boolean = [](const pctl::formula_ptr& f, auto& self) -> bool {
    if (!f) return true;
    if (f->op == k::probability || f->op == k::reward) return false;
    return self(f->left, self) && self(f->right, self);
  };
  const pctl::state_formula* f = property.formula.get();
  bool ok = f && (f->op == k::probability || f->op == k::reward);
  if (ok && f->op == k::probability)
    ok = f->path.op != pctl::path_formula::kind::next && boolean(f->path.left, boolean) && boolean(f->path.right, boolean);
  if (ok && f->op == k::reward)
    ok = f->reward.op == pctl::reward_formula::kind::reachability && boolean(f->reward.target, boolean);
  if (!ok)
    throw unsupported_property({.message = "the distributed checker does not support \"" + property.text + "\"",
                                .expected = "P or R at the top over U, F, G (bounded or not) or R[F], with label operands",
                                .hint = "run it with one process"});
}

class block_checker {
 public:
  block_checker(const communicator& comm, const local_dtmc& d, const verify_options& options)
      : comm_(comm), d_(d), options_(options), n_(d.owned()), ext_(d.owned() + d.halo.size()),
        precision_(options.precision), reverse_(d) {
    if (!(options.precision > 0.0)) throw error({.message = "the precision must be positive"});
    if (options.method == solution_method::sparse_lu)
      throw unsupported_property({.message = "the distributed checker has no sparse LU (--exact)",
                                  .hint = "run it with one process"});
    if (options.storage == storage_precision::float_precision)
      throw unsupported_property({.message = "the distributed checker has no float storage (--storage float)",
                                  .hint = "run it with one process"});
  }

  check_result run(const pctl::property& property) {
    const auto start = std::chrono::steady_clock::now();
    const pctl::state_formula& f = *property.formula;
    check_result r;
    r.num_states = d_.global_states();
    r.is_query = property.is_query();
    // A query is answered at the precision asked; a bound is refined while it straddles on any rank.
    interval_values v =
        r.is_query ? quantity(f)
                   : common::refine([&] { return quantity(f); },
                                    [&](const interval_values& x) { return comm_.any(common::straddles(x, f)); },
                                    precision_, options_.min_precision);
    state_set unknown(n_);
    if (!r.is_query) {
      common::decision d = common::decide(v, f);
      r.satisfied = std::move(d.yes);
      unknown = std::move(d.unknown);
      r.undecided_states = comm_.sum(std::uint64_t{d.undecided});
      v = common::indicator(r.satisfied);
    }
    r.values = common::midpoints(v);
    // The initial distribution's entries, each from its owner (one non-zero term: an exact sum), then
    // summed in the distribution's order as the single-process checker does.
    const std::uint64_t first = d_.first_state();
    std::vector<real> picked;
    for (auto [s, p] : d_.initial) {
      const bool mine = s >= first && s < first + n_;
      const std::size_t i = mine ? s - first : 0;
      picked.push_back(mine ? r.values[i] : 0.0);
      picked.push_back(mine ? common::half_width(v.lo[i], v.hi[i]) : 0.0);
      picked.push_back(mine && !r.is_query && !r.satisfied.contains(i) ? 1.0 : 0.0);
      picked.push_back(mine && !r.is_query && unknown.contains(i) ? 1.0 : 0.0);
    }
    comm_.allreduce(std::span<real>(picked), MPI_SUM);
    r.holds = true;
    std::size_t k = 0;
    for (auto [s, p] : d_.initial) {
      if (p > 0.0) common::add_initial_state(r, p, picked[k], picked[k + 1], picked[k + 2] != 0.0, picked[k + 3] != 0.0);
      k += 4;
    }
    common::finish_result(r, std::move(v), precision_, status_, iterations_, start);
    return r;
  }

 private:
  void note(check_status s) { status_ = worse(status_, s); }

  state_set label(const pctl::state_formula& f) const {
    for (const auto& [name, set] : d_.labels)
      if (name == f.name) return set;
    std::string known;
    for (const auto& [name, set] : d_.labels) known += (known.empty() ? "\"" : ", \"") + name + "\"";
    throw error({.message = "unknown label \"" + f.name + "\"", .where = source_location{"property", 1, f.column},
                 .expected = known.empty() ? "a label (the chain has none)" : "one of " + known,
                 .hint = "labels come from the .lab file or the model's predicates"});
  }

  /// A Boolean combination of labels over the owned states.
  state_set boolean(const pctl::state_formula& f) const {
    using k = pctl::state_formula::kind;
    switch (f.op) {
      case k::constant: return state_set(n_, f.value);
      case k::label: return label(f);
      case k::negation: return boolean(*f.left).complement();
      case k::conjunction: return boolean(*f.left) & boolean(*f.right);
      case k::disjunction: return boolean(*f.left) | boolean(*f.right);
      case k::implication: return boolean(*f.left).complement() | boolean(*f.right);
      case k::equivalence: {
        const state_set a = boolean(*f.left), b = boolean(*f.right);
        return (a & b) | (a.complement() & b.complement());
      }
      default: break;
    }
    throw unsupported_property("nested P or R operators are not distributed");
  }

  interval_values quantity(const pctl::state_formula& f) {
    using k = pctl::path_formula::kind;
    if (f.op == pctl::state_formula::kind::reward) return reach_reward(rewards(f), boolean(*f.reward.target));
    const pctl::path_formula& p = f.path;
    if (p.op == k::until) {
      const state_set phi = boolean(*p.left), psi = boolean(*p.right);
      return p.bound ? bounded_until(phi, psi, *p.bound) : until(phi, psi);
    }
    // G φ: 1 − P(true U ¬φ).
    const state_set bad = boolean(*p.right).complement(), all(n_, true);
    interval_values v = p.bound ? bounded_until(all, bad, *p.bound) : until(all, bad);
    for (std::size_t s = 0; s < n_; ++s) {
      const real lo = 1.0 - v.hi[s], hi = 1.0 - v.lo[s];
      v.lo[s] = lo, v.hi[s] = hi;
    }
    return v;
  }

  /// The per-state rewards of the structure `f` names (as check.hpp resolves names and indices), checked
  /// finite and non-negative; a bad state on any rank is reported alike on all.
  std::vector<real> rewards(const pctl::state_formula& f) const {
    const auto& all = d_.reward_structures;
    if (all.empty())
      throw common::located(f, "the chain has no rewards", "", "give a reward structure (--srew / --trew, or verify_options::rewards)");
    const local_dtmc::rewards* chosen = &common::chosen_reward_structure(std::span<const local_dtmc::rewards>(all), f);
    std::uint64_t bad = std::numeric_limits<std::uint64_t>::max(), negative = bad;
    for (std::size_t s = 0; s < n_; ++s) {
      if (!std::isfinite(chosen->per_state[s])) bad = std::min<std::uint64_t>(bad, d_.first_state() + s);
      else if (chosen->per_state[s] < 0.0) negative = std::min<std::uint64_t>(negative, d_.first_state() + s);
    }
    std::array<std::uint64_t, 2> first_bad{bad, negative};
    comm_.allreduce(std::span<std::uint64_t>(first_bad), MPI_MIN);
    if (first_bad[0] != std::numeric_limits<std::uint64_t>::max())
      throw common::located(f, "the reward of state " + std::to_string(first_bad[0]) + " is not finite");
    if (first_bad[1] != std::numeric_limits<std::uint64_t>::max())
      throw common::located(f, "negative reward in state " + std::to_string(first_bad[1]), "non-negative rewards",
                    "expected rewards to reach a target are checked for non-negative rewards only");
    return chosen->per_state;
  }

  interval_values until(const state_set& phi, const state_set& psi) {
    const state_set no = prob0(comm_, d_, reverse_, phi, psi);
    const state_set yes = prob1(comm_, d_, reverse_, phi, psi, no);
    state_set maybe = no.complement();
    maybe.subtract(yes);
    // x interleaves (lower, upper) per local state, halo included.
    std::vector<real> x(2 * ext_, 0.0), y;
    for (std::size_t s = 0; s < n_; ++s) {
      if (yes.contains(s)) x[2 * s] = x[2 * s + 1] = 1.0;
      else if (maybe.contains(s)) x[2 * s + 1] = 1.0;
    }
    const std::vector<state_index> members = maybe.members();
    if (comm_.any(!members.empty())) {
      note(check_status::converged);
      y = x;
      const real target = 2 * precision_;
      for (std::size_t it = 0;; ++it) {
        if (it >= options_.max_iterations) {
          note(check_status::iteration_limit);
          break;
        }
        d_.halo.exchange(comm_, std::span<real>(x), 2);
        real width = 0.0;
        bool moved = false;
        for (state_index s : members) {
          real l = 0.0, h = 0.0;
          for (nnz_index e = d_.row_offsets[s]; e < d_.row_offsets[s + 1]; ++e) {
            const std::size_t t = d_.columns[e];
            l += d_.probabilities[e] * x[2 * t];
            h += d_.probabilities[e] * x[2 * t + 1];
          }
          const real lo = std::max(l, x[2 * s]), hi = std::min(h, x[2 * s + 1]);
          moved = moved || lo != x[2 * s] || hi != x[2 * s + 1];
          y[2 * s] = lo, y[2 * s + 1] = hi;
          width = std::max(width, hi - lo);
        }
        x.swap(y);
        ++iterations_;
        std::array<real, 2> r{width, moved ? 1.0 : 0.0};
        comm_.allreduce(std::span<real>(r), MPI_MAX);
        if (r[0] <= target) break;
        if (r[1] == 0.0) {  // both sequences stuck in floating point
          note(check_status::iteration_limit);
          break;
        }
      }
    }
    interval_values v{std::vector<real>(n_), std::vector<real>(n_)};
    for (std::size_t s = 0; s < n_; ++s) {
      v.lo[s] = std::clamp(x[2 * s], real{0}, real{1});
      v.hi[s] = std::clamp(x[2 * s + 1], real{0}, real{1});
    }
    return v;
  }

  interval_values bounded_until(const state_set& phi, const state_set& psi, std::uint64_t k) {
    std::vector<real> x(ext_, 0.0), y(ext_, 0.0);
    psi.for_each([&](std::size_t s) { x[s] = 1.0; });
    for (std::uint64_t step = 0; step < k; ++step) {
      d_.halo.exchange(comm_, std::span<real>(x));
      bool changed = false;
      for (std::size_t s = 0; s < n_; ++s) {
        if (psi.contains(s)) {
          y[s] = 1.0;
        } else if (!phi.contains(s)) {
          y[s] = 0.0;
        } else {
          real sum = 0.0;
          for (nnz_index e = d_.row_offsets[s]; e < d_.row_offsets[s + 1]; ++e) sum += d_.probabilities[e] * x[d_.columns[e]];
          y[s] = std::min(sum, real{1});
        }
        changed = changed || y[s] != x[s];
      }
      x.swap(y);
      ++iterations_;
      if (!comm_.any(changed)) break;  // a fixed point: more steps change nothing
    }
    x.resize(n_);
    return {x, x};
  }

  interval_values reach_reward(const std::vector<real>& r, const state_set& psi) {
    const state_set all(n_, true);
    const state_set no = prob0(comm_, d_, reverse_, all, psi);
    const state_set sure = prob1(comm_, d_, reverse_, all, psi, no);
    interval_values v = common::unreached_reward(sure);
    state_set maybe = sure;
    maybe.subtract(psi);
    const std::vector<state_index> members = maybe.members();
    if (!comm_.any(!members.empty())) return v;
    note(check_status::converged);
    // z interleaves (x, y) per local state: x_k the k-step reward, y_k = Aᵏ1 on the maybe states, 0 elsewhere.
    std::vector<real> z(2 * ext_, 0.0), w(2 * ext_, 0.0);
    for (state_index s : members) z[2 * s + 1] = 1.0;
    const real target = 2 * precision_;
    constexpr real none = std::numeric_limits<real>::infinity();
    for (std::size_t it = 0;; ++it) {
      if (it >= options_.max_iterations) {
        note(check_status::iteration_limit);
        for (state_index s : members) v.lo[s] = z[2 * s], v.hi[s] = none;  // x_k: a lower bound
        return v;
      }
      d_.halo.exchange(comm_, std::span<real>(z), 2);
      bool same = true;
      for (state_index s : members) {
        real x = r[s], y = 0.0;
        for (nnz_index e = d_.row_offsets[s]; e < d_.row_offsets[s + 1]; ++e) {
          const std::size_t t = d_.columns[e];
          x += d_.probabilities[e] * z[2 * t];  // zero outside the maybe states: ψ states and beyond
          y += d_.probabilities[e] * z[2 * t + 1];
        }
        same = same && x == z[2 * s] && y == z[2 * s + 1];
        w[2 * s] = x, w[2 * s + 1] = y;
      }
      z.swap(w);
      ++iterations_;
      real min_ratio = none, max_ratio = 0.0, y_max = 0.0;
      bool bounded = true;
      for (state_index s : members) {
        const real x = z[2 * s], y = z[2 * s + 1];
        if (!(y < 1.0)) {
          bounded = false;
          break;
        }
        min_ratio = std::min(min_ratio, x / (1.0 - y));
        max_ratio = std::max(max_ratio, x / (1.0 - y));
        y_max = std::max(y_max, y);
      }
      std::array<real, 5> red{-min_ratio, max_ratio, y_max, bounded ? 0.0 : 1.0, same ? 0.0 : 1.0};
      comm_.allreduce(std::span<real>(red), MPI_MAX);
      if (red[3] != 0.0) continue;
      min_ratio = -red[0], max_ratio = red[1];
      real width = 0.0;
      for (state_index s : members) {
        const real x = z[2 * s], y = z[2 * s + 1];
        width = std::max(width, (x + y * max_ratio) - (x + y * min_ratio));
      }
      width = comm_.max(width);
      const bool stuck = red[4] == 0.0;
      if (width <= target || stuck) {
        if (stuck) note(check_status::iteration_limit);
        for (state_index s : members) {
          v.lo[s] = z[2 * s] + z[2 * s + 1] * min_ratio;
          v.hi[s] = z[2 * s] + z[2 * s + 1] * max_ratio;
        }
        return v;
      }
    }
  }

  const communicator& comm_;
  const local_dtmc& d_;
  const verify_options& options_;
  std::size_t n_, ext_;
  real precision_;
  local_reverse reverse_;
  check_status status_ = check_status::exact;
  std::size_t iterations_ = 0;
};

}  // namespace detail

/// Checks `property` over the ranks of `comm`; `d` is this rank's block. Collective. Throws
/// `unsupported_property` (on every rank, before communicating) for properties outside the supported set.
/// `R` operators read the block's reward structures (given to `distribute`), not `options.rewards`.
[[nodiscard]] inline check_block_result check(const communicator& comm, const local_dtmc& d, const pctl::property& property,
                                              const verify_options& options = {}) {
  if (!property.formula) throw error("empty property");
  detail::require_supported(property);
  const double comm_start = comm.comm_seconds();
  check_block_result out;
  out.result = detail::block_checker(comm, d, options).run(property);
  out.halo_values = comm.sum(d.halo.size());
  out.comm_s = comm.comm_seconds() - comm_start;
  return out;
}

}  // namespace dtplan::distributed
