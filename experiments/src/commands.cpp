#include "lcform/experiments/commands.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "lcform/core/scenario_io.hpp"
#include "lcform/core/yaml_reader.hpp"
#include "lcform/experiments/compare_suite.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/plugins.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuning_problem.hpp"
#include "lcform/tuning/tuning_spec.hpp"

namespace lcform::experiments {

/// --params FILE first, then every --set: a --set wins over the file.
LoadOptions scenario_load_options(const std::vector<std::string>& sets, std::optional<std::uint64_t> seed,
                                  const std::string& params, std::vector<ScenarioIssue>* warnings,
                                  double max_output_bytes) {
  LoadOptions o;
  if (!params.empty()) o.overrides = load_params_file(params);
  for (const std::string& s : sets) o.overrides.push_back(parse_override(s));
  o.seed = seed;
  o.warnings = warnings;
  o.max_output_bytes = max_output_bytes;
  return o;
}

void print_issues(const ScenarioError& e, std::ostream& err) {
  bool unknown_strategy = false;
  for (const ScenarioIssue& issue : e.issues()) {
    err << "error: " << issue.message() << "\n";
    unknown_strategy = unknown_strategy || issue.kind == ErrorKind::unknown_strategy;
  }
  if (!unknown_strategy) return;
  std::string loaded;
  for (const LoadedPlugin& p : loaded_plugins()) loaded += (loaded.empty() ? "" : ", ") + p.path;
  err << "hint: a strategy from a plugin needs the plugin loaded: --plugin FILE, or the file's `plugins:` list with "
         "--allow-plugins (docs/extending.md, \"Load it\"); plugins loaded: "
      << (loaded.empty() ? "none" : loaded) << "\n";
}

namespace {

void print_warnings(const std::vector<ScenarioIssue>& warnings, std::ostream& err) {
  for (const ScenarioIssue& w : warnings) err << "warning: " << w.message() << "\n";
}

}  // namespace

std::optional<double> parse_size(const std::string& text) {
  if (text.empty() || text.size() > 40) return std::nullopt;
  std::size_t end = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &end);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const std::string unit = text.substr(end);
  static const std::pair<const char*, double> units[] = {
      {"", 1.0},      {"B", 1.0},     {"k", 1e3},     {"K", 1e3},     {"kB", 1e3},    {"M", 1e6},
      {"MB", 1e6},    {"G", 1e9},     {"GB", 1e9},    {"T", 1e12},    {"TB", 1e12},   {"KiB", 1024.0},
      {"MiB", 1048576.0}, {"GiB", 1073741824.0}, {"TiB", 1099511627776.0}};
  for (const auto& [name, factor] : units) {
    if (unit == name) {
      const double bytes = value * factor;
      if (!std::isfinite(bytes) || !(bytes > 0.0)) return std::nullopt;
      return bytes;
    }
  }
  return std::nullopt;
}

bool parse_run_options(const std::optional<std::string>& seed, const std::optional<std::string>& max_output,
                       RunArgs* args, std::ostream& err) {
  if (seed) {
    args->seed = parse_uint64(*seed);
    if (!args->seed) {
      err << "error: --seed: expected a whole number 0 to 18446744073709551615 (2^64 - 1), got '" << *seed << "'\n";
      return false;
    }
  }
  if (max_output) {
    const auto bytes = parse_size(*max_output);
    if (!bytes) {
      err << "error: --max-output: expected a size such as 8G, 500M or 1e10 (bytes), got '" << *max_output << "'\n";
      return false;
    }
    args->max_output_bytes = *bytes;
  }
  return true;
}

int run_command(const RunArgs& args, std::ostream& out, std::ostream& err) {
  Scenario scenario;
  std::vector<ScenarioIssue> warnings;
  try {
    scenario = load_scenario_file(args.scenario, strategies(),
                                  scenario_load_options(args.sets, args.seed, args.params, &warnings, args.max_output_bytes));
  } catch (const ScenarioError& e) {
    print_issues(e, err);
    err << "nothing was run or written\n";
    return 2;
  }
  print_warnings(warnings, err);
  const std::string dir = args.out.empty() ? "out/" + scenario.name : args.out;
  // The destination is checked before the run, so a refused folder costs nothing.
  try {
    check_output_destination(dir);
  } catch (const OutputRefused& e) {
    err << "error: " << e.what() << "\nnothing was run or written\n";
    return 2;
  }
  RunResult run;
  try {
    run = simulate(scenario, strategies());
  } catch (const std::exception& e) {  // the recorder out of memory: it says so
    err << "error: the run failed: " << e.what() << "\nnothing was written to " << dir << "\n";
    return 1;
  }
  try {
    WriteOptions options;
    options.figures = args.figures;
    options.format = args.format;
    options.animate = args.animate;
    options.gif = args.gif;
    write_run(dir, run, options);
  } catch (const OutputRefused& e) {
    err << "error: " << e.what() << "\nnothing was written to " << dir << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\nnothing was written to " << dir << "\n";
    return 1;
  }
  if (!args.quiet) {
    out << run.summary.brief_report(run.simulator->scenario());
    out << "  wrote " << dir << "/ (trajectory.csv, leader.csv, formation.csv, "
        << (run.simulator->moving_obstacles().empty() ? "" : "obstacles.csv, ") << "summary.json, scenario.resolved.yaml"
        << (args.figures ? ", figures" : "") << (args.animate ? (args.gif ? ", animation.gif" : ", animation.mp4") : "")
        << ")\n";
  }
  const RunStatus s = run.summary.status;
  return (s == RunStatus::reached || s == RunStatus::completed) ? 0 : 3;
}

namespace {

enum class FileKind { scenario, suite, tuning };

/// What a file is, by its top-level keys: a suite has methods or families, a
/// tuning file parameters, train or test; anything else is read as a scenario
/// (whose loader then reports what is wrong with it). Throws ScenarioError
/// (io) for what is not a readable regular file.
FileKind file_kind(const std::string& file) {
  const std::string text = read_input_file(file);
  // Block-style files: a top-level key starts a line. (A large scenario is
  // not parsed twice for this.)
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line(text.data() + pos, end - pos);
    for (const char* key : {"methods:", "families:"})
      if (line.rfind(key, 0) == 0) return FileKind::suite;
    for (const char* key : {"parameters:", "train:", "test:"})
      if (line.rfind(key, 0) == 0) return FileKind::tuning;
    pos = end + 1;
  }
  if (text.size() > (1u << 20)) return FileKind::scenario;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return FileKind::scenario;
    if (root["methods"] || root["families"]) return FileKind::suite;
    if (root["parameters"] || root["train"] || root["test"]) return FileKind::tuning;
  } catch (const YAML::Exception&) {
  }
  return FileKind::scenario;
}

}  // namespace

ValidatedFile validate_file(const std::string& file, const std::vector<std::string>& sets, const std::string& params,
                            std::vector<ScenarioIssue>* warnings) {
  std::ostringstream text;
  switch (file_kind(file)) {
    case FileKind::suite: {
      SuiteLoadOptions options;
      for (const std::string& s : sets) options.overrides.push_back(parse_override(s));
      const Suite suite = load_suite_file(file, strategies(), options);
      text << file << ": valid suite '" << suite.name << "' (" << suite.methods.size() << " methods, "
           << suite.families.size() << " families)";
      return {"suite", suite.name, text.str()};
    }
    case FileKind::tuning: {
      std::vector<Override> overrides;
      for (const std::string& s : sets) overrides.push_back(parse_override(s));
      const tuning::TuningSpec spec = tuning::load_tuning_file(file, overrides);
      const tuning::TuningProblem problem = tuning::build_problem(
          spec, strategies(), params.empty() ? std::vector<Override>{} : load_params_file(params));
      text << file << ": valid tuning file '" << spec.name << "' (" << problem.parameters.size() << " parameters)";
      return {"tuning", spec.name, text.str()};
    }
    case FileKind::scenario:
      break;
  }
  const Scenario s = load_scenario_file(file, strategies(), scenario_load_options(sets, std::nullopt, params, warnings));
  text << file << ": valid scenario '" << s.name << "' (" << s.robots.size() << " robots, " << s.world.obstacles.size()
       << " obstacles, reference " << s.teams[0].reference.type << ")";
  return {"scenario", s.name, text.str()};
}

int validate_command(const std::string& file, const std::vector<std::string>& sets, std::ostream& out, std::ostream& err,
                     const std::string& params) {
  std::vector<ScenarioIssue> warnings;
  try {
    const ValidatedFile valid = validate_file(file, sets, params, &warnings);
    print_warnings(warnings, err);
    out << valid.text << "\n";
    return 0;
  } catch (const ScenarioError& e) {
    print_issues(e, err);
    return 2;
  }
}

int plot_command(const std::string& run_dir, std::ostream& out, std::ostream& err, const std::string& format) {
  namespace fs = std::filesystem;
  // Only a run's output folder: lcform writes only into folders it made.
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(run_dir, ec);
  std::string why;
  if (!fs::exists(st)) why = "no such folder";
  else if (!fs::is_directory(st)) why = "is not a folder";
  else if (const std::string problem = output_folder_problem(run_dir); !problem.empty()) why = problem;
  else if (!fs::exists(fs::path(run_dir) / "trajectory.csv") || !fs::exists(fs::path(run_dir) / "summary.json"))
    why = "is not the output folder of a run (no trajectory.csv and summary.json)";
  if (!why.empty()) {
    err << "error: " << run_dir << ": " << why << "; lcform plot redraws the figures of a folder written by lcform run\n";
    return 2;
  }
  try {
    redraw_figures(run_dir, format);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\nthe folder was left as it was\n";
    return 1;
  }
  out << "figures written to " << run_dir << "\n";
  return 0;
}

namespace {

void print_params(std::ostream& out, const std::vector<ParamInfo>& params) {
  for (const ParamInfo& p : params) {
    out << "    " << std::left << std::setw(18) << p.name << " " << std::setw(9) << (p.unit.empty() ? "-" : p.unit)
        << "default " << std::setw(10) << format_value(p.default_value);
    if (p.kind == ParamKind::real || p.kind == ParamKind::integer) out << " range " << std::setw(14) << p.range.describe();
    else if (!p.choices.empty()) {
      std::string c;
      for (const std::string& x : p.choices) c += (c.empty() ? "" : "|") + x;
      out << " (one of " << c << ")";
    } else out << " (" << to_string(p.kind) << ")";
    if (p.tunable) out << " [tunable]";
    out << "  " << p.description << "\n";
  }
}

template <class Registry>
void print_registry(std::ostream& out, const char* title, const Registry& registry) {
  out << title << ":\n";
  for (const auto& [name, entry] : registry.entries()) {
    out << "  " << name << ": " << entry.description << (entry.templated() ? " [exact derivatives]" : "")
        << (entry.origin != "built-in" ? " [plugin " + entry.origin + "]" : "") << "\n";
    print_params(out, entry.params);
  }
  out << "\n";
}

}  // namespace

int list_command(std::ostream& out) {
  const StrategyRegistry& r = strategies();
  out << "Strategies, chosen by `type:` in a scenario (angles marked deg are degrees in the file).\n\n";
  print_registry(out, "Reference generators (leader.reference)", r.references);
  print_registry(out, "Tracking controllers (leader.tracking)", r.trackers);
  print_registry(out, "Formation laws (formation.followers[i].law)", r.formations);
  print_registry(out, "Faults in the loop (faults.<name>)", r.faults);
  print_registry(out, "Safety filters (robot_defaults.safety_filter, robots[i].safety_filter)", r.filters);
  out << "Formation presets (formation.preset):\n";
  for (const auto& [name, preset] : r.formation_presets) {
    out << "  " << name << " (" << preset.num_robots << " robots): " << preset.description
        << (preset.origin != "built-in" ? " [plugin " + preset.origin + "]" : "") << "\n";
    print_params(out, preset.params);
  }
  return 0;
}

}  // namespace lcform::experiments
