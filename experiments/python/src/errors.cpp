// Errors as Python sees them: a ScenarioError (every problem of a file, with
// file, line, column, key and reason) becomes lcform.ScenarioError, a
// ValueError; an output folder lcform may not write, lcform.OutputRefused.
// And the sink through which a Python strategy's exception leaves the run.
#include <pybind11/stl.h>

#include "binding.hpp"
#include "lcform/core/scenario_error.hpp"
#include "lcform/experiments/output_folder.hpp"

#if __has_include("lcform/experiments/plugins.hpp")
#include "lcform/experiments/plugins.hpp"
#define LCFORM_PYTHON_HAS_PLUGINS 1
#endif

namespace lcform::python {

namespace {

py::object optional_int(int v) { return v < 0 ? py::object(py::none()) : py::object(py::int_(v)); }

py::dict problem_dict(const ScenarioIssue& issue) {
  py::dict d;
  d["file"] = issue.file;
  d["line"] = optional_int(issue.line);
  d["column"] = optional_int(issue.column);
  d["key"] = issue.key;
  d["kind"] = std::string(to_string(issue.kind));
  d["reason"] = issue.reason;
  d["message"] = issue.message();
  return d;
}

}  // namespace

void PythonErrorSink::capture(py::error_already_set& error) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (failed_.load()) return;
  type_ = error.type();
  value_ = error.value();
  trace_ = error.trace();
  message_ = error.what();
  failed_.store(true);
}

void PythonErrorSink::rethrow_if_failed() {
  if (!failed_.load()) return;
  py::object type, value, trace;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    type = std::move(type_);
    value = std::move(value_);
    trace = std::move(trace_);
    message_.clear();
    failed_.store(false);
  }
  PyErr_Restore(type.release().ptr(), value.release().ptr(), trace.release().ptr());
  throw py::error_already_set();
}

void PythonErrorSink::clear() {
  const std::lock_guard<std::mutex> lock(mutex_);
  type_ = value_ = trace_ = py::object();
  message_.clear();
  failed_.store(false);
}

std::string PythonErrorSink::message() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return message_;
}

PythonErrorSink& python_errors() {
  // Never destroyed: it may hold Python objects, which must not be released after the interpreter ends.
  static PythonErrorSink* sink = new PythonErrorSink;
  return *sink;
}

std::atomic<int>& runs_in_flight() {
  static std::atomic<int> count{0};
  return count;
}

RunScope::RunScope() {
  ++runs_in_flight();
  python_errors().clear();
}

RunScope::~RunScope() { --runs_in_flight(); }

void load_plugins(const std::vector<std::string>& paths) {
#ifdef LCFORM_PYTHON_HAS_PLUGINS
  // Loading writes the registry that every run reads (plugins.hpp).
  if (!paths.empty() && runs_in_flight().load() > 0)
    throw std::runtime_error("plugins=: not while a run, compare or tune is in progress");
  for (const std::string& path : paths) {
    try {
      experiments::load_plugin(path);
    } catch (const experiments::PluginError& e) {
      throw py::value_error(e.what());
    }
  }
#else
  if (!paths.empty())
    throw py::value_error("plugins=: this build of lcform has no plugin loader (issue 11); nothing was run");
#endif
}

void bind_errors(py::module_& m) {
  m.attr("has_plugin_loader") =
#ifdef LCFORM_PYTHON_HAS_PLUGINS
      true;
#else
      false;
#endif
  m.def("load_plugins", &load_plugins, py::arg("paths"), "Loads plugins (shared libraries) into the strategy registry");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      py::list problems;
      for (const ScenarioIssue& issue : e.issues()) problems.append(problem_dict(issue));
      const py::object cls = py::module_::import("lcform._errors").attr("ScenarioError");
      const py::object error = cls(problems);
      PyErr_SetObject(cls.ptr(), error.ptr());
    } catch (const experiments::OutputRefused& e) {
      const py::object cls = py::module_::import("lcform._errors").attr("OutputRefused");
      PyErr_SetString(cls.ptr(), e.what());
    }
  });
}

}  // namespace lcform::python
