// lcform.tune: the tuning file's loader, build_problem and tune of `lcform
// tune`, and its writers (tuned.yaml, report.json, history.csv, cost.png
// through write_tuning_outputs). A Python strategy has no Jet instance: the
// tuner takes central differences for the parameters it drives, and
// report.json names the reason for each such parameter.
#include <pybind11/stl.h>

#include <memory>

#include "binding.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuner.hpp"
#include "tune/tune_output.hpp"

namespace lcform::python {

namespace {

struct TuneHandle {
  std::shared_ptr<tuning::TuningProblem> problem;
  std::shared_ptr<const tuning::TuningResult> result;
};

TuneHandle tune(const std::string& file, const std::vector<std::string>& sets, const std::string& params, int jobs,
                const py::object& progress) {
  const RunScope scope;
  std::vector<Override> overrides;
  for (const std::string& s : sets) overrides.push_back(parse_override(s));
  tuning::TuningSpec spec = tuning::load_tuning_file(file, overrides);
  if (jobs >= 0) spec.backend.threads = jobs;
  const std::vector<Override> scenario_overrides = params.empty() ? std::vector<Override>{} : load_params_file(params);
  const auto problem = load_with_python_errors([&] {
    const py::gil_scoped_release release;  // it runs the scenarios once (Python strategies take the lock)
    return std::make_shared<tuning::TuningProblem>(tuning::build_problem(spec, experiments::strategies(), scenario_overrides));
  });
  tuning::TuneOptions options;
  if (!progress.is_none()) {
    options.progress = [&progress](const tuning::Progress& p) {
      if (python_errors().failed()) return;
      const py::gil_scoped_acquire gil;
      try {
        py::dict d;
        d["start"] = p.start;
        d["starts"] = p.starts;
        d["done"] = p.done;
        d["budget"] = p.budget;
        d["unit"] = std::string(p.unit);
        d["cost"] = p.cost;
        d["best"] = p.best;
        d["phase"] = p.phase;
        progress(d);
      } catch (py::error_already_set& e) {
        python_errors().capture(e);
      }
    };
  }
  std::shared_ptr<tuning::TuningResult> result;
  {
    const py::gil_scoped_release release;
    result = std::make_shared<tuning::TuningResult>(tuning::tune(*problem, options));
  }
  python_errors().rethrow_if_failed();
  return TuneHandle{problem, result};
}

py::dict tuned_values(const TuneHandle& h) {
  py::dict out;
  for (std::size_t p = 0; p < h.problem->parameters.size(); ++p)
    for (const std::string& key : h.problem->parameters[p].spec.keys) out[py::str(key)] = h.result->final[p];
  return out;
}

void write(const TuneHandle& h, const std::string& dir, bool figures, const std::string& format) {
  experiments::check_output_destination(dir);
  experiments::set_output_command("python3: lcform.Tuning.write('" + dir + "')");
  const py::gil_scoped_release release;
  experiments::write_tuning_outputs(dir, *h.problem, *h.result, figures, format);
}

}  // namespace

void bind_tune(py::module_& m) {
  py::class_<TuneHandle>(m, "TuningResult")
      .def("report_json", [](const TuneHandle& h) { return experiments::tuning_report_json(*h.problem, *h.result); })
      .def("tuned_yaml", [](const TuneHandle& h) { return experiments::tuned_yaml(*h.problem, *h.result); })
      .def("history_csv", [](const TuneHandle& h) { return experiments::tuning_history_csv(*h.result); })
      .def("brief_report", [](const TuneHandle& h) { return experiments::tuning_brief_report(*h.problem, *h.result); })
      .def("tuned_values", &tuned_values)
      .def("write", &write, py::arg("dir"), py::arg("figures"), py::arg("format"));
  m.def("tune", &tune, py::arg("file"), py::arg("sets"), py::arg("params"), py::arg("jobs"), py::arg("progress"));
}

}  // namespace lcform::python
