// The `dtplan._dtplan` extension: the module, the exception that carries the library's errors,
// progress reports, and the helpers shared by the other translation units.
#include "bindings.hpp"

#include <dtplan/core/state_set.hpp>

#include <cmath>
#include <exception>
#include <string>

namespace dtplan::python {

py::array_t<bool> mask_of(const state_set& set) {
  py::array_t<bool> a(static_cast<py::ssize_t>(set.size()));
  bool* out = a.mutable_data();
  for (std::size_t s = 0; s < set.size(); ++s) out[s] = set.contains(s);
  return a;
}

state_set state_set_of(const py::handle& states, std::size_t num_states, const char* what) {
  state_set set(num_states);
  const py::array a = py::array::ensure(states);
  if (!a) throw error({.message = std::string(what) + ": not an array", .expected = "a bool mask or state indices"});
  if (a.ndim() != 1)
    throw error({.message = std::string(what) + ": wrong shape", .expected = "a 1-D bool mask or list of state indices",
                 .found = std::to_string(a.ndim()) + " dimensions"});
  if (a.dtype().kind() == 'b') {
    if (static_cast<std::size_t>(a.size()) != num_states)
      throw error({.message = std::string(what) + ": the mask has the wrong length",
                   .expected = std::to_string(num_states), .found = std::to_string(a.size())});
    const auto mask = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(a);
    for (std::size_t s = 0; s < num_states; ++s)
      if (mask.data()[s]) set.insert(s);
    return set;
  }
  if (a.dtype().kind() != 'i' && a.dtype().kind() != 'u' && a.size() != 0)
    throw error({.message = std::string(what) + ": wrong element type", .expected = "bools or integer state indices",
                 .found = std::string(py::str(a.dtype()))});
  const auto idx = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(a);
  for (py::ssize_t k = 0; k < idx.size(); ++k) {
    const long long s = idx.data()[k];
    if (s < 0 || static_cast<std::size_t>(s) >= num_states)
      throw error({.message = std::string(what) + ": state index out of range",
                   .expected = "an index below " + std::to_string(num_states), .found = std::to_string(s)});
    set.insert(static_cast<std::size_t>(s));
  }
  return set;
}

namespace {

/// Ctrl-C while a solver runs: the pending signal is handled (with the GIL) at most every 0.1 s,
/// and KeyboardInterrupt unwinds the solver to the caller.
void check_signals() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

progress_callback interrupt_only() {
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [last](const progress_report&) {
    const auto now = std::chrono::steady_clock::now();
    if (now - *last < std::chrono::milliseconds(100)) return;
    *last = now;
    py::gil_scoped_acquire gil;
    check_signals();
  };
}

}  // namespace

progress_callback python_progress(const py::object& callback, double interval) {
  if (callback.is_none()) return interrupt_only();
  if (!PyCallable_Check(callback.ptr()))
    throw error({.message = "progress is not callable", .expected = "a function of one ProgressReport, or None"});
  if (!(interval >= 0.0))
    throw error({.message = "invalid progress_interval", .expected = "a non-negative number of seconds",
                 .found = std::to_string(interval)});
  // The state is shared by the copies std::function makes; the last report time starts "never".
  struct state {
    py::object callback;
    double interval;
    std::optional<std::chrono::steady_clock::time_point> last;
    ~state() {
      py::gil_scoped_acquire gil;  // the callback's reference is dropped with the GIL held
      callback = py::object();
    }
  };
  auto s = std::make_shared<state>(state{callback, interval, std::nullopt});
  return [s](const progress_report& r) {
    const auto now = std::chrono::steady_clock::now();
    if (s->last && std::chrono::duration<double>(now - *s->last).count() < s->interval) return;
    s->last = now;
    py::gil_scoped_acquire gil;
    s->callback(r);  // an exception is py::error_already_set: it unwinds the solver to the caller
    check_signals();
  };
}

}  // namespace dtplan::python

PYBIND11_MODULE(_dtplan, m) {
  using namespace dtplan;
  using namespace dtplan::python;
  m.doc() = "dtplan: decision-theoretic planning with verified safety (the C++ library's Python bindings).";

  // The library's errors: dtplan.Error (a ValueError) with the library's message, and its parts as attributes.
  static py::exception<dtplan::error> error_type(m, "Error", PyExc_ValueError);
  error_type.doc() =
      "Every error the dtplan library reports: str(e) is the library's message\n"
      "(\"file:line:col: message: expected X, found Y; hint: H\"); the attributes message, file, line,\n"
      "column, expected, found and hint give its parts.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const dtplan::error& e) {
      py::object instance = py::reinterpret_borrow<py::object>(error_type.ptr())(e.what());
      instance.attr("message") = e.message();
      instance.attr("file") = e.where().file;
      instance.attr("line") = e.where().line;
      instance.attr("column") = e.where().column;
      instance.attr("expected") = e.expected();
      instance.attr("found") = e.found();
      instance.attr("hint") = e.hint();
      PyErr_SetObject(error_type.ptr(), instance.ptr());
    }
  });

  py::class_<progress_report>(m, "ProgressReport",
                              "A snapshot of a running solver, as the command line's --progress lines show it.\n"
                              "Fields a solver has no use for are NaN (reals) or 0.")
      .def_property_readonly("stage", [](const progress_report& r) { return std::string(r.stage); })
      .def_readonly("iteration", &progress_report::iteration, "sweeps, trials, episodes: the stage's unit of work")
      .def_readonly("elapsed_s", &progress_report::elapsed_s)
      .def_readonly("residual", &progress_report::residual)
      .def_readonly("lower", &progress_report::lower)
      .def_readonly("upper", &progress_report::upper)
      .def_readonly("size", &progress_report::size)
      .def_readonly("backups", &progress_report::backups)
      .def_readonly("points", &progress_report::points)
      .def("__repr__", [](const progress_report& r) {
        return "ProgressReport(stage='" + std::string(r.stage) + "', iteration=" + std::to_string(r.iteration) +
               ", elapsed_s=" + std::to_string(r.elapsed_s) + ", lower=" + std::to_string(r.lower) +
               ", upper=" + std::to_string(r.upper) + ", residual=" + std::to_string(r.residual) + ")";
      });

  bind_models(m);
  bind_solvers(m);
  bind_verify(m);
  bind_task(m);
}
