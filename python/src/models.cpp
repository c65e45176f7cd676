// Models: SparseMdp, SparsePomdp, SparseDtmc; read_model / write_model; construction from
// coordinate arrays (the pure-Python helpers in dtplan/_convert.py turn numpy and scipy.sparse
// matrices into them, and the library's builders validate them).
#include "bindings.hpp"
#include "write_chain.hpp"

#include <dtplan/io/cassandra.hpp>
#include <dtplan/io/detail_text.hpp>
#include <dtplan/io/drn.hpp>
#include <dtplan/io/pomdpx.hpp>
#include <dtplan/io/prism.hpp>
#include <dtplan/io/read_model.hpp>
#include <dtplan/model/check_model.hpp>
#include <dtplan/model/materialise.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace dtplan::python {

namespace {

namespace fs = std::filesystem;

using index_array = py::array_t<long long, py::array::c_style | py::array::forcecast>;
using real_array = py::array_t<real, py::array::c_style | py::array::forcecast>;

std::uint32_t checked_index(long long v, std::size_t bound, const char* what) {
  if (v < 0 || static_cast<std::size_t>(v) >= bound)
    throw error({.message = std::string(what) + " index out of range", .expected = "an index below " + std::to_string(bound),
                 .found = std::to_string(v)});
  return static_cast<std::uint32_t>(v);
}

void require_same_length(const py::array& a, const py::array& b, const char* what) {
  if (a.size() != b.size())
    throw error({.message = std::string(what) + ": the coordinate arrays differ in length",
                 .expected = std::to_string(a.size()) + " entries", .found = std::to_string(b.size())});
}

sparse_distribution distribution_of(const py::object& initial, std::size_t num_states, const char* what) {
  const real_array p = real_array::ensure(initial);
  if (!p || p.ndim() != 1 || static_cast<std::size_t>(p.size()) != num_states)
    throw error({.message = std::string(what) + " has the wrong shape", .expected = "a vector of " + std::to_string(num_states) + " probabilities",
                 .found = p ? std::to_string(p.size()) + " entries" : "not an array"});
  sparse_distribution d;
  for (std::size_t s = 0; s < num_states; ++s)
    if (p.data()[s] != 0.0) d.add(static_cast<state_index>(s), p.data()[s]);
  return d;
}

std::vector<std::string> names_of(const py::object& names) {
  if (names.is_none()) return {};
  return names.cast<std::vector<std::string>>();
}

// The MDP part of both builders: T(next | s, a) = p and R(s, a).
template <class Builder>
void fill_mdp(Builder& b, std::size_t num_states, std::size_t num_actions, const py::object& s_, const py::object& a_,
              const py::object& next_, const py::object& p_, const py::object& rewards_) {
  const index_array s = index_array::ensure(s_), a = index_array::ensure(a_), next = index_array::ensure(next_);
  const real_array p = real_array::ensure(p_), rewards = real_array::ensure(rewards_);
  if (!s || !a || !next || !p || !rewards) throw error("transitions and rewards must be numeric arrays");
  require_same_length(s, a, "transitions");
  require_same_length(s, next, "transitions");
  require_same_length(s, p, "transitions");
  for (py::ssize_t k = 0; k < s.size(); ++k)
    b.add_transition(checked_index(s.data()[k], num_states, "state"), checked_index(a.data()[k], num_actions, "action"),
                     checked_index(next.data()[k], num_states, "next-state"), p.data()[k]);
  if (static_cast<std::size_t>(rewards.size()) != num_states * num_actions)
    throw error({.message = "rewards have the wrong shape", .expected = "(num_states, num_actions) = (" +
                                                                      std::to_string(num_states) + ", " +
                                                                      std::to_string(num_actions) + ")",
                 .found = std::to_string(rewards.size()) + " entries"});
  for (std::size_t st = 0; st < num_states; ++st)
    for (std::size_t ac = 0; ac < num_actions; ++ac)
      b.set_reward(static_cast<state_index>(st), static_cast<action_index>(ac), rewards.data()[st * num_actions + ac]);
}

sparse_mdp mdp_from_coo(std::size_t num_states, std::size_t num_actions, const py::object& s, const py::object& a,
                        const py::object& next, const py::object& p, const py::object& rewards, real discount,
                        const py::object& initial, const py::object& state_names, const py::object& action_names) {
  sparse_mdp_builder b(static_cast<state_index>(num_states), static_cast<action_index>(num_actions));
  fill_mdp(b, num_states, num_actions, s, a, next, p, rewards);
  b.set_discount(discount);
  if (!initial.is_none()) b.set_initial_distribution(distribution_of(initial, num_states, "the initial distribution"));
  b.metadata().state_names = names_of(state_names);
  b.metadata().action_names = names_of(action_names);
  b.metadata().source = "python";
  return std::move(b).build();
}

sparse_pomdp pomdp_from_coo(std::size_t num_states, std::size_t num_actions, std::size_t num_observations,
                            const py::object& s, const py::object& a, const py::object& next, const py::object& p,
                            const py::object& rewards, const py::object& oa_, const py::object& onext_,
                            const py::object& o_, const py::object& op_, real discount, const py::object& initial) {
  sparse_pomdp_builder b(static_cast<state_index>(num_states), static_cast<action_index>(num_actions),
                         static_cast<observation_index>(num_observations));
  fill_mdp(b, num_states, num_actions, s, a, next, p, rewards);
  const index_array oa = index_array::ensure(oa_), onext = index_array::ensure(onext_), o = index_array::ensure(o_);
  const real_array op = real_array::ensure(op_);
  if (!oa || !onext || !o || !op) throw error("observations must be numeric arrays");
  require_same_length(oa, onext, "observations");
  require_same_length(oa, o, "observations");
  require_same_length(oa, op, "observations");
  for (py::ssize_t k = 0; k < oa.size(); ++k)
    b.add_observation(checked_index(oa.data()[k], num_actions, "action"),
                      checked_index(onext.data()[k], num_states, "next-state"),
                      checked_index(o.data()[k], num_observations, "observation"), op.data()[k]);
  b.set_discount(discount);
  if (!initial.is_none()) b.set_initial_belief(distribution_of(initial, num_states, "the initial belief"));
  b.metadata().source = "python";
  return std::move(b).build();
}

dtmc_model dtmc_from_coo(std::size_t num_states, const py::object& s_, const py::object& next_, const py::object& p_,
                         const py::dict& labels, const py::object& state_rewards, const py::object& initial) {
  sparse_dtmc_builder b(static_cast<state_index>(num_states));
  const index_array s = index_array::ensure(s_), next = index_array::ensure(next_);
  const real_array p = real_array::ensure(p_);
  if (!s || !next || !p) throw error("transitions must be numeric arrays");
  require_same_length(s, next, "transitions");
  require_same_length(s, p, "transitions");
  for (py::ssize_t k = 0; k < s.size(); ++k)
    b.add_transition(checked_index(s.data()[k], num_states, "state"), checked_index(next.data()[k], num_states, "next-state"),
                     p.data()[k]);
  for (auto [name, states] : labels) {
    const std::string label = py::str(name);
    b.declare_label(label);
    state_set_of(states, num_states, ("label \"" + label + "\"").c_str()).for_each([&](std::size_t st) {
      b.add_label(label, static_cast<state_index>(st));
    });
  }
  if (!state_rewards.is_none()) {
    const real_array r = real_array::ensure(state_rewards);
    if (!r || static_cast<std::size_t>(r.size()) != num_states)
      throw error({.message = "state rewards have the wrong length", .expected = std::to_string(num_states)});
    for (std::size_t st = 0; st < num_states; ++st) b.set_state_reward(static_cast<state_index>(st), r.data()[st]);
  }
  if (!initial.is_none()) b.set_initial_distribution(distribution_of(initial, num_states, "the initial distribution"));
  b.metadata().source = "python";
  return {std::move(b).build(), {}};
}

dtmc_model from_prism(prism_model m) {
  dtmc_model out{std::move(m.dtmc), {}};
  for (auto& r : m.rewards) out.rewards.push_back({r.name, std::move(r.state_rewards), std::move(r.transition_rewards)});
  return out;
}

using any_model = std::variant<sparse_mdp, sparse_pomdp, dtmc_model>;

// Every format the library reads, by extension (see read_model's docstring). Runs without the GIL.
any_model read_any(const fs::path& path, const std::optional<fs::path>& lab, const std::vector<fs::path>& srew,
                   const std::vector<fs::path>& trew) {
  const std::string ext = io_detail::lower_extension(path);
  if (ext == ".drn") return from_prism(read_drn(path));
  if (ext == ".tra" || (ext == ".gz" && path.stem().extension() == ".tra")) {
    prism_files files;
    files.tra = path;
    if (lab) {
      files.lab = *lab;
    } else {
      fs::path guess = ext == ".gz" ? path.parent_path() / path.stem() : path;
      guess.replace_extension(".lab");
      if (fs::exists(guess)) files.lab = guess;
    }
    for (const auto& f : srew) files.srew.emplace_back(f);
    for (const auto& f : trew) files.trew.emplace_back(f);
    return from_prism(read_prism(files));
  }
  auto model = read_model(path);
  if (auto* p = std::get_if<sparse_pomdp>(&model)) return std::move(*p);
  return std::get<sparse_mdp>(std::move(model));
}

std::vector<prism_reward_structure> prism_rewards_of(const dtmc_model& d) {
  std::vector<prism_reward_structure> out;
  for (const auto& r : d.rewards) out.push_back({r.name, r.state_rewards, r.transition_rewards});
  if (out.empty() && !d.chain.state_rewards().empty())
    out.push_back({"reward", std::vector<real>(d.chain.state_rewards().begin(), d.chain.state_rewards().end()), {}});
  return out;
}

}  // namespace

void write_any(const py::object& model, const fs::path& path, int precision) {
  const std::string ext = io_detail::lower_extension(path);
  if (py::isinstance<sparse_pomdp>(model)) {
    const auto& m = model.cast<const sparse_pomdp&>();
    if (ext == ".pomdpx") return write_pomdpx(m, path);
    if (ext == ".pomdp") return write_pomdp(m, path, {.precision = precision});
    throw error({.message = "cannot tell the format of " + path.string(), .expected = "a POMDP file name ending in .pomdp or .pomdpx",
                 .found = ext});
  }
  if (py::isinstance<sparse_mdp>(model)) {
    const auto& m = model.cast<const sparse_mdp&>();
    if (ext == ".pomdpx") return write_pomdpx(m, path);
    if (ext == ".mdp") return write_mdp(m, path, {.precision = precision});
    if (ext == ".pomdp") return write_pomdp(fully_observable(m), path, {.precision = precision});
    throw error({.message = "cannot tell the format of " + path.string(),
                 .expected = "an MDP file name ending in .mdp, .pomdp (fully observable) or .pomdpx", .found = ext});
  }
  if (py::isinstance<dtmc_model>(model)) {
    const auto& d = model.cast<const dtmc_model&>();
    return write_chain(d.chain, path, prism_rewards_of(d));
  }
  if (write_if_induced(model, path)) return;
  throw error({.message = "write_model: not a model", .expected = "a SparseMdp, SparsePomdp, SparseDtmc or InducedDtmc",
               .found = std::string(py::str(model.get_type()))});
}

const sparse_mdp& mdp_of(const py::handle& model) {
  if (py::isinstance<sparse_pomdp>(model)) return model.cast<const sparse_pomdp&>().as_mdp();
  if (py::isinstance<sparse_mdp>(model)) return model.cast<const sparse_mdp&>();
  throw error({.message = "not an MDP", .expected = "a SparseMdp (or a SparsePomdp, whose underlying MDP is used)",
               .found = std::string(py::str(model.get_type()))});
}

namespace {

// A CSR row as (indices, probabilities): read-only views kept alive by the model object `self`.
py::tuple row_views(sparse_row_view row, py::handle self) {
  return py::make_tuple(view(row.indices(), self), view(row.probabilities(), self));
}

py::dict initial_of(const sparse_distribution& d) {
  py::dict out;
  for (auto [s, p] : d) out[py::int_(s)] = p;
  return out;
}

// The members SparseMdp and SparsePomdp share (the MDP part).
template <class M, class C>
void def_mdp_part(C& c) {
  c.def_property_readonly("num_states", &M::num_states)
      .def_property_readonly("num_actions", &M::num_actions)
      .def_property_readonly("num_transitions", &M::num_transitions, "non-zeros of T")
      .def_property_readonly("discount", &M::discount)
      .def(
          "transitions",
          [](py::object self, long long s, long long a) {
            const M& m = self.cast<const M&>();
            return row_views(m.transition(checked_index(s, m.num_states(), "state"),
                                          checked_index(a, m.num_actions(), "action")),
                             self);
          },
          py::arg("s"), py::arg("a"),
          "T(. | s, a) as (next_states, probabilities): read-only numpy views into the model's CSR arrays.")
      .def(
          "reward", [](const M& m, long long s, long long a) {
            return m.reward(checked_index(s, m.num_states(), "state"), checked_index(a, m.num_actions(), "action"));
          },
          py::arg("s"), py::arg("a"), "R(s, a), the expected immediate reward.")
      .def_property_readonly(
          "rewards", [](py::object self) {
            const M& m = self.cast<const M&>();
            return view_2d(m.rewards(), m.num_states(), m.num_actions(), self);
          },
          "R as a read-only (num_states, num_actions) numpy view.")
      .def_property_readonly(
          "row_offsets", [](py::object self) { return view(self.cast<const M&>().row_offsets(), self); },
          "CSR row offsets (row s*num_actions + a), read-only view")
      .def_property_readonly(
          "columns", [](py::object self) { return view(self.cast<const M&>().columns(), self); },
          "CSR column indices (next states), read-only view")
      .def_property_readonly(
          "probabilities", [](py::object self) { return view(self.cast<const M&>().probabilities(), self); },
          "CSR probabilities, read-only view")
      .def_property_readonly(
          "initial_distribution", [](const M& m) { return initial_of(m.initial_distribution()); },
          "The start distribution as {state: probability}.")
      .def_property_readonly("initial_state", &M::initial_state, "The most probable start state (lowest on ties).")
      .def_property_readonly("state_names", [](const M& m) { return m.metadata().state_names; })
      .def_property_readonly("action_names", [](const M& m) { return m.metadata().action_names; })
      .def_property_readonly("source", [](const M& m) { return m.metadata().source; })
      .def_property_readonly("memory_bytes", &M::memory_bytes)
      .def(
          "check",
          [](const M& m, real tolerance) {
            std::vector<std::string> problems;
            for (const auto& p : check_model(m, {.tolerance = tolerance}).problems) problems.push_back(p.to_string());
            return problems;
          },
          py::arg("tolerance") = default_sum_tolerance,
          "The library's check_model: a list of problems (rows that are not distributions, indices out of\n"
          "range, non-finite rewards, a discount outside (0, 1]); empty when the model is well formed.");
}

}  // namespace

void bind_models(py::module_& m) {
  py::class_<sparse_mdp, std::shared_ptr<sparse_mdp>> mdp(
      m, "SparseMdp",
      "An explicit MDP in row-grouped CSR (row s*num_actions + a holds T(. | s, a)); never changes once built.\n"
      "Build one with dtplan.SparseMdp.from_arrays(...) (numpy or scipy.sparse) or read one with dtplan.read_model.");
  def_mdp_part<sparse_mdp>(mdp);
  mdp.def("__repr__", [](const sparse_mdp& x) {
    return "SparseMdp(num_states=" + std::to_string(x.num_states()) + ", num_actions=" + std::to_string(x.num_actions()) +
           ", num_transitions=" + std::to_string(x.num_transitions()) + ", discount=" + std::to_string(x.discount()) + ")";
  });

  py::class_<sparse_pomdp, std::shared_ptr<sparse_pomdp>> pomdp(
      m, "SparsePomdp",
      "An explicit POMDP: the underlying MDP (as_mdp()) and O(. | a, s') in CSR per action (row a*num_states + s').");
  def_mdp_part<sparse_pomdp>(pomdp);
  pomdp.def_property_readonly("num_observations", &sparse_pomdp::num_observations)
      .def_property_readonly("num_observation_entries", &sparse_pomdp::num_observation_entries)
      .def("as_mdp", &sparse_pomdp::as_mdp, py::return_value_policy::reference_internal,
           "The underlying MDP (observations ignored), a view that keeps this POMDP alive.")
      .def(
          "observations",
          [](py::object self, long long a, long long next) {
            const auto& x = self.cast<const sparse_pomdp&>();
            return row_views(x.observation(checked_index(a, x.num_actions(), "action"),
                                           checked_index(next, x.num_states(), "next-state")),
                             self);
          },
          py::arg("a"), py::arg("next_state"), "O(. | a, s') as (observations, probabilities), read-only views.")
      .def_property_readonly("observation_row_offsets",
                             [](py::object self) { return view(self.cast<const sparse_pomdp&>().observation_row_offsets(), self); })
      .def_property_readonly("observation_columns",
                             [](py::object self) { return view(self.cast<const sparse_pomdp&>().observation_columns(), self); })
      .def_property_readonly("observation_probabilities", [](py::object self) {
        return view(self.cast<const sparse_pomdp&>().observation_probabilities(), self);
      })
      .def_property_readonly("observation_names", [](const sparse_pomdp& x) { return x.metadata().observation_names; })
      .def("__repr__", [](const sparse_pomdp& x) {
        return "SparsePomdp(num_states=" + std::to_string(x.num_states()) + ", num_actions=" +
               std::to_string(x.num_actions()) + ", num_observations=" + std::to_string(x.num_observations()) +
               ", discount=" + std::to_string(x.discount()) + ")";
      });

  py::class_<dtmc_model, std::shared_ptr<dtmc_model>>(
      m, "SparseDtmc", "An explicit DTMC in CSR (row s holds P(s, .)), with labels and reward structures.")
      .def_property_readonly("num_states", [](const dtmc_model& d) { return d.chain.num_states(); })
      .def_property_readonly("num_transitions", [](const dtmc_model& d) { return d.chain.num_transitions(); })
      .def(
          "successors",
          [](py::object self, long long s) {
            const auto& d = self.cast<const dtmc_model&>();
            return row_views(d.chain.successors(checked_index(s, d.chain.num_states(), "state")), self);
          },
          py::arg("s"), "P(s, .) as (next_states, probabilities), read-only views.")
      .def(
          "transitions",
          [](py::object self, long long s) { return self.attr("successors")(s); }, py::arg("s"), "Alias of successors(s).")
      .def_property_readonly(
          "labels",
          [](const dtmc_model& d) {
            py::dict out;
            for (const auto& [name, set] : d.chain.labels()) out[py::str(name)] = mask_of(set);
            return out;
          },
          "{name: bool mask} (copies)")
      .def_property_readonly("state_rewards",
                             [](py::object self) { return view(self.cast<const dtmc_model&>().chain.state_rewards(), self); })
      .def_property_readonly(
          "reward_structures",
          [](const dtmc_model& d) {
            py::dict out;
            for (const auto& r : d.rewards)
              out[py::str(r.name)] = py::make_tuple(copy_of(std::span<const real>(r.state_rewards)),
                                                    copy_of(std::span<const real>(r.transition_rewards)));
            return out;
          },
          "{name: (state_rewards, transition_rewards)} as read with the chain (copies; empty arrays mean zero)")
      .def_property_readonly("row_offsets", [](py::object self) { return view(self.cast<const dtmc_model&>().chain.row_offsets(), self); })
      .def_property_readonly("columns", [](py::object self) { return view(self.cast<const dtmc_model&>().chain.columns(), self); })
      .def_property_readonly("probabilities",
                             [](py::object self) { return view(self.cast<const dtmc_model&>().chain.probabilities(), self); })
      .def_property_readonly("initial_distribution", [](const dtmc_model& d) { return initial_of(d.chain.initial_distribution()); })
      .def("__repr__", [](const dtmc_model& d) {
        std::string labels;
        for (const auto& [name, set] : d.chain.labels()) labels += (labels.empty() ? "'" : ", '") + name + "'";
        return "SparseDtmc(num_states=" + std::to_string(d.chain.num_states()) + ", num_transitions=" +
               std::to_string(d.chain.num_transitions()) + ", labels=[" + labels + "])";
      });

  m.def("_mdp_from_coo", &mdp_from_coo, py::arg("num_states"), py::arg("num_actions"), py::arg("s"), py::arg("a"),
        py::arg("next"), py::arg("p"), py::arg("rewards"), py::arg("discount"), py::arg("initial") = py::none(),
        py::arg("state_names") = py::none(), py::arg("action_names") = py::none());
  m.def("_pomdp_from_coo", &pomdp_from_coo, py::arg("num_states"), py::arg("num_actions"), py::arg("num_observations"),
        py::arg("s"), py::arg("a"), py::arg("next"), py::arg("p"), py::arg("rewards"), py::arg("oa"), py::arg("onext"),
        py::arg("o"), py::arg("op"), py::arg("discount"), py::arg("initial") = py::none());
  m.def("_dtmc_from_coo", &dtmc_from_coo, py::arg("num_states"), py::arg("s"), py::arg("next"), py::arg("p"),
        py::arg("labels"), py::arg("state_rewards") = py::none(), py::arg("initial") = py::none());

  m.def(
      "read_model",
      [](const fs::path& path, std::optional<fs::path> lab, std::vector<fs::path> srew,
         std::vector<fs::path> trew) -> py::object {
        any_model model;
        {
          py::gil_scoped_release release;  // parsing a large file takes time: other Python threads run meanwhile
          model = read_any(path, lab, srew, trew);
        }
        if (auto* p = std::get_if<sparse_pomdp>(&model)) return py::cast(std::make_shared<sparse_pomdp>(std::move(*p)));
        if (auto* d = std::get_if<dtmc_model>(&model)) return py::cast(std::make_shared<dtmc_model>(std::move(*d)));
        return py::cast(std::make_shared<sparse_mdp>(std::get<sparse_mdp>(std::move(model))));
      },
      py::arg("path"), py::kw_only(), py::arg("lab") = py::none(), py::arg("srew") = std::vector<fs::path>(),
      py::arg("trew") = std::vector<fs::path>(),
      "Reads a model file, the format chosen by extension and content:\n"
      "  .mdp / .pomdp (Cassandra; a file with 'observations:' is a POMDP) -> SparseMdp / SparsePomdp\n"
      "  .pomdpx -> SparsePomdp\n"
      "  .drn (Storm) -> SparseDtmc, with its reward structures\n"
      "  .tra (PRISM explicit; the .lab beside it, or lab=; srew=/trew= reward files) -> SparseDtmc\n"
      "Raises dtplan.Error naming file, line and column for a malformed file.");
  m.def("write_model", &write_any, py::arg("model"), py::arg("path"), py::kw_only(), py::arg("precision") = 0,
        "Writes a model, the format chosen by the extension: .mdp, .pomdp, .pomdpx for MDPs and POMDPs\n"
        "(an MDP as .pomdp: fully observable); .drn, .tra (+ .lab), .pm for DTMCs and induced chains.\n"
        "precision 0 writes the shortest decimals that read back exactly.");
}

}  // namespace dtplan::python
