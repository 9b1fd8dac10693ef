// What the binding's files share (experiments/python/src): each file binds
// one part of the library (errors, run, strategies, compare, tune) into the
// module `lcform._lcform`; the pure-Python package (experiments/python/lcform)
// wraps them into the API of issue 14.
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/scenario_io.hpp"

namespace lcform::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_run(py::module_& m);
void bind_strategies(py::module_& m);
void bind_compare(py::module_& m);
void bind_tune(py::module_& m);

/// The first Python exception raised by a Python strategy during a run (or
/// a suite, or a tuning): the step catches it (no exception leaves a step),
/// makes the robot's command NaN so that the divergence check ends the run
/// as `invalid`, and the binding raises it again once the run is over.
class PythonErrorSink {
 public:
  bool failed() const { return failed_.load(std::memory_order_relaxed); }
  /// Keeps the exception in flight (the caller holds the GIL); later ones are dropped.
  void capture(py::error_already_set& error);
  /// Raises the kept exception, if any (GIL held), and forgets it.
  void rethrow_if_failed();
  /// Forgets what was kept (GIL held).
  void clear();
  /// The kept exception as text ("" if none).
  std::string message() const;

 private:
  std::atomic<bool> failed_{false};
  mutable std::mutex mutex_;
  py::object type_, value_, trace_;
  std::string message_;
};

/// The sink of the run, suite or tuning in progress (the binding runs one at
/// a time: the registry must not change while one runs).
PythonErrorSink& python_errors();

/// Calls load() (a loader that may call Python strategies: their
/// constructors, place_on_setpoints) with a clear sink; a Python exception
/// caught meanwhile is raised instead of what it caused (a ScenarioError
/// "no pose meets the set-points" after place_on_setpoints raised).
template <class Load>
auto load_with_python_errors(Load&& load) {
  python_errors().clear();
  try {
    auto result = load();
    python_errors().rethrow_if_failed();
    return result;
  } catch (const py::error_already_set&) {
    throw;
  } catch (...) {
    python_errors().rethrow_if_failed();
    throw;
  }
}

/// Runs in progress (register() is refused while one is).
std::atomic<int>& runs_in_flight();

/// Counts a run in flight for its lifetime and clears the error sink at its start.
class RunScope {
 public:
  RunScope();
  ~RunScope();
  RunScope(const RunScope&) = delete;
  RunScope& operator=(const RunScope&) = delete;
};

/// Loads the plugins at `paths` into the registry (issue 11's loader);
/// raises if the loader is not part of this build and `paths` is not empty.
void load_plugins(const std::vector<std::string>& paths);

}  // namespace lcform::python
