// lcform.run and lcform.validate: the scenario is loaded and run by the
// functions `lcform run` uses (scenario_load_options, load_scenario_*,
// simulate, write_run), so a run from Python is the CLI's run bit for bit.
//
// Ctrl-C stops a run between steps (a stop request polled about every 50 ms)
// and raises KeyboardInterrupt; nothing is kept.
//
// The recorded run becomes columns: the recorder keeps rows (structs, in
// chunks of 4096), so each column is gathered once, straight into the numpy
// array that Python receives (one copy, no intermediate buffer). Text columns
// (robot names, modes, kinds) come as an index into a small table that the
// package turns into an array of str.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cstdint>
#include <memory>

#include "binding.hpp"
#include "lcform/experiments/commands.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform::python {

namespace {

using experiments::RunResult;

struct RunHandle {
  std::shared_ptr<const RunResult> run;
};

struct ScenarioHandle {
  std::shared_ptr<const Scenario> scenario;
};

template <class T, class Rows, class Get>
py::array_t<T> column(const Rows& rows, Get get) {
  py::array_t<T> a(static_cast<py::ssize_t>(rows.size()));
  T* out = a.mutable_data();
  std::size_t i = 0;
  for (const auto& row : rows) out[i++] = static_cast<T>(get(row));
  return a;
}

py::list warning_list(const std::vector<ScenarioIssue>& warnings) {
  py::list out;
  for (const ScenarioIssue& w : warnings) out.append(w.message());
  return out;
}

/// Loads a scenario from a file ("file") or a YAML text ("text") named
/// `file_name` in messages, with the overrides as `lcform run` applies them.
py::tuple load(const std::string& kind, const std::string& source, const std::string& file_name,
               const std::vector<std::string>& sets, const std::string& params, std::optional<std::uint64_t> seed,
               double max_output_bytes) {
  std::vector<ScenarioIssue> warnings;
  const LoadOptions options = experiments::scenario_load_options(sets, seed, params, &warnings, max_output_bytes);
  auto scenario = load_with_python_errors([&] {
    return std::make_shared<Scenario>(
        kind == "file" ? load_scenario_file(source, experiments::strategies(), options)
                       : load_scenario_text(source, file_name, experiments::strategies(), options));
  });
  return py::make_tuple(ScenarioHandle{scenario}, warning_list(warnings));
}

/// The run's stop request (Simulator::set_stop_poll, between steps about
/// every 50 ms): Ctrl-C (Python handles signals on its main thread only:
/// elsewhere PyErr_CheckSignals returns 0), or an exception a Python
/// strategy raised. The KeyboardInterrupt waits in the sink and is raised
/// once the run has stopped.
bool stop_requested() {
  if (python_errors().failed()) return true;
  const py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return false;
  py::error_already_set error;
  python_errors().capture(error);
  return true;
}

RunHandle simulate(const ScenarioHandle& scenario) {
  const RunScope scope;
  std::shared_ptr<RunResult> run;
  {
    // The simulator runs without the interpreter lock; a Python strategy takes it for its own calls.
    const py::gil_scoped_release release;
    run = std::make_shared<RunResult>(experiments::simulate(*scenario.scenario, experiments::strategies(), std::nullopt,
                                                            &stop_requested));
  }
  python_errors().rethrow_if_failed();
  return RunHandle{run};
}

/// An array of n elements and a pointer to fill it.
template <class T>
T* new_column(py::dict& d, const char* name, std::size_t n) {
  py::array_t<T> a(static_cast<py::ssize_t>(n));
  T* data = a.mutable_data();
  d[name] = std::move(a);
  return data;
}

py::dict trajectory(const RunHandle& h) {
  // One pass over the rows (a RobotRow is large: a pass per column would
  // read the whole recording sixteen times).
  const auto& rows = h.run->recorder->robots();
  const std::size_t n = rows.size();
  py::dict d;
  double* t = new_column<double>(d, "t", n);
  std::int32_t* robot = new_column<std::int32_t>(d, "robot", n);
  double* x = new_column<double>(d, "x", n);
  double* y = new_column<double>(d, "y", n);
  double* theta = new_column<double>(d, "theta", n);
  double* v_cmd = new_column<double>(d, "v_cmd", n);
  double* omega_cmd = new_column<double>(d, "omega_cmd", n);
  double* v = new_column<double>(d, "v", n);
  double* omega = new_column<double>(d, "omega", n);
  double* v_left = new_column<double>(d, "v_left", n);
  double* v_right = new_column<double>(d, "v_right", n);
  std::int8_t* singular = new_column<std::int8_t>(d, "singular", n);
  std::int8_t* limited = new_column<std::int8_t>(d, "limited", n);
  double* clearance_obstacle = new_column<double>(d, "clearance_obstacle", n);
  double* clearance_robot = new_column<double>(d, "clearance_robot", n);
  std::int8_t* in_collision = new_column<std::int8_t>(d, "in_collision", n);
  std::int32_t* team = new_column<std::int32_t>(d, "team", n);  // index into team_names
  double* v_filtered = new_column<double>(d, "v_filtered", n);
  double* omega_filtered = new_column<double>(d, "omega_filtered", n);
  std::int8_t* filter = new_column<std::int8_t>(d, "filter", n);
  const Scenario& sc = h.run->simulator->scenario();
  std::size_t i = 0;
  for (const RobotRow& row : rows) {
    const RobotFrame& r = row.frame;
    t[i] = row.t;
    robot[i] = row.robot;
    x[i] = r.pose.x;
    y[i] = r.pose.y;
    theta[i] = r.pose.theta;
    v_cmd[i] = r.command.v;
    omega_cmd[i] = r.command.omega;
    v[i] = r.applied.v;
    omega[i] = r.applied.omega;
    v_left[i] = r.wheels.left;
    v_right[i] = r.wheels.right;
    singular[i] = r.singular ? 1 : 0;
    limited[i] = r.limit_flags != 0 ? 1 : 0;
    clearance_obstacle[i] = r.safety.obstacle_clearance;
    clearance_robot[i] = r.safety.robot_clearance;
    in_collision[i] = r.safety.in_collision ? 1 : 0;
    team[i] = sc.team_of(row.robot);
    v_filtered[i] = r.filtered.v;
    omega_filtered[i] = r.filtered.omega;
    filter[i] = (r.filter_flags & kFilterInfeasible) ? 2 : (r.filter_flags & kFilterActed) ? 1 : 0;  // as trajectory.csv
    ++i;
  }
  return d;
}

py::dict leader(const RunHandle& h) {
  const auto& rows = h.run->recorder->leader();
  py::dict d;
  d["t"] = column<double>(rows, [](const LeaderRow& r) { return r.t; });
  d["x_r"] = column<double>(rows, [](const LeaderRow& r) { return r.frame.reference.pose.x; });
  d["y_r"] = column<double>(rows, [](const LeaderRow& r) { return r.frame.reference.pose.y; });
  d["theta_r"] = column<double>(rows, [](const LeaderRow& r) { return r.frame.reference.pose.theta; });
  d["v_r"] = column<double>(rows, [](const LeaderRow& r) { return r.frame.reference.v; });
  d["omega_r"] = column<double>(rows, [](const LeaderRow& r) { return r.frame.reference.omega; });
  d["e1"] = column<double>(rows, [](const LeaderRow& r) { return r.frame.error.e1; });
  d["e2"] = column<double>(rows, [](const LeaderRow& r) { return r.frame.error.e2; });
  d["e3"] = column<double>(rows, [](const LeaderRow& r) { return r.frame.error.e3; });
  // The mode as its team's generator names it (leader.csv's text): a list of str.
  py::list mode;
  for (const LeaderRow& r : rows)
    mode.append(std::string(h.run->simulator->mode_name(static_cast<std::size_t>(r.team), r.frame.reference.mode)));
  d["mode"] = mode;
  d["obstacle"] = column<std::int32_t>(rows, [](const LeaderRow& r) { return r.frame.reference.obstacle; });
  d["team"] = column<std::int32_t>(rows, [](const LeaderRow& r) { return r.team; });
  return d;
}

py::dict formation(const RunHandle& h) {
  const auto& rows = h.run->recorder->constraints();
  const auto& labels = h.run->simulator->constraint_labels();
  auto label = [&labels](const ConstraintRow& r) -> const ConstraintLabel& {
    return labels[static_cast<std::size_t>(r.constraint)];
  };
  py::dict d;
  d["t"] = column<double>(rows, [](const ConstraintRow& r) { return r.t; });
  d["follower"] = column<std::int32_t>(rows, [&](const ConstraintRow& r) { return label(r).follower; });
  d["leader"] = column<std::int32_t>(rows, [&](const ConstraintRow& r) { return label(r).leader; });
  d["kind"] = column<std::int32_t>(rows, [&](const ConstraintRow& r) { return static_cast<int>(label(r).kind); });
  d["value"] = column<double>(rows, [](const ConstraintRow& r) { return r.sample.value; });
  d["setpoint"] = column<double>(rows, [](const ConstraintRow& r) { return r.sample.setpoint; });
  const Scenario& sc = h.run->simulator->scenario();
  d["team"] = column<std::int32_t>(rows, [&](const ConstraintRow& r) { return sc.team_of(label(r).follower); });
  return d;
}

py::list team_names(const RunHandle& h) {
  py::list out;
  for (const TeamConfig& t : h.run->simulator->scenario().teams) out.append(t.name);
  return out;
}

py::list robot_names(const RunHandle& h) {
  py::list out;
  for (const RobotSpec& r : h.run->simulator->scenario().robots) out.append(r.name);
  return out;
}

py::list kind_names() {
  py::list out;
  out.append(std::string(to_string(ConstraintKind::distance)));
  out.append(std::string(to_string(ConstraintKind::bearing)));
  out.append(std::string(to_string(ConstraintKind::displacement_x)));
  out.append(std::string(to_string(ConstraintKind::displacement_y)));
  return out;
}

void write(const RunHandle& h, const std::string& dir, bool figures, const std::string& format, bool animate, bool gif) {
  experiments::WriteOptions options;
  options.figures = figures;
  options.format = format;
  options.animate = animate;
  options.gif = gif;
  experiments::check_output_destination(dir);
  experiments::set_output_command("python3: lcform.Run.write('" + dir + "')");
  const py::gil_scoped_release release;  // figures and the video are drawn by subprocesses
  experiments::write_run(dir, *h.run, options);
}

/// The benchmark's baseline (benchmarks/bench_python.py): the same run as
/// lcform.run(path) -- load the file, simulate -- in C++ alone, `repeats`
/// times; the wall time of each [s].
std::vector<double> time_cpp_run(const std::string& path, int repeats) {
  const py::gil_scoped_release release;
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const Scenario scenario = load_scenario_file(path, experiments::strategies(),
                                                 experiments::scenario_load_options({}, std::nullopt, "", nullptr));
    const RunResult run = experiments::simulate(scenario, experiments::strategies());
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (run.trajectory_hash.empty()) throw std::logic_error("no run");
  }
  return times;
}

}  // namespace

void bind_run(py::module_& m) {
  py::class_<ScenarioHandle>(m, "Scenario")
      .def_property_readonly("name", [](const ScenarioHandle& s) { return s.scenario->name; })
      .def_property_readonly("resolved_yaml", [](const ScenarioHandle& s) { return write_scenario_yaml(*s.scenario); });
  py::class_<RunHandle>(m, "RunResult")
      .def("trajectory", &trajectory)
      .def("leader", &leader)
      .def("formation", &formation)
      .def("robot_names", &robot_names)
      .def("team_names", &team_names)
      .def("summary_json", [](const RunHandle& h) { return experiments::summary_json(*h.run); })
      .def("brief_report", [](const RunHandle& h) { return h.run->summary.brief_report(h.run->simulator->scenario()); })
      .def_property_readonly("resolved_yaml", [](const RunHandle& h) { return h.run->resolved_yaml; })
      .def_property_readonly("trajectory_hash", [](const RunHandle& h) { return h.run->trajectory_hash; })
      .def_property_readonly("status", [](const RunHandle& h) { return std::string(to_string(h.run->summary.status)); })
      .def("write", &write, py::arg("dir"), py::arg("figures"), py::arg("format"), py::arg("animate"), py::arg("gif"));
  m.def("load_scenario", &load, py::arg("kind"), py::arg("source"), py::arg("file_name"), py::arg("sets"),
        py::arg("params"), py::arg("seed"), py::arg("max_output_bytes"));
  m.def("simulate", &simulate, py::arg("scenario"));
  m.def("time_cpp_run", &time_cpp_run, py::arg("path"), py::arg("repeats"));
  m.def("kind_names", &kind_names);
  m.def("validate_file", [](const std::string& file, const std::vector<std::string>& sets, const std::string& params) {
    std::vector<ScenarioIssue> warnings;
    const experiments::ValidatedFile v = experiments::validate_file(file, sets, params, &warnings);
    py::dict d;
    d["kind"] = v.kind;
    d["name"] = v.name;
    d["text"] = v.text;
    d["warnings"] = warning_list(warnings);
    return d;
  });
}

}  // namespace lcform::python
