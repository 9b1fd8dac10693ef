#include "lcform/experiments/commands.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/compare_suite.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuning_problem.hpp"
#include "lcform/tuning/tuning_spec.hpp"

namespace lcform::experiments {

namespace {

/// --params FILE first, then every --set: a --set wins over the file.
LoadOptions load_options(const std::vector<std::string>& sets, std::optional<std::uint64_t> seed,
                         const std::string& params = "") {
  LoadOptions o;
  if (!params.empty()) o.overrides = load_params_file(params);
  for (const std::string& s : sets) o.overrides.push_back(parse_override(s));
  o.seed = seed;
  return o;
}

void print_issues(const ScenarioError& e, std::ostream& err) {
  for (const ScenarioIssue& issue : e.issues()) err << "error: " << issue.message() << "\n";
}

}  // namespace

int run_command(const RunArgs& args, std::ostream& out, std::ostream& err) {
  Scenario scenario;
  try {
    scenario = load_scenario_file(args.scenario, strategies(), load_options(args.sets, args.seed, args.params));
  } catch (const ScenarioError& e) {
    print_issues(e, err);
    return 2;
  }
  const std::string dir = args.out.empty() ? "out/" + scenario.name : args.out;
  RunResult run = simulate(scenario, strategies());
  try {
    WriteOptions options;
    options.figures = args.figures;
    options.format = args.format;
    options.animate = args.animate;
    options.gif = args.gif;
    write_run(dir, run, options);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\nnothing was written to " << dir << "\n";
    return 1;
  }
  if (!args.quiet) {
    out << run.summary.brief_report(run.simulator->scenario());
    out << "  wrote " << dir << "/ (trajectory.csv, leader.csv, formation.csv, summary.json, scenario.resolved.yaml"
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
/// (whose loader then reports what is wrong with it).
FileKind file_kind(const std::string& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  try {
    const YAML::Node root = YAML::Load(text.str());
    if (!root.IsMap()) return FileKind::scenario;
    if (root["methods"] || root["families"]) return FileKind::suite;
    if (root["parameters"] || root["train"] || root["test"]) return FileKind::tuning;
  } catch (const YAML::Exception&) {
  }
  return FileKind::scenario;
}

}  // namespace

int validate_command(const std::string& file, const std::vector<std::string>& sets, std::ostream& out, std::ostream& err,
                     const std::string& params) {
  try {
    switch (file_kind(file)) {
      case FileKind::suite: {
        SuiteLoadOptions options;
        for (const std::string& s : sets) options.overrides.push_back(parse_override(s));
        const Suite suite = load_suite_file(file, strategies(), options);
        out << file << ": valid suite '" << suite.name << "' (" << suite.methods.size() << " methods, "
            << suite.families.size() << " families)\n";
        return 0;
      }
      case FileKind::tuning: {
        std::vector<Override> overrides;
        for (const std::string& s : sets) overrides.push_back(parse_override(s));
        const tuning::TuningSpec spec = tuning::load_tuning_file(file, overrides);
        const tuning::TuningProblem problem = tuning::build_problem(
            spec, strategies(), params.empty() ? std::vector<Override>{} : load_params_file(params));
        out << file << ": valid tuning file '" << spec.name << "' (" << problem.parameters.size() << " parameters)\n";
        return 0;
      }
      case FileKind::scenario: {
        const Scenario s = load_scenario_file(file, strategies(), load_options(sets, std::nullopt, params));
        out << file << ": valid scenario '" << s.name << "' (" << s.robots.size() << " robots, "
            << s.world.obstacles.size() << " obstacles, reference " << s.reference.type << ")\n";
        return 0;
      }
    }
  } catch (const ScenarioError& e) {
    print_issues(e, err);
    return 2;
  }
  return 2;
}

int plot_command(const std::string& run_dir, std::ostream& out, std::ostream& err, const std::string& format) {
  try {
    draw_figures(run_dir, format);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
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
    out << "  " << name << ": " << entry.description << (entry.templated() ? " [exact derivatives]" : "") << "\n";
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
  out << "Formation presets (formation.preset):\n";
  for (const auto& [name, preset] : r.formation_presets) {
    out << "  " << name << " (" << preset.num_robots << " robots): " << preset.description << "\n";
    print_params(out, preset.params);
  }
  return 0;
}

}  // namespace lcform::experiments
