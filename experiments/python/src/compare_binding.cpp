// lcform.compare: the suite loader and run_suite of `lcform compare`, and its
// writers (results.csv, stats.csv, report.md, ... through write_compare).
// The suite runs without the interpreter lock; Python strategies take it for
// each call, so any number of worker threads gives the same results as one
// (each episode builds its own strategy objects; the threads take turns in
// Python), and progress= is called under it.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>

#include "binding.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform::python {

namespace {

using namespace lcform::experiments;

struct SuiteHandle {
  std::shared_ptr<const Suite> suite;
};

struct CompareHandle {
  std::shared_ptr<const Suite> suite;
  std::shared_ptr<const SuiteResults> results;
};

SuiteHandle load(const std::string& kind, const std::string& source, const std::string& file_name,
                 const std::vector<std::string>& sets, const std::vector<std::string>& scenario_sets, int seeds) {
  SuiteLoadOptions options;
  for (const std::string& s : sets) options.overrides.push_back(parse_override(s));
  for (const std::string& s : scenario_sets) options.scenario_overrides.push_back(parse_override(s));
  options.seeds = seeds;
  const auto suite = load_with_python_errors([&] {
    const py::gil_scoped_release release;  // it loads every method's scenario (Python strategies take the lock)
    return std::make_shared<Suite>(
        kind == "file" ? load_suite_file(source, strategies(), options)
                       : load_suite_text(source, file_name, std::filesystem::current_path().string(), strategies(), options));
  });
  return SuiteHandle{suite};
}

CompareHandle run(const SuiteHandle& suite, int jobs, const py::object& progress) {
  const RunScope scope;
  ProgressCallback callback;
  if (!progress.is_none()) {
    callback = [&progress](std::size_t done, std::size_t total) {
      if (python_errors().failed()) return;
      const py::gil_scoped_acquire gil;
      try {
        progress(done, total);
      } catch (py::error_already_set& e) {
        python_errors().capture(e);
      }
    };
  }
  std::shared_ptr<SuiteResults> results;
  {
    const py::gil_scoped_release release;
    results = std::make_shared<SuiteResults>(run_suite(*suite.suite, strategies(), jobs < 0 ? suite.suite->jobs : jobs, callback));
  }
  python_errors().rethrow_if_failed();
  return CompareHandle{suite.suite, results};
}

void write(const CompareHandle& h, const std::string& dir, bool figures, const std::string& format) {
  check_output_destination(dir);
  set_output_command("python3: lcform.Comparison.write('" + dir + "')");
  const py::gil_scoped_release release;
  write_compare(dir, *h.suite, *h.results, CompareWriteOptions{figures, format});
}

}  // namespace

void bind_compare(py::module_& m) {
  py::class_<SuiteHandle>(m, "Suite")
      .def_property_readonly("name", [](const SuiteHandle& s) { return s.suite->name; })
      .def_property_readonly("jobs", [](const SuiteHandle& s) { return s.suite->jobs; });
  py::class_<CompareHandle>(m, "SuiteResults")
      .def("results_csv", [](const CompareHandle& h) { return results_csv(*h.suite, *h.results); })
      .def("formation_errors_csv", [](const CompareHandle& h) { return formation_errors_csv(*h.suite, *h.results); })
      .def("stats_csv", [](const CompareHandle& h) { return stats_csv(*h.suite, *h.results); })
      .def("report_markdown", [](const CompareHandle& h) { return report_markdown(*h.suite, *h.results); })
      .def("timing_columns", [](const CompareHandle&) { return timing_columns(); })
      .def_property_readonly("jobs", [](const CompareHandle& h) { return h.results->jobs; })
      .def_property_readonly("wall_time", [](const CompareHandle& h) { return h.results->wall_time; })
      .def("write", &write, py::arg("dir"), py::arg("figures"), py::arg("format"));
  m.def("load_suite", &load, py::arg("kind"), py::arg("source"), py::arg("file_name"), py::arg("sets"),
        py::arg("scenario_sets"), py::arg("seeds"));
  m.def("run_suite", &run, py::arg("suite"), py::arg("jobs"), py::arg("progress"));
}

}  // namespace lcform::python
