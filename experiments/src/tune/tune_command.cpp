// `lcform tune TUNE.yaml [--out DIR] [--set key=value ...]`: gain tuning over
// simulated runs (issue 4). --set overrides keys of the TUNING file (for
// example backend.type=nlopt). Writes tuned.yaml, report.json, history.csv
// and cost.png all or nothing (the staging pattern of write_run.cpp). Exit
// codes: 0 done, 1 a failure while tuning or writing, 2 a bad tuning file
// or scenario (nothing written).
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "../cli_hooks.hpp"
#include "lcform/experiments/commands.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuner.hpp"
#include "tune_output.hpp"

namespace lcform::experiments {

namespace {

struct TuneArgs {
  std::string file;
  std::string out;
  std::vector<std::string> sets;
  std::string params;  // --params FILE: scenario overrides for every training and test scenario
  int jobs = -1;       // --jobs: scenarios evaluated in parallel (-1: the file's backend.threads)
  bool figures = true;
  std::string format = "png";  // of cost.<format>
  bool quiet = false;
};

int tune_command(const TuneArgs& args) {
  using namespace lcform::tuning;
  TuningSpec spec;
  TuningProblem problem;
  try {
    std::vector<Override> overrides;
    for (const std::string& s : args.sets) overrides.push_back(parse_override(s));
    spec = load_tuning_file(args.file, overrides);
    if (args.jobs >= 0) spec.backend.threads = args.jobs;
    const std::vector<Override> scenario_overrides = args.params.empty() ? std::vector<Override>{} : load_params_file(args.params);
    problem = build_problem(spec, strategies(), scenario_overrides);
  } catch (const ScenarioError& e) {
    print_issues(e, std::cerr);
    std::cerr << "nothing was written\n";
    return 2;
  }
  const std::string dir = args.out.empty() ? "out/tune-" + spec.name : args.out;
  try {
    check_output_destination(dir);  // before tuning: a refused folder costs nothing
  } catch (const OutputRefused& e) {
    std::cerr << "error: " << e.what() << "\nnothing was written\n";
    return 2;
  }
  TuneOptions options;
  auto last = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  if (!args.quiet) {
    options.progress = [&last](const Progress& p) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::milliseconds(200)) return;
      last = now;
      // In what the backend bounds: Ceres iterations of max_iterations, NLopt evaluations of max_evaluations.
      const std::string start = p.starts > 1 ? "start " + std::to_string(p.start + 1) + "/" + std::to_string(p.starts) + " " : "";
      std::fprintf(stderr, "\rtune %s[%s] %s %d/%d  cost %.6g  best %.6g   ", start.c_str(), p.phase.c_str(), p.unit,
                   p.done, p.budget, p.cost, p.best);
      std::fflush(stderr);
    };
  }
  TuningResult result;
  try {
    result = tune(problem, options);
  } catch (const std::exception& e) {
    std::cerr << "\nerror: tuning failed: " << e.what() << "\nnothing was written to " << dir << "\n";
    return 1;
  }
  if (!args.quiet) std::cerr << "\n";
  try {
    write_tuning_outputs(dir, problem, result, args.figures, args.format);
  } catch (const OutputRefused& e) {
    std::cerr << "error: " << e.what() << "\nnothing was written to " << dir << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\nnothing was written to " << dir << "\n";
    return 1;
  }
  if (!args.quiet) std::cout << tuning_brief_report(problem, result) << "  wrote " << dir << "/ (tuned.yaml, report.json, history.csv, scenarios/"
                             << (args.figures ? ", cost." + args.format : std::string()) << ")\n";
  return 0;
}

}  // namespace

void add_tune_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* cmd = app.add_subcommand("tune", "Tune gains over simulated runs (Ceres or NLopt), train and held-out test sets");
  cmd->add_option("file", args->file, "Tuning file (YAML)")->required();
  cmd->add_option("--out,-o", args->out, "Output folder (default: out/tune-<name>); replaced whole, or left as it was");
  cmd->add_option("--set", args->sets, "Override a key of the tuning file: key.path=value (repeatable)");
  cmd->add_option("--params", args->params,
                  "A file of scenario key: value overrides (e.g. an earlier tuned.yaml) for every training and test scenario");
  cmd->add_option("--jobs,-j", args->jobs, "Scenarios evaluated in parallel (0: every core; default: backend.threads)")
      ->check(CLI::Range(0, 4096));
  cmd->add_flag("--no-plots", [args](std::int64_t) { args->figures = false; }, "Do not draw cost.png");
  cmd->add_option("--format", args->format, "Figure format: png, pdf or svg")->check(CLI::IsMember({"png", "pdf", "svg"}));
  cmd->add_flag("--quiet,-q", args->quiet, "No progress line, no report on success");
  cmd->callback([args, exit_code] { *exit_code = tune_command(*args); });
}

}  // namespace lcform::experiments
