// Verification: induce(mdp, policy), check(dtmc, property), counterexample(...), and
// safety-constrained synthesis (solve_constrained, min_risk). Checking runs without the GIL.
#include "bindings.hpp"
#include "write_chain.hpp"

#include <dtplan/verify/constrained.hpp>
#include <dtplan/verify/counterexample.hpp>
#include <dtplan/verify/induced_dtmc.hpp>
#include <dtplan/verify/pctl_parser.hpp>

namespace dtplan::python {

struct induced_chain {
  py::object model_ref;  // keeps the SparseMdp / SparsePomdp (and so `model`) alive
  const sparse_mdp* model = nullptr;
  std::unique_ptr<deterministic_policy> deterministic;
  std::unique_ptr<randomised_policy> randomised;
  std::optional<induced_dtmc<sparse_mdp, deterministic_policy>> by_deterministic;
  std::optional<induced_dtmc<sparse_mdp, randomised_policy>> by_randomised;

  template <class F>
  decltype(auto) visit(F&& f) const {
    if (by_deterministic) return f(*by_deterministic);
    return f(*by_randomised);
  }
  template <class F>
  decltype(auto) visit_mutable(F&& f) {
    if (by_deterministic) return f(*by_deterministic);
    return f(*by_randomised);
  }
  ~induced_chain() {
    py::gil_scoped_acquire gil;
    model_ref = py::object();
  }
};

std::optional<deterministic_policy> deterministic_policy_of(const py::handle& policy, std::size_t num_states,
                                                            std::size_t num_actions) {
  py::object p = py::reinterpret_borrow<py::object>(policy);
  if (py::hasattr(p, "policy") && py::hasattr(p, "values")) p = p.attr("policy");  // an MdpSolution
  const py::array a = py::array::ensure(p);
  if (!a || a.ndim() != 1) return std::nullopt;
  if (a.dtype().kind() != 'i' && a.dtype().kind() != 'u')
    throw error({.message = "a deterministic policy is an array of action indices",
                 .found = "elements of type " + std::string(py::str(a.dtype()))});
  if (static_cast<std::size_t>(a.size()) != num_states)
    throw error({.message = "the policy does not fit the model", .expected = "one action for each of the " +
                                                                                 std::to_string(num_states) + " states",
                 .found = std::to_string(a.size()) + " actions"});
  const auto idx = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<action_index> actions(num_states);
  for (std::size_t s = 0; s < num_states; ++s) {
    const long long x = idx.data()[s];
    if (x < 0 || static_cast<std::size_t>(x) >= num_actions)
      throw error({.message = "the policy chooses an action the model does not have in state " + std::to_string(s),
                   .expected = "an action below " + std::to_string(num_actions), .found = std::to_string(x)});
    actions[s] = static_cast<action_index>(x);
  }
  return deterministic_policy(std::move(actions));
}

namespace {

randomised_policy randomised_policy_of(const py::handle& policy, std::size_t num_states, std::size_t num_actions) {
  const auto p = py::array_t<real, py::array::c_style | py::array::forcecast>::ensure(policy);
  if (!p || p.ndim() != 2 || static_cast<std::size_t>(p.shape(0)) != num_states ||
      static_cast<std::size_t>(p.shape(1)) != num_actions)
    throw error({.message = "the policy does not fit the model",
                 .expected = "a 1-D array of actions, or a (" + std::to_string(num_states) + ", " +
                             std::to_string(num_actions) + ") array of action probabilities",
                 .found = p ? std::to_string(p.ndim()) + "-D array" : "not an array"});
  std::vector<sparse_distribution> rows(num_states);
  for (std::size_t s = 0; s < num_states; ++s)
    for (std::size_t a = 0; a < num_actions; ++a)
      if (const real q = p.data()[s * num_actions + a]; q != 0.0) rows[s].add(static_cast<action_index>(a), q);
  return randomised_policy(std::move(rows));
}

py::array_t<real> dense_policy(const randomised_policy& p, std::size_t num_actions) {
  py::array_t<real> a({static_cast<py::ssize_t>(p.num_states()), static_cast<py::ssize_t>(num_actions)});
  std::fill(a.mutable_data(), a.mutable_data() + a.size(), 0.0);
  for (std::size_t s = 0; s < p.num_states(); ++s)
    for (auto [act, q] : p.distribution(static_cast<state_index>(s))) a.mutable_data()[s * num_actions + act] += q;
  return a;
}

}  // namespace

std::shared_ptr<induced_chain> make_induced(py::object model, const sparse_mdp& m, py::object policy, py::object labels,
                                            bool name_labels) {
  auto out = std::make_shared<induced_chain>();
  out->model_ref = model;
  out->model = &m;
  std::vector<state_label> extra;
  std::vector<std::shared_ptr<state_set>> sets;
  if (name_labels)  // as `dtplan check --model M --policy P`: each named state is a label
    for (std::size_t s = 0; s < m.metadata().state_names.size(); ++s)
      extra.push_back({m.metadata().state_names[s], [s](state_index t) { return t == s; }});
  if (!labels.is_none())
    for (auto [name, states] : labels.cast<py::dict>()) {
      const std::string label = py::str(name);
      auto set = std::make_shared<state_set>(state_set_of(states, m.num_states(), ("label \"" + label + "\"").c_str()));
      sets.push_back(set);
      extra.push_back({label, [set](state_index s) { return set->contains(s); }});
    }
  if (auto d = deterministic_policy_of(policy, m.num_states(), m.num_actions())) {
    out->deterministic = std::make_unique<deterministic_policy>(std::move(*d));
    out->by_deterministic.emplace(m, *out->deterministic, std::span<const state_label>(extra));
  } else {
    out->randomised = std::make_unique<randomised_policy>(randomised_policy_of(policy, m.num_states(), m.num_actions()));
    out->by_randomised.emplace(m, *out->randomised, std::span<const state_label>(extra));
  }
  return out;
}

bool write_if_induced(const py::object& model, const std::filesystem::path& path) {
  if (!py::isinstance<induced_chain>(model)) return false;
  const auto& c = model.cast<const induced_chain&>();
  c.visit([&](const auto& chain) {
    const std::vector<prism_reward_structure> rewards{
        {"reward", std::vector<real>(chain.state_rewards().begin(), chain.state_rewards().end()), {}}};
    write_chain(chain, path, rewards);
  });
  return true;
}

namespace {

struct check_output {
  check_result r;
  std::string property;
  std::string method;
};

verify_options options_for(real precision, std::optional<real> min_precision, bool exact, std::optional<std::size_t> max_iterations) {
  // As `dtplan check --precision E [--min-precision M] [--exact]`.
  verify_options options;
  options.precision = precision;
  if (!(precision > 0.0))
    throw error({.message = "invalid precision", .expected = "a positive number", .found = std::to_string(precision)});
  if (min_precision) options.min_precision = *min_precision;
  if (!(options.min_precision > 0.0))
    throw error({.message = "invalid min_precision", .expected = "a positive number"});
  options.min_precision = std::min(options.min_precision, options.precision);
  if (exact) options.method = solution_method::sparse_lu;
  if (max_iterations) options.max_iterations = *max_iterations;
  return options;
}

py::object check_any(py::object model, const std::string& text, real precision, std::optional<real> min_precision,
                     bool exact, std::optional<std::size_t> max_iterations) {
  verify_options options = options_for(precision, min_precision, exact, max_iterations);
  const pctl::property property = pctl::parse(text);
  auto out = std::make_shared<check_output>();
  out->property = property.text;
  out->method = exact ? "sparse_lu" : "interval_iteration";
  if (py::isinstance<dtmc_model>(model)) {
    const auto& d = model.cast<const dtmc_model&>();
    options.rewards = d.rewards;
    py::gil_scoped_release release;
    out->r = check(d.chain, property, options);
  } else if (py::isinstance<induced_chain>(model)) {
    const auto& c = model.cast<const induced_chain&>();
    py::gil_scoped_release release;
    out->r = c.visit([&](const auto& chain) { return check(chain, property, options); });
  } else {
    throw error({.message = "check: not a DTMC", .expected = "a SparseDtmc or an InducedDtmc (dtplan.induce(mdp, policy))",
                 .found = std::string(py::str(model.get_type()))});
  }
  return py::cast(out);
}

struct counterexample_output {
  counterexample_result r;
  std::optional<std::shared_ptr<dtmc_model>> subsystem;
};

py::object counterexample_any(py::object model, const std::string& text, std::size_t max_paths, bool subsystem,
                              real precision) {
  const pctl::property property = pctl::parse(text);
  const counterexample_options options{.max_paths = max_paths, .subsystem = subsystem, .precision = precision};
  auto out = std::make_shared<counterexample_output>();
  if (py::isinstance<dtmc_model>(model)) {
    const auto& d = model.cast<const dtmc_model&>();
    py::gil_scoped_release release;
    out->r = counterexample(d.chain, property, options);
  } else if (py::isinstance<induced_chain>(model)) {
    const auto& c = model.cast<const induced_chain&>();
    py::gil_scoped_release release;
    out->r = c.visit([&](const auto& chain) { return counterexample(chain, property, options); });
  } else {
    throw error({.message = "counterexample: not a DTMC", .expected = "a SparseDtmc or an InducedDtmc",
                 .found = std::string(py::str(model.get_type()))});
  }
  if (out->r.subsystem) out->subsystem = std::make_shared<dtmc_model>(dtmc_model{out->r.subsystem->dtmc, {}});
  return py::cast(out);
}

struct constrained_output {
  constrained_result r;
  std::size_t num_actions = 0;
};

}  // namespace

void bind_verify(py::module_& m) {
  py::class_<induced_chain, std::shared_ptr<induced_chain>>(
      m, "InducedDtmc",
      "The DTMC a policy induces on an MDP: P(s, s') = sum_a pi(a | s) T(s' | s, a), a view over the\n"
      "model's rows (kept alive by this object). Labels: 'init' and those given to induce(); state\n"
      "rewards R(s, pi(s)).")
      .def_property_readonly("num_states", [](const induced_chain& c) { return c.model->num_states(); })
      .def_property_readonly("num_transitions", [](const induced_chain& c) { return c.visit([](const auto& x) { return x.num_transitions(); }); })
      .def(
          "successors",
          [](const induced_chain& c, state_index s) {
            if (s >= c.model->num_states()) throw error({.message = "state index out of range"});
            std::vector<state_index> next;
            std::vector<real> p;
            c.visit([&](const auto& x) {
              for (auto [t, q] : x.successors(s)) next.push_back(t), p.push_back(q);
            });
            return py::make_tuple(copy_of(std::span<const state_index>(next)), copy_of(std::span<const real>(p)));
          },
          py::arg("s"), "P(s, .) as (next_states, probabilities) (copies).")
      .def_property_readonly("labels",
                             [](const induced_chain& c) {
                               py::dict out;
                               c.visit([&](const auto& x) {
                                 for (const auto& [name, set] : x.labels()) out[py::str(name)] = mask_of(set);
                               });
                               return out;
                             })
      .def(
          "add_label",
          [](induced_chain& c, const std::string& name, py::handle states) {
            c.visit_mutable([&](auto& x) { x.add_label(name, state_set_of(states, c.model->num_states(), name.c_str())); });
          },
          py::arg("name"), py::arg("states"), "Adds (or replaces) a label: a bool mask or state indices.")
      .def_property_readonly("state_rewards",
                             [](py::object self) {
                               const auto& c = self.cast<const induced_chain&>();
                               return c.visit([&](const auto& x) { return view(x.state_rewards(), self); });
                             })
      .def_property_readonly("policy",
                             [](const induced_chain& c) -> py::object {
                               if (c.deterministic) return copy_of(c.deterministic->actions());
                               return dense_policy(*c.randomised, c.model->num_actions());
                             })
      .def("__repr__", [](const induced_chain& c) {
        return std::string("InducedDtmc(num_states=") + std::to_string(c.model->num_states()) + ", policy=" +
               (c.deterministic ? "deterministic" : "randomised") + ")";
      });

  m.def(
      "induce",
      [](py::object model, py::object policy, py::object labels, bool name_labels) {
        return make_induced(model, mdp_of(model), policy, labels, name_labels);
      },
      py::arg("mdp"), py::arg("policy"), py::kw_only(), py::arg("labels") = py::none(), py::arg("name_labels") = false,
      "The DTMC `policy` induces on `mdp` (a SparseMdp, or a SparsePomdp's underlying MDP): a view over\n"
      "the model, not a copy. policy: a 1-D array of actions (or an MdpSolution) for a deterministic\n"
      "policy, a (num_states, num_actions) array of probabilities for a randomised one.\n"
      "labels: {name: bool mask or state indices}; 'init' is added (the start distribution's support);\n"
      "name_labels=True also makes each named state of the model a label, as `dtplan check --model` does.");

  py::class_<check_output, std::shared_ptr<check_output>>(m, "CheckResult",
                                                          "The answer of check(): at the initial distribution and per state.")
      .def_property_readonly("value", [](const check_output& c) { return c.r.value; }, "at the initial distribution")
      .def_property_readonly("error_bound", [](const check_output& c) { return c.r.error_bound; },
                             "|value - exact| <= error_bound")
      .def_property_readonly("is_query", [](const check_output& c) { return c.r.is_query; })
      .def_property_readonly("holds", [](const check_output& c) { return c.r.holds; },
                             "a P~p / Boolean property holds in every initial state (queries: False)")
      .def_property_readonly("undecided", [](const check_output& c) { return c.r.undecided; })
      .def_property_readonly("undecided_states", [](const check_output& c) { return c.r.undecided_states; })
      .def_property_readonly("precision", [](const check_output& c) { return c.r.precision; })
      .def_property_readonly("status", [](const check_output& c) { return std::string(to_string(c.r.status)); })
      .def_property_readonly("iterations", [](const check_output& c) { return c.r.iterations; })
      .def_property_readonly("time_s", [](const check_output& c) { return c.r.time_s; })
      .def_property_readonly("num_states", [](const check_output& c) { return c.r.num_states; })
      .def_readonly("property", &check_output::property)
      .def_readonly("method", &check_output::method)
      .def_property_readonly("values", [](py::object self) { return view(std::span<const real>(self.cast<const check_output&>().r.values), self); },
                             "per state: the midpoint of [lower, upper] (read-only view)")
      .def_property_readonly("lower", [](py::object self) { return view(std::span<const real>(self.cast<const check_output&>().r.lower), self); })
      .def_property_readonly("upper", [](py::object self) { return view(std::span<const real>(self.cast<const check_output&>().r.upper), self); })
      .def_property_readonly("satisfied",
                             [](const check_output& c) -> py::object {
                               if (c.r.is_query) return py::none();
                               return mask_of(c.r.satisfied);
                             },
                             "per state: the formula holds (Boolean formulas; None for a query)")
      .def("__repr__", [](const check_output& c) {
        return "CheckResult(property='" + c.property + "', value=" + std::to_string(c.r.value) +
               ", error_bound=" + std::to_string(c.r.error_bound) + ", status='" + to_string(c.r.status) + "')";
      });

  m.def("check", &check_any, py::arg("dtmc"), py::arg("property"), py::kw_only(), py::arg("precision") = 1e-6,
        py::arg("min_precision") = py::none(), py::arg("exact") = false, py::arg("max_iterations") = py::none(),
        "PCTL model checking of a DTMC (SparseDtmc or InducedDtmc), as `dtplan check`: the property in\n"
        "PRISM's syntax (P=? [ F \"unsafe\" ], P<=0.01 [ F<=20 \"collision\" ], R=? [ F \"goal\" ], ...).\n"
        "precision bounds |value - exact| (default 1e-6); an undecided P~p is refined down to\n"
        "min_precision (default 1e-15); exact=True solves with sparse LU and a certified bound.\n"
        "Raises dtplan.Error for a malformed property (naming the column) or an unknown label.");

  py::class_<counterexample_output, std::shared_ptr<counterexample_output>>(
      m, "Counterexample", "The most probable paths into psi, and a critical subsystem.")
      .def_property_readonly("status", [](const counterexample_output& c) { return std::string(to_string(c.r.status)); })
      .def_property_readonly("paths",
                             [](const counterexample_output& c) {
                               py::list out;
                               for (const auto& p : c.r.paths)
                                 out.append(py::make_tuple(p.probability, copy_of(std::span<const state_index>(p.states))));
                               return out;
                             },
                             "[(probability, states)] in order of decreasing probability")
      .def_property_readonly("mass", [](const counterexample_output& c) { return c.r.mass; })
      .def_property_readonly("threshold", [](const counterexample_output& c) { return c.r.threshold; })
      .def_property_readonly("strict", [](const counterexample_output& c) { return c.r.strict; })
      .def_property_readonly("probability", [](const counterexample_output& c) { return c.r.probability; })
      .def_property_readonly("probability_error", [](const counterexample_output& c) { return c.r.probability_error; })
      .def_property_readonly("violated", [](const counterexample_output& c) { return c.r.violated; })
      .def_property_readonly("subsystem_states",
                             [](const counterexample_output& c) -> py::object {
                               if (!c.r.subsystem) return py::none();
                               return copy_of(std::span<const state_index>(c.r.subsystem->states));
                             })
      .def_property_readonly("subsystem_probability",
                             [](const counterexample_output& c) -> py::object {
                               if (!c.r.subsystem) return py::none();
                               return py::float_(c.r.subsystem->probability);
                             })
      .def_property_readonly("subsystem", [](const counterexample_output& c) -> py::object {
        if (!c.subsystem) return py::none();
        return py::cast(*c.subsystem);
      },
                             "the critical subsystem as a SparseDtmc (its last state 'outside'), or None")
      .def("__repr__", [](const counterexample_output& c) {
        return "Counterexample(status='" + std::string(to_string(c.r.status)) + "', paths=" + std::to_string(c.r.paths.size()) +
               ", mass=" + std::to_string(c.r.mass) + ", probability=" + std::to_string(c.r.probability) + ")";
      });

  m.def("counterexample", &counterexample_any, py::arg("dtmc"), py::arg("property"), py::kw_only(),
        py::arg("max_paths") = 100000, py::arg("subsystem") = true, py::arg("precision") = 1e-10,
        "A counterexample for P<=p [ F psi ] / P<=p [ phi U psi ] / P<p [...] (or P=? [...]: the most\n"
        "probable paths): paths in order of decreasing probability until their mass exceeds p, and a\n"
        "critical subsystem.");

  py::class_<constrained_output, std::shared_ptr<constrained_output>>(
      m, "ConstrainedSolution", "Maximal reward subject to P(F unsafe) <= epsilon (verify/constrained.hpp).")
      .def_property_readonly("status", [](const constrained_output& c) { return std::string(to_string(c.r.status)); })
      .def_property_readonly("policy", [](const constrained_output& c) { return dense_policy(c.r.policy, c.num_actions); },
                             "the answer: a (num_states, num_actions) array of action probabilities")
      .def_property_readonly("feasible_policy", [](const constrained_output& c) { return copy_of(c.r.feasible_policy.actions()); },
                             "the deterministic policy with risk <= epsilon")
      .def_property_readonly("infeasible_policy", [](const constrained_output& c) { return copy_of(c.r.infeasible_policy.actions()); })
      .def_property_readonly("mixing_state", [](const constrained_output& c) { return c.r.mixing_state; })
      .def_property_readonly("mixing_probability", [](const constrained_output& c) { return c.r.mixing_probability; })
      .def_property_readonly("reward", [](const constrained_output& c) { return c.r.reward; })
      .def_property_readonly("risk", [](const constrained_output& c) { return c.r.risk; })
      .def_property_readonly("checked_risk", [](const constrained_output& c) { return c.r.checked_risk; })
      .def_property_readonly("checked_risk_error", [](const constrained_output& c) { return c.r.checked_risk_error; })
      .def_property_readonly("meets_epsilon", [](const constrained_output& c) { return c.r.meets_epsilon; })
      .def_property_readonly("upper_bound", [](const constrained_output& c) { return c.r.upper_bound; })
      .def_property_readonly("min_risk", [](const constrained_output& c) { return c.r.min_risk; })
      .def_property_readonly("time_s", [](const constrained_output& c) { return c.r.time_s; })
      .def("__repr__", [](const constrained_output& c) {
        return "ConstrainedSolution(status='" + std::string(to_string(c.r.status)) + "', reward=" + std::to_string(c.r.reward) +
               ", risk=" + std::to_string(c.r.risk) + ", meets_epsilon=" + (c.r.meets_epsilon ? "True" : "False") + ")";
      });

  m.def(
      "solve_constrained",
      [](py::object model, py::handle unsafe, real epsilon, std::optional<real> discount, real precision) {
        const sparse_mdp& x = mdp_of(model);
        if (!(epsilon >= 0.0 && epsilon <= 1.0))
          throw error({.message = "invalid epsilon", .expected = "a probability in [0, 1]", .found = std::to_string(epsilon)});
        const state_set set = state_set_of(unsafe, x.num_states(), "unsafe");
        auto out = std::make_shared<constrained_output>();
        out->num_actions = x.num_actions();
        const constrained_options o{.epsilon = epsilon, .discount = discount, .precision = precision};
        py::gil_scoped_release release;
        out->r = solve_constrained(x, set, o);
        return out;
      },
      py::arg("mdp"), py::arg("unsafe"), py::kw_only(), py::arg("epsilon") = 0.01, py::arg("discount") = py::none(),
      py::arg("precision") = 1e-10,
      "Safety-constrained synthesis: the policy of maximal expected reward with P(F unsafe) <= epsilon\n"
      "(at most one randomised state), or the risk-minimising one when no policy meets epsilon.\n"
      "unsafe: a bool mask or the indices of the unsafe states.");

  m.def(
      "min_risk",
      [](py::object model, py::handle unsafe, real precision) {
        const sparse_mdp& x = mdp_of(model);
        const state_set set = state_set_of(unsafe, x.num_states(), "unsafe");
        min_risk_result r;
        {
          py::gil_scoped_release release;
          r = min_risk(x, set, precision);
        }
        py::dict out;
        out["value"] = r.value;
        out["error_bound"] = r.error_bound;
        out["lower"] = copy_of(std::span<const real>(r.lower));
        out["upper"] = copy_of(std::span<const real>(r.upper));
        out["policy"] = copy_of(r.policy.actions());
        out["iterations"] = r.iterations;
        return out;
      },
      py::arg("mdp"), py::arg("unsafe"), py::kw_only(), py::arg("precision") = 1e-10,
      "Pmin(F unsafe) and a policy achieving it: {value, error_bound, lower, upper, policy, iterations}.");
}

}  // namespace dtplan::python
