#pragma once
// Shared by the translation units of the `dtplan._dtplan` extension: the Python-side holders of
// the library's objects and the helpers that turn C++ arrays into read-only numpy views.
//
// Ownership: every model, result and policy lives in a C++ object held by its Python object
// (pybind11's std::shared_ptr holder). Arrays handed to Python are numpy views of the C++
// vectors whose `base` is that Python object, so the data is never copied and lives as long as
// any view of it. The views are read-only: the library's models never change once built.
#include <dtplan/core/error.hpp>
#include <dtplan/core/progress.hpp>
#include <dtplan/fwd.hpp>
#include <dtplan/model/sparse_dtmc.hpp>
#include <dtplan/model/sparse_mdp.hpp>
#include <dtplan/model/sparse_pomdp.hpp>
#include <dtplan/policy/alpha_vector_policy.hpp>
#include <dtplan/policy/tabular_policy.hpp>
#include <dtplan/verify/check.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace dtplan::python {

namespace py = pybind11;

/// A read-only numpy view of `data`, kept alive by `owner` (the Python object holding the C++ object).
template <class T>
py::array_t<T> view(std::span<const T> data, py::handle owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(data.size())}, {static_cast<py::ssize_t>(sizeof(T))}, data.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// As `view`, shaped rows × columns (row-major).
template <class T>
py::array_t<T> view_2d(std::span<const T> data, std::size_t rows, std::size_t columns, py::handle owner) {
  py::array_t<T> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(columns)},
                   {static_cast<py::ssize_t>(columns * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))}, data.data(),
                   owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// A fresh (owning, writeable) numpy array with a copy of `data`.
template <class T>
py::array_t<T> copy_of(std::span<const T> data) {
  py::array_t<T> a(static_cast<py::ssize_t>(data.size()));
  std::copy(data.begin(), data.end(), a.mutable_data());
  return a;
}

/// A state_set as a numpy bool mask.
py::array_t<bool> mask_of(const state_set& set);

/// A bool mask, or a sequence of state indices, as a state_set over `num_states` states.
state_set state_set_of(const py::handle& states, std::size_t num_states, const char* what);

/// A DTMC and the reward structures read with it (PRISM .srew/.trew files, DRN rewards).
struct dtmc_model {
  sparse_dtmc chain;
  std::vector<reward_structure> rewards;
};

/// The DTMC a policy induces on an MDP: the library's view over the model and the policy
/// (verify/induced_dtmc.hpp), with the Python model object kept alive beside it.
struct induced_chain;
std::shared_ptr<induced_chain> make_induced(py::object model, const sparse_mdp& m, py::object policy,
                                            py::object labels, bool name_labels);

/// A deterministic policy from a 1-D array of actions (or an MDP solution's), or nothing.
std::optional<deterministic_policy> deterministic_policy_of(const py::handle& policy, std::size_t num_states,
                                                            std::size_t num_actions);

/// The library's sparse_mdp behind a Python SparseMdp or SparsePomdp (its underlying MDP).
const sparse_mdp& mdp_of(const py::handle& model);

/// A progress callback that calls `callback(report)` with the GIL held, at most once every
/// `interval` seconds (the reports in between are dropped; the first is always delivered).
/// An exception raised by the callback stops the solver and propagates to the caller. With or
/// without a callback (None), a pending Ctrl-C is handled at the solver's progress reports and
/// raises KeyboardInterrupt.
progress_callback python_progress(const py::object& callback, double interval);

void bind_models(py::module_& m);
void bind_solvers(py::module_& m);
void bind_verify(py::module_& m);
void bind_task(py::module_& m);

}  // namespace dtplan::python
