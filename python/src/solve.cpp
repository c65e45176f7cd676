// Solvers: dtplan.solve(model, algorithm=..., ...) for MDPs and POMDPs, with the command line's
// algorithm names and defaults (examples/cli/cmd_solve.cpp, solve_pomdp.cpp), their results,
// alpha-vector policies, beliefs and APPL .policy files.
//
// The solvers run without the GIL: other Python threads go on while a solve is in progress.
// A progress callback is called with the GIL held, rate-limited (python_progress).
#include "bindings.hpp"

#include <dtplan/io/appl_policy.hpp>
#include <dtplan/model/unroll_horizon.hpp>
#include <dtplan/solver/belief.hpp>
#include <dtplan/solver/bellman.hpp>
#include <dtplan/solver/pbvi.hpp>
#include <dtplan/solver/policy_iteration.hpp>
#include <dtplan/solver/pomdp_bounds.hpp>
#include <dtplan/solver/pomdp_evaluation.hpp>
#include <dtplan/solver/sarsop.hpp>
#include <dtplan/solver/topological_value_iteration.hpp>
#include <dtplan/solver/value_iteration.hpp>

#include <cmath>
#include <filesystem>
#include <limits>

namespace dtplan::python {

namespace {

/// An MDP solution with the value of the start (as `dtplan solve --json` reports it).
struct mdp_result {
  mdp_solution solution;
  std::string algorithm;
  real epsilon = 0.0;
  real discount = 0.0;
  real value_initial = 0.0;
};

/// A POMDP solution: the alpha vectors (shared, so that `policy` outlives the result) and the bounds.
struct pomdp_result {
  std::shared_ptr<alpha_vector_policy> policy;
  point_based_result r;  // r.policy is moved into `policy`
  std::string algorithm;
  real precision = 0.0;
  std::size_t unrolled_states = 0;  // sarsop with a horizon: the states of the unrolled model
};

bool is_pomdp_algorithm(const std::string& a) { return a == "sarsop" || a == "pbvi" || a == "qmdp" || a == "fib"; }

stop_criteria stop_for(std::optional<double> timeout) {
  if (!timeout) return {};
  if (!(*timeout > 0.0))
    throw error({.message = "invalid timeout", .expected = "a positive number of seconds", .found = std::to_string(*timeout)});
  return time_limit{*timeout};
}

// `dtplan solve MODEL --mdp --algorithm A --epsilon E [--discount G] [--timeout S]`.
mdp_result solve_mdp(const sparse_mdp& m, std::string algorithm, std::optional<real> epsilon_opt,
                     std::optional<real> discount, std::optional<double> timeout, const progress_callback& progress) {
  if (algorithm.empty()) algorithm = "vi";
  const real epsilon = epsilon_opt.value_or(1e-6);
  if (!(epsilon > 0.0))
    throw error({.message = "invalid epsilon", .expected = "a positive bound on |V - V*|", .found = std::to_string(epsilon)});
  const stop_criteria stop = stop_for(timeout);
  mdp_result out;
  if (algorithm == "vi" || algorithm == "gs")
    out.solution = solve(value_iteration{.epsilon = epsilon,
                                         .order = algorithm == "vi" ? sweep_order::jacobi : sweep_order::gauss_seidel,
                                         .discount = discount, .stop = stop, .progress = progress},
                         m);
  else if (algorithm == "topological")
    out.solution = solve(topological_value_iteration{.epsilon = epsilon, .discount = discount, .stop = stop,
                                                     .progress = progress},
                         m);
  else if (algorithm == "pi" || algorithm == "mpi")
    out.solution = solve(policy_iteration{.epsilon = epsilon, .exact_evaluation = algorithm == "pi",
                                          .discount = discount, .stop = stop, .progress = progress},
                         m);
  else
    throw error({.message = "unknown MDP algorithm '" + algorithm + "'", .expected = "one of vi, gs, topological, pi, mpi",
                 .found = algorithm,
                 .hint = is_pomdp_algorithm(algorithm) ? "'" + algorithm + "' solves POMDPs: give a SparsePomdp"
                                                       : std::string()});
  out.algorithm = algorithm;
  out.epsilon = epsilon;
  out.discount = discount.value_or(m.discount());
  out.value_initial = start_value(m, std::span<const real>(out.solution.values));
  return out;
}

// The same POMDP with another discount (as `dtplan solve --discount` makes it).
sparse_pomdp with_discount(const sparse_pomdp& m, real discount) {
  if (!(discount > 0.0 && discount <= 1.0))
    throw error({.message = "invalid discount", .expected = "a number in (0, 1]", .found = std::to_string(discount)});
  auto vec = [](auto span) { return std::vector(span.begin(), span.end()); };
  sparse_mdp mdp(m.num_states(), m.num_actions(), vec(m.row_offsets()), vec(m.columns()), vec(m.probabilities()),
                 vec(m.rewards()), discount, m.initial_belief(), m.metadata());
  return sparse_pomdp(std::move(mdp), m.num_observations(), vec(m.observation_row_offsets()),
                      vec(m.observation_columns()), vec(m.observation_probabilities()));
}

// `dtplan solve MODEL.pomdp --algorithm A --precision P [--timeout S] [--discount G] [--horizon H]`.
pomdp_result solve_pomdp(const sparse_pomdp& loaded, std::string algorithm, std::optional<real> precision_opt,
                         std::optional<real> discount, std::optional<double> timeout_opt,
                         std::optional<std::size_t> horizon, const progress_callback& progress,
                         double progress_interval) {
  const sparse_pomdp changed = discount ? with_discount(loaded, *discount) : sparse_pomdp{};
  const sparse_pomdp& m = discount ? changed : loaded;
  if (algorithm.empty()) algorithm = "sarsop";
  const real precision = precision_opt.value_or(1e-3);
  if (!(precision >= 0.0))
    throw error({.message = "invalid precision", .expected = "a non-negative number", .found = std::to_string(precision)});
  const double timeout = timeout_opt.value_or(std::numeric_limits<double>::infinity());
  if (!(timeout > 0.0))
    throw error({.message = "invalid timeout", .expected = "a positive number of seconds", .found = std::to_string(timeout)});
  if (horizon && *horizon == 0)
    throw error({.message = "invalid horizon", .expected = "a positive number of steps", .found = "0"});
  if (!is_pomdp_algorithm(algorithm))
    throw error({.message = "unknown POMDP algorithm '" + algorithm + "'", .expected = "one of sarsop, pbvi, qmdp, fib",
                 .found = algorithm,
                 .hint = algorithm == "vi" || algorithm == "gs" || algorithm == "topological" || algorithm == "pi" ||
                                 algorithm == "mpi"
                             ? "'" + algorithm + "' is an MDP algorithm: solve model.as_mdp() (observations ignored)"
                             : std::string()});
  if (horizon && algorithm != "sarsop" && algorithm != "pbvi")
    throw error({.message = "horizon is for sarsop and pbvi", .found = algorithm,
                 .hint = "qmdp and fib give infinite-horizon bounds"});
  if (algorithm != "sarsop" && !horizon) require_discounted(m, algorithm);
  const bool unroll = horizon && algorithm == "sarsop";
  const sparse_pomdp unrolled = unroll ? unroll_horizon(m, *horizon) : sparse_pomdp{};
  const sparse_pomdp& solved = unroll ? unrolled : m;

  pomdp_result out;
  point_based_result& r = out.r;
  // Reports: as often as the Python callback asks for them (progress_interval), else every 0.1 s for
  // the Ctrl-C check alone (python_progress). They do not change what the solver computes.
  const double interval = progress_interval;
  if (algorithm == "sarsop") {
    r = solve(sarsop{.precision = precision, .timeout_s = timeout, .progress_interval_s = interval, .progress = progress},
              solved);
  } else if (algorithm == "pbvi") {
    r = solve(pbvi{.horizon = horizon.value_or(0), .precision = precision, .timeout_s = timeout, .progress = progress}, m);
  } else {
    stopwatch clock;
    const q_bound q = algorithm == "qmdp" ? qmdp_upper_bound(m) : fib_upper_bound(m);
    const belief b0 = initial_belief(m);
    real lower = -std::numeric_limits<real>::infinity();
    for (const auto& alpha : blind_lower_bound(m)) lower = std::max(lower, alpha.dot(b0));
    r.policy = q.as_policy();
    r.upper = q.value(b0);
    r.lower = lower;
    r.iterations = q.iterations;
    r.status = solver_status::converged;
    r.time_s = clock.seconds();
  }
  out.policy = std::make_shared<alpha_vector_policy>(std::move(r.policy));
  r.policy = alpha_vector_policy();
  out.algorithm = algorithm;
  out.precision = precision;
  out.unrolled_states = unroll ? solved.num_states() : 0;
  return out;
}

// A belief from a numpy vector of |S| probabilities, a {state: p} dict, or a Belief.
belief belief_of(const py::handle& b, std::size_t num_states) {
  if (py::isinstance<belief>(b)) return b.cast<belief>();
  belief out;
  if (py::isinstance<py::dict>(b)) {
    for (auto [k, v] : b.cast<py::dict>()) {
      const long long s = k.cast<long long>();
      if (s < 0 || static_cast<std::size_t>(s) >= num_states)
        throw error({.message = "belief: state index out of range", .expected = "an index below " + std::to_string(num_states),
                     .found = std::to_string(s)});
      out.add(static_cast<state_index>(s), v.cast<real>());
    }
  } else {
    const auto p = py::array_t<real, py::array::c_style | py::array::forcecast>::ensure(b);
    if (!p || p.ndim() != 1 || static_cast<std::size_t>(p.size()) != num_states)
      throw error({.message = "belief has the wrong shape", .expected = "a vector of " + std::to_string(num_states) + " probabilities",
                   .found = p ? std::to_string(p.size()) + " entries" : "not an array"});
    for (std::size_t s = 0; s < num_states; ++s)
      if (p.data()[s] != 0.0) out.add(static_cast<state_index>(s), p.data()[s]);
  }
  out.check(1e-6);
  return out;
}

py::array_t<real> dense_of(const belief& b, std::size_t num_states) {
  py::array_t<real> a(static_cast<py::ssize_t>(num_states));
  std::fill(a.mutable_data(), a.mutable_data() + num_states, 0.0);
  for (auto [s, p] : b) {
    if (s >= num_states) throw error({.message = "belief state out of range", .expected = "below " + std::to_string(num_states)});
    a.mutable_data()[s] = p;
  }
  return a;
}

/// A belief updater that keeps its POMDP's Python object alive.
struct updater_holder {
  py::object model_ref;
  belief_updater<sparse_pomdp> updater;
};

}  // namespace

void bind_solvers(py::module_& m) {
  // ---- MDP results
  py::class_<mdp_result, std::shared_ptr<mdp_result>>(m, "MdpSolution",
                                                      "What an MDP solver returned (the fields of `dtplan solve --json`).")
      .def_property_readonly("status", [](const mdp_result& r) { return std::string(to_string(r.solution.status)); },
                             "why the solver stopped: converged, iteration_limit, time_limit, diverged")
      .def_property_readonly(
          "values", [](py::object self) { return view(std::span<const real>(self.cast<const mdp_result&>().solution.values), self); },
          "V(s), a read-only numpy view owned by this result")
      .def_property_readonly(
          "policy",
          [](py::object self) { return view(self.cast<const mdp_result&>().solution.policy.actions(), self); },
          "one action per state, a read-only numpy view owned by this result")
      .def_property_readonly("residual", [](const mdp_result& r) { return r.solution.residual; })
      .def_property_readonly("bound", [](const mdp_result& r) { return r.solution.bound; },
                             "guaranteed |values - V*| (inf when not certified)")
      .def_property_readonly("iterations", [](const mdp_result& r) { return r.solution.iterations; })
      .def_property_readonly("time_s", [](const mdp_result& r) { return r.solution.time_s; })
      .def_readonly("algorithm", &mdp_result::algorithm)
      .def_readonly("epsilon", &mdp_result::epsilon)
      .def_readonly("discount", &mdp_result::discount)
      .def_readonly("value_initial", &mdp_result::value_initial, "the value of the start distribution")
      .def("__repr__", [](const mdp_result& r) {
        return "MdpSolution(algorithm='" + r.algorithm + "', status='" + std::string(to_string(r.solution.status)) +
               "', iterations=" + std::to_string(r.solution.iterations) + ", bound=" + std::to_string(r.solution.bound) +
               ", value_initial=" + std::to_string(r.value_initial) + ")";
      });

  // ---- alpha-vector policies
  py::class_<alpha_vector_policy, std::shared_ptr<alpha_vector_policy>>(
      m, "AlphaVectorPolicy", "V(b) = max over alpha of alpha.b; action(b) = the action of the maximising vector.")
      .def(py::init([](py::array_t<real, py::array::c_style | py::array::forcecast> vectors,
                       py::array_t<long long, py::array::c_style | py::array::forcecast> actions) {
             if (vectors.ndim() != 2 || actions.ndim() != 1 || actions.shape(0) != vectors.shape(0))
               throw error({.message = "AlphaVectorPolicy(vectors, actions): wrong shapes",
                            .expected = "vectors (k, num_states) and actions (k,)"});
             std::vector<alpha_vector> out;
             for (py::ssize_t k = 0; k < vectors.shape(0); ++k) {
               if (actions.data()[k] < 0) throw error({.message = "negative action", .found = std::to_string(actions.data()[k])});
               out.push_back({static_cast<action_index>(actions.data()[k]),
                              std::vector<real>(vectors.data() + k * vectors.shape(1), vectors.data() + (k + 1) * vectors.shape(1))});
             }
             return std::make_shared<alpha_vector_policy>(std::move(out));
           }),
           py::arg("vectors"), py::arg("actions"))
      .def("__len__", &alpha_vector_policy::size)
      .def_property_readonly("num_states", &alpha_vector_policy::num_states)
      .def_property_readonly(
          "vectors",
          [](const alpha_vector_policy& p) {
            py::array_t<real> a({static_cast<py::ssize_t>(p.size()), static_cast<py::ssize_t>(p.num_states())});
            for (std::size_t k = 0; k < p.size(); ++k) {
              const auto& v = p.vectors()[k];
              real* row = a.mutable_data() + k * p.num_states();
              if (!p.slices() || v.observed_state == no_observed_state) {
                std::copy(v.values.begin(), v.values.end(), row);
                continue;
              }
              // A vector kept on one slice (mixed observability): its values there, the floor elsewhere.
              std::fill(row, row + p.num_states(), p.off_slice_value());
              const auto& members = p.slices()->members[v.observed_state];
              for (std::size_t i = 0; i < members.size(); ++i) row[members[i]] = v.values[i];
            }
            return a;
          },
          "the alpha vectors as a (k, num_states) array (a copy; a vector the solver kept on one slice of a "
          "model with mixed observability is min R / (1 - discount) off it)")
      .def_property_readonly(
          "actions",
          [](const alpha_vector_policy& p) {
            py::array_t<std::uint32_t> a(static_cast<py::ssize_t>(p.size()));
            for (std::size_t k = 0; k < p.size(); ++k) a.mutable_data()[k] = p.vectors()[k].action;
            return a;
          },
          "the action tag of each vector")
      .def(
          "action", [](const alpha_vector_policy& p, py::handle b) { return action(p, belief_of(b, p.num_states())); },
          py::arg("belief"), "The action of the vector maximising alpha.b (the first on ties).")
      .def(
          "value", [](const alpha_vector_policy& p, py::handle b) { return value(p, belief_of(b, p.num_states())); },
          py::arg("belief"), "max over alpha of alpha.b.")
      .def(
          "best", [](const alpha_vector_policy& p, py::handle b) { return p.best(belief_of(b, p.num_states())); },
          py::arg("belief"), "The index of the maximising vector.")
      .def("__repr__", [](const alpha_vector_policy& p) {
        return "AlphaVectorPolicy(" + std::to_string(p.size()) + " vectors over " + std::to_string(p.num_states()) +
               " states)";
      });

  // ---- POMDP results
  py::class_<pomdp_result, std::shared_ptr<pomdp_result>>(
      m, "PomdpSolution", "What a POMDP solver returned: the bounds at the start belief and the alpha-vector policy.")
      .def_property_readonly("status", [](const pomdp_result& r) { return std::string(to_string(r.r.status)); })
      .def_readonly("policy", &pomdp_result::policy)
      .def_property_readonly("lower", [](const pomdp_result& r) { return r.r.lower; },
                             "the value at b0 of the executable policy (<= V*(b0))")
      .def_property_readonly("upper", [](const pomdp_result& r) { return r.r.upper; }, ">= V*(b0) (inf when none)")
      .def_property_readonly("bound", [](const pomdp_result& r) { return r.r.gap(); }, "upper - lower")
      .def_property_readonly("gap", [](const pomdp_result& r) { return r.r.gap(); }, "upper - lower")
      .def_property_readonly("time_s", [](const pomdp_result& r) { return r.r.time_s; })
      .def_property_readonly("iterations", [](const pomdp_result& r) { return r.r.iterations; })
      .def_property_readonly("backups", [](const pomdp_result& r) { return r.r.backups; })
      .def_property_readonly("beliefs", [](const pomdp_result& r) { return r.r.beliefs; })
      .def_property_readonly("upper_points", [](const pomdp_result& r) { return r.r.upper_points; })
      .def_readonly("algorithm", &pomdp_result::algorithm)
      .def_readonly("precision", &pomdp_result::precision)
      .def_readonly("unrolled_states", &pomdp_result::unrolled_states,
                    "sarsop with a horizon: the states of the unrolled model the policy is for (else 0)")
      .def("__repr__", [](const pomdp_result& r) {
        return "PomdpSolution(algorithm='" + r.algorithm + "', status='" + std::string(to_string(r.r.status)) +
               "', lower=" + std::to_string(r.r.lower) + ", upper=" + std::to_string(r.r.upper) +
               ", alpha_vectors=" + std::to_string(r.policy->size()) + ")";
      });

  m.def(
      "solve",
      [](py::object model, std::string algorithm, std::optional<real> epsilon, std::optional<real> precision,
         std::optional<real> discount, std::optional<double> timeout, std::optional<std::size_t> horizon,
         py::object progress, double progress_interval) -> py::object {
        const progress_callback callback = python_progress(progress, progress_interval);
        if (py::isinstance<sparse_pomdp>(model)) {
          if (epsilon)
            throw error({.message = "epsilon is an MDP option", .hint = "use precision for POMDP algorithms"});
          const auto& p = model.cast<const sparse_pomdp&>();
          pomdp_result r;
          {
            py::gil_scoped_release release;
            r = solve_pomdp(p, algorithm, precision, discount, timeout, horizon, callback,
                            progress.is_none() ? 0.1 : progress_interval);
          }
          return py::cast(std::make_shared<pomdp_result>(std::move(r)));
        }
        if (py::isinstance<sparse_mdp>(model)) {
          if (precision)
            throw error({.message = "precision is a POMDP option", .hint = "use epsilon for MDP algorithms"});
          if (horizon)
            throw error({.message = "horizon is a POMDP option (sarsop, pbvi)",
                         .hint = "the MDP solvers solve the discounted infinite-horizon problem"});
          const auto& x = model.cast<const sparse_mdp&>();
          mdp_result r;
          {
            py::gil_scoped_release release;
            r = solve_mdp(x, algorithm, epsilon, discount, timeout, callback);
          }
          return py::cast(std::make_shared<mdp_result>(std::move(r)));
        }
        throw error({.message = "solve: not a model", .expected = "a SparseMdp or SparsePomdp",
                     .found = std::string(py::str(model.get_type()))});
      },
      py::arg("model"), py::kw_only(), py::arg("algorithm") = "", py::arg("epsilon") = py::none(),
      py::arg("precision") = py::none(), py::arg("discount") = py::none(), py::arg("timeout") = py::none(),
      py::arg("horizon") = py::none(), py::arg("progress") = py::none(), py::arg("progress_interval") = 0.5,
      "Solves an MDP or a POMDP with the command line's algorithms and defaults (`dtplan solve`).\n\n"
      "SparseMdp: algorithm 'vi' (default; Jacobi value iteration with McQueen bounds), 'gs'\n"
      "  (Gauss-Seidel), 'topological', 'pi' (policy iteration, exact evaluation), 'mpi'; epsilon the\n"
      "  guaranteed |V - V*| (default 1e-6). Returns an MdpSolution.\n"
      "SparsePomdp: algorithm 'sarsop' (default), 'pbvi', 'qmdp', 'fib'; precision the target gap at the\n"
      "  start belief (default 1e-3); horizon H solves the H-step problem. Returns a PomdpSolution.\n"
      "  (For an MDP algorithm on a POMDP, solve model.as_mdp().)\n"
      "discount overrides the model's; timeout is a wall-clock limit in seconds.\n"
      "progress: a function called with a ProgressReport at most every progress_interval seconds, with\n"
      "the GIL held; an exception it raises stops the solver and propagates. The solver itself runs\n"
      "without the GIL. Ctrl-C raises KeyboardInterrupt (where `dtplan solve` reports the bounds reached\n"
      "with the status 'interrupted').");

  // ---- beliefs
  py::class_<belief>(m, "Belief", "A sparse distribution over the states of a POMDP.")
      .def(py::init([](py::object b, std::optional<std::size_t> num_states) {
             if (py::isinstance<py::dict>(b))
               return belief_of(b, num_states.value_or(std::numeric_limits<state_index>::max()));
             const auto p = py::array_t<real, py::array::c_style | py::array::forcecast>::ensure(b);
             if (!p || p.ndim() != 1) throw error({.message = "Belief: expected a 1-D vector of probabilities or a dict"});
             return belief_of(b, static_cast<std::size_t>(p.size()));
           }),
           py::arg("probabilities"), py::arg("num_states") = py::none(),
           "From a dense vector of probabilities, or a {state: probability} dict.")
      .def_property_readonly("states",
                             [](const belief& b) {
                               std::vector<state_index> s;
                               for (auto [i, p] : b) s.push_back(i);
                               return copy_of(std::span<const state_index>(s));
                             })
      .def_property_readonly("probabilities",
                             [](const belief& b) {
                               std::vector<real> q;
                               for (auto [i, p] : b) q.push_back(p);
                               return copy_of(std::span<const real>(q));
                             })
      .def("to_numpy", &dense_of, py::arg("num_states"), "The belief as a dense vector of num_states probabilities.")
      .def("__len__", [](const belief& b) { return b.size(); })
      .def("__repr__", [](const belief& b) {
        std::string out = "Belief({";
        std::size_t k = 0;
        for (auto [s, p] : b) {
          if (k++ == 8) {
            out += ", ...";
            break;
          }
          out += (k > 1 ? ", " : "") + std::to_string(s) + ": " + std::to_string(p);
        }
        return out + "})";
      });

  m.def(
      "initial_belief", [](const sparse_pomdp& p) { return initial_belief(p); }, py::arg("pomdp"),
      "The start belief b0, renormalised (as the solvers use it).");

  py::class_<updater_holder, std::shared_ptr<updater_holder>>(
      m, "BeliefUpdater",
      "Belief updates on one POMDP: tau(b, a, o) and P(o | b, a), with reused scratch vectors.\n"
      "Not thread-safe: give each thread its own updater.")
      .def(py::init([](py::object pomdp) {
             const auto& p = pomdp.cast<const sparse_pomdp&>();
             return std::make_shared<updater_holder>(updater_holder{pomdp, belief_updater<sparse_pomdp>(p)});
           }),
           py::arg("pomdp"))
      .def(
          "update",
          [](updater_holder& u, py::handle b, action_index a, observation_index o) {
            return update(u.updater, belief_of(b, u.updater.model().num_states()), a, o);
          },
          py::arg("belief"), py::arg("action"), py::arg("observation"),
          "tau(b, a, o); raises dtplan.Error when P(o | b, a) = 0 or an index is out of range.")
      .def(
          "observation_probability",
          [](updater_holder& u, py::handle b, action_index a, observation_index o) {
            if (a >= u.updater.model().num_actions() || o >= u.updater.model().num_observations())
              throw error({.message = "observation_probability: index out of range"});
            return u.updater.observation_probability(belief_of(b, u.updater.model().num_states()), a, o);
          },
          py::arg("belief"), py::arg("action"), py::arg("observation"), "P(o | b, a).")
      .def(
          "predict",
          [](updater_holder& u, py::handle b, action_index a) {
            if (a >= u.updater.model().num_actions()) throw error({.message = "predict: action index out of range"});
            return u.updater.predict(belief_of(b, u.updater.model().num_states()), a);
          },
          py::arg("belief"), py::arg("action"), "The predicted next-state distribution sum_s T(. | s, a) b(s).");

  // ---- evaluating a belief policy
  m.def(
      "simulate",
      [](const sparse_pomdp& p, std::shared_ptr<alpha_vector_policy> policy, std::size_t episodes, std::size_t horizon,
         std::uint64_t seed) {
        // The checks of `dtplan simulate MODEL POLICY`.
        if (policy->num_states() != p.num_states())
          throw error({.message = "the policy does not fit the model",
                       .expected = std::to_string(p.num_states()) + " values per vector (the model's states)",
                       .found = std::to_string(policy->num_states()),
                       .hint = "give the model the policy was computed for"});
        for (const auto& v : policy->vectors())
          if (v.action >= p.num_actions())
            throw error({.message = "the policy uses action " + std::to_string(v.action),
                         .expected = "actions below " + std::to_string(p.num_actions())});
        if (episodes == 0) throw error({.message = "invalid episodes", .expected = "at least 1", .found = "0"});
        simulation_result r;
        {
          py::gil_scoped_release release;
          r = simulate_policy(p, *policy, {.episodes = episodes, .horizon = horizon, .seed = seed});
        }
        py::dict out;
        out["episodes"] = r.episodes;
        out["horizon"] = r.horizon;
        out["seed"] = seed;
        out["mean"] = r.mean;
        out["half_width"] = r.half_width;
        out["low"] = r.low();
        out["high"] = r.high();
        out["stddev"] = r.stddev;
        return out;
      },
      py::arg("pomdp"), py::arg("policy"), py::kw_only(), py::arg("episodes") = 1000, py::arg("horizon") = 0,
      py::arg("seed") = 1,
      "Monte-Carlo evaluation of an alpha-vector policy on a POMDP, as `dtplan simulate MODEL POLICY`:\n"
      "episodes from states drawn from b0, the policy's action at the tracked belief, the mean of\n"
      "sum_t gamma^t R(s_t, a_t) over horizon steps (0: until gamma^t < 1e-3) and its 95% interval\n"
      "(keys of `dtplan simulate --json`). Episode k draws from a generator seeded with (seed, k).");
  m.def(
      "evaluate",
      [](const sparse_pomdp& p, std::shared_ptr<alpha_vector_policy> policy, real tolerance, std::size_t max_beliefs) {
        exact_evaluation_result r;
        {
          py::gil_scoped_release release;
          r = evaluate_policy_exact(p, *policy, {.tolerance = tolerance, .max_beliefs = max_beliefs});
        }
        py::dict out;
        out["lower"] = r.lower;
        out["upper"] = r.upper;
        out["horizon"] = r.horizon;
        out["beliefs"] = r.beliefs;
        return out;
      },
      py::arg("pomdp"), py::arg("policy"), py::kw_only(), py::arg("tolerance") = 1e-6, py::arg("max_beliefs") = 2000000,
      "The value at b0 of following the policy, exactly, as an interval [lower, upper] of width <= tolerance\n"
      "(the belief tree the policy reaches; small discounted models).");

  // ---- APPL .policy files
  m.def(
      "read_policy", [](const std::filesystem::path& path) { return std::make_shared<alpha_vector_policy>(read_appl_policy(path)); },
      py::arg("path"), "Reads an APPL .policy file (what SARSOP and `dtplan solve --policy` write).");
  m.def(
      "write_policy",
      [](const alpha_vector_policy& p, const std::filesystem::path& path, std::string model, int precision) {
        write_appl_policy(p, path, {.model = std::move(model), .precision = precision});
      },
      py::arg("policy"), py::arg("path"), py::kw_only(), py::arg("model") = "model", py::arg("precision") = 0,
      "Writes an APPL .policy file (shortest exact decimals unless precision is given).");
}

}  // namespace dtplan::python
