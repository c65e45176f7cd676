// The catch task: Task.from_config(path or dict), materialise(), labels(), simulate(policy, ...).
//
// A configuration chooses its composition at run time (problems/catch_task.hpp: `with_task` calls a
// generic function with the composed `mdp<...>` or `pomdp<...>`); here each composition is held
// behind one small interface (`task_handle`), instantiated once per composition in this file.
// Simulation runs the Policy Simulator as `dtplan simulate-task` does: the simulator's options from
// the configuration and the agent chosen by name, by the command line's own helpers.
#include "bindings.hpp"

// The command line's simulation helpers (noise from the configuration, the agent by name, the
// statistics as JSON), shared rather than repeated: they are headers of the dtplan tool.
#include "../../examples/cli/simulate_common.hpp"

#include <dtplan/io/task_config.hpp>
#include <dtplan/model/materialise.hpp>
#include <dtplan/problems/catch_task.hpp>

#include <array>
#include <filesystem>

namespace dtplan::python {

namespace {

struct task_handle {
  virtual ~task_handle() = default;
  [[nodiscard]] virtual std::size_t num_states() const = 0;
  [[nodiscard]] virtual std::size_t num_actions() const = 0;
  [[nodiscard]] virtual bool is_pomdp() const = 0;
  [[nodiscard]] virtual std::variant<sparse_mdp, sparse_pomdp> materialise(const materialise_options& o) const = 0;
  [[nodiscard]] virtual std::string state_name(state_index s) const = 0;
  [[nodiscard]] virtual std::string action_name(action_index a) const = 0;
  /// "unsafe", "goal", "end": the labels `dtplan catch` gives the induced chain.
  [[nodiscard]] virtual std::array<state_set, 3> labels() const = 0;
  [[nodiscard]] virtual task_simulation_result simulate(const task_config& c, const std::string& agent,
                                                        const deterministic_policy& policy,
                                                        const task_simulation_options& o) const = 0;
};

template <class T>
struct task_impl final : task_handle {
  explicit task_impl(T t) : task(std::move(t)) {}
  static constexpr bool pomdp_task = Pomdp<T>;
  // The MDP a policy over states runs on (a POMDP task's underlying MDP).
  [[nodiscard]] const auto& mdp() const {
    if constexpr (pomdp_task)
      return task.underlying();
    else
      return task;
  }

  std::size_t num_states() const override { return task.num_states(); }
  std::size_t num_actions() const override { return task.num_actions(); }
  bool is_pomdp() const override { return pomdp_task; }
  std::variant<sparse_mdp, sparse_pomdp> materialise(const materialise_options& o) const override {
    return dtplan::materialise(task, o);
  }
  std::string state_name(state_index s) const override { return task.state_name(s); }
  std::string action_name(action_index a) const override { return mdp().action_name(a); }
  std::array<state_set, 3> labels() const override {
    std::array<state_set, 3> out{state_set(num_states()), state_set(num_states()), state_set(num_states())};
    for (state_index s = 0; s < num_states(); ++s) {
      if (mdp().is_unsafe(s)) out[0].insert(s);
      if (mdp().is_goal(s)) out[1].insert(s);
      if (mdp().is_end(s)) out[2].insert(s);
    }
    return out;
  }
  task_simulation_result simulate(const task_config& c, const std::string& agent, const deterministic_policy& policy,
                                  const task_simulation_options& o) const override {
    return cli::run_simulation(mdp(), c, agent, policy, o);
  }

  T task;
};

struct task_object {
  task_config config;
  std::unique_ptr<task_handle> handle;
};

std::shared_ptr<task_object> make_task(task_config config) {
  auto out = std::make_shared<task_object>();
  out->handle = with_task(config, [](auto&& task) -> std::unique_ptr<task_handle> {
    using type = std::decay_t<decltype(task)>;
    return std::make_unique<task_impl<type>>(std::forward<decltype(task)>(task));
  });
  out->config = std::move(config);
  return out;
}

py::dict json_to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump()).cast<py::dict>();
}

struct simulation_output {
  task_simulation_result r;
  py::dict statistics;
};

py::array_t<real> points_of(const std::vector<trace_row>& rows, point<3> trace_row::*field) {
  py::array_t<real> a({static_cast<py::ssize_t>(rows.size()), py::ssize_t{3}});
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < 3; ++k) a.mutable_data()[i * 3 + k] = (rows[i].*field)[k];
  return a;
}

template <class T, class F>
py::array_t<T> column_of(const std::vector<trace_row>& rows, F&& f) {
  py::array_t<T> a(static_cast<py::ssize_t>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) a.mutable_data()[i] = static_cast<T>(f(rows[i]));
  return a;
}

}  // namespace

void bind_task(py::module_& m) {
  py::class_<simulation_output, std::shared_ptr<simulation_output>>(
      m, "SimulationResult",
      "The Policy Simulator's Monte-Carlo result: statistics (the keys of `dtplan simulate-task --json`),\n"
      "per-episode outcomes and the recorded traces as numpy arrays.")
      .def_readonly("statistics", &simulation_output::statistics)
      .def("__getitem__", [](const simulation_output& s, const std::string& key) { return s.statistics[py::str(key)]; })
      .def_property_readonly("outcomes",
                             [](const simulation_output& s) {
                               py::dict out;
                               const auto& e = s.r.outcomes;
                               py::list names;
                               for (const auto& x : e) names.append(std::string(to_string(x.outcome)));
                               out["outcome"] = py::module_::import("numpy").attr("array")(names);
                               py::array_t<std::size_t> steps(static_cast<py::ssize_t>(e.size()));
                               py::array_t<bool> censored(static_cast<py::ssize_t>(e.size()));
                               py::array_t<real> distance(static_cast<py::ssize_t>(e.size()));
                               for (std::size_t i = 0; i < e.size(); ++i) {
                                 steps.mutable_data()[i] = e[i].steps;
                                 censored.mutable_data()[i] = e[i].censored;
                                 distance.mutable_data()[i] = e[i].min_human_distance;
                               }
                               out["steps"] = steps;
                               out["censored"] = censored;
                               out["min_human_distance"] = distance;
                               return out;
                             },
                             "per episode: outcome ('caught', 'collided', 'missed'), steps, censored, min_human_distance")
      .def_property_readonly("traces",
                             [](const simulation_output& s) {
                               const auto& t = s.r.traces;
                               py::dict out;
                               out["episode"] = column_of<std::size_t>(t, [](const trace_row& r) { return r.episode; });
                               out["step"] = column_of<std::size_t>(t, [](const trace_row& r) { return r.step; });
                               out["time"] = column_of<real>(t, [](const trace_row& r) { return r.time; });
                               out["ball"] = points_of(t, &trace_row::ball);
                               out["hand"] = points_of(t, &trace_row::hand);
                               out["elbow"] = points_of(t, &trace_row::elbow);
                               out["state"] = column_of<state_index>(t, [](const trace_row& r) { return r.state; });
                               out["action"] = column_of<action_index>(t, [](const trace_row& r) { return r.action; });
                               out["grasp"] = column_of<bool>(t, [](const trace_row& r) { return r.grasp; });
                               out["human_distance"] = column_of<real>(t, [](const trace_row& r) { return r.human_distance; });
                               out["reach_error"] = column_of<real>(t, [](const trace_row& r) { return r.reach_error; });
                               return out;
                             },
                             "the recorded episodes' steps: {column: array}; ball, hand, elbow are (n, 3)")
      .def("__repr__", [](const simulation_output& s) {
        return "SimulationResult(episodes=" + std::to_string(s.r.episodes) + ", catch_rate=" + std::to_string(s.r.catch_rate) +
               ", collision_rate=" + std::to_string(s.r.collision_rate) + ")";
      });

  py::class_<task_object, std::shared_ptr<task_object>>(
      m, "Task",
      "The catch task a JSON configuration describes (problems/catch_task.hpp): an implicit MDP or POMDP\n"
      "over (hand cell, grasp, ball sample), from Task.from_config(path or dict).")
      .def_static(
          "from_config",
          [](py::object config) {
            task_config c;
            if (py::isinstance<py::dict>(config)) {
              const std::string text = py::module_::import("json").attr("dumps")(config).cast<std::string>();
              c = parse_task_config(text, "<dict>");
            } else {
              c = read_task_config(config.cast<std::filesystem::path>());
            }
            py::gil_scoped_release release;  // composing a Cartesian-controller task tabulates inverse kinematics
            return make_task(std::move(c));
          },
          py::arg("config"),
          "Builds the task from a configuration file (JSON) or a dict with the same keys; raises\n"
          "dtplan.Error naming the JSON pointer of a bad value.")
      .def_property_readonly("name", [](const task_object& t) { return t.config.name; })
      .def_property_readonly("model", [](const task_object& t) { return t.config.model; }, "'mdp' or 'pomdp'")
      .def_property_readonly("protocol", [](const task_object& t) { return t.config.protocol; })
      .def_property_readonly("source", [](const task_object& t) { return t.config.source; })
      .def_property_readonly("num_states", [](const task_object& t) { return t.handle->num_states(); })
      .def_property_readonly("num_actions", [](const task_object& t) { return t.handle->num_actions(); })
      .def_property_readonly("is_pomdp", [](const task_object& t) { return t.handle->is_pomdp(); })
      .def("state_name", [](const task_object& t, state_index s) {
        if (s >= t.handle->num_states()) throw error({.message = "state index out of range"});
        return t.handle->state_name(s);
      })
      .def("action_name", [](const task_object& t, action_index a) {
        if (a >= t.handle->num_actions()) throw error({.message = "action index out of range"});
        return t.handle->action_name(a);
      })
      .def(
          "materialise",
          [](const task_object& t, bool names, py::object progress, double progress_interval) -> py::object {
            materialise_options o{.names = names, .progress = python_progress(progress, progress_interval)};
            std::variant<sparse_mdp, sparse_pomdp> tables;
            {
              py::gil_scoped_release release;
              tables = t.handle->materialise(o);
            }
            if (auto* p = std::get_if<sparse_pomdp>(&tables)) return py::cast(std::make_shared<sparse_pomdp>(std::move(*p)));
            return py::cast(std::make_shared<sparse_mdp>(std::get<sparse_mdp>(std::move(tables))));
          },
          py::kw_only(), py::arg("names") = true, py::arg("progress") = py::none(), py::arg("progress_interval") = 0.5,
          "The explicit tables (the paper's Domain Generator): a SparseMdp, or a SparsePomdp for a POMDP\n"
          "configuration; names=True keeps the state and action names.")
      .def(
          "labels",
          [](const task_object& t) {
            const auto l = t.handle->labels();
            py::dict out;
            out["unsafe"] = mask_of(l[0]);
            out["goal"] = mask_of(l[1]);
            out["end"] = mask_of(l[2]);
            return out;
          },
          "{'unsafe', 'goal', 'end'}: bool masks over the states (the labels `dtplan catch` checks).")
      .def(
          "simulate",
          [](const task_object& t, py::object policy, std::size_t episodes, std::uint64_t seed, std::string agent,
             std::optional<double> sigma_m, std::optional<double> mu_m, std::size_t max_steps, std::size_t traces,
             py::object progress, double progress_interval) {
            const auto p = deterministic_policy_of(policy, t.handle->num_states(), t.handle->num_actions());
            if (!p)
              throw error({.message = "simulate needs a deterministic policy over the task's states",
                           .expected = "an array of " + std::to_string(t.handle->num_states()) +
                                       " actions, or an MdpSolution",
                           .hint = "a POMDP policy acts on beliefs; solve the task's MDP for a state policy"});
            if (episodes == 0) throw error({.message = "invalid episodes", .expected = "at least 1"});
            task_simulation_options o = cli::simulation_options_for(t.config, sigma_m, mu_m);
            o.episodes = episodes;
            o.seed = seed;
            o.max_steps = max_steps;
            o.traces = traces;
            o.progress = python_progress(progress, progress_interval);
            auto out = std::make_shared<simulation_output>();
            {
              py::gil_scoped_release release;
              out->r = t.handle->simulate(t.config, agent, *p, o);
            }
            out->statistics = json_to_python(cli::simulation_json(out->r, o, agent));
            return out;
          },
          py::arg("policy"), py::kw_only(), py::arg("episodes") = 1000, py::arg("seed") = 1, py::arg("agent") = "grid",
          py::arg("sigma_m") = py::none(), py::arg("mu_m") = py::none(), py::arg("max_steps") = 0,
          py::arg("traces") = 0, py::arg("progress") = py::none(), py::arg("progress_interval") = 0.5,
          "Runs a policy (actions per state, or an MdpSolution) in continuous space, as\n"
          "`dtplan simulate-task`: agent 'grid' (the model's ideal controller) or 'icub' (the arm, by\n"
          "inverse kinematics); the ball's noise from the configuration unless sigma_m / mu_m (metres)\n"
          "are given; traces records the first episodes' steps. Episodes are reproducible one by one.")
      .def("__repr__", [](const task_object& t) {
        return "Task(name='" + t.config.name + "', model='" + t.config.model + "', num_states=" +
               std::to_string(t.handle->num_states()) + ", num_actions=" + std::to_string(t.handle->num_actions()) + ")";
      });
}

}  // namespace dtplan::python
