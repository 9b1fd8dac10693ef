// `lcform compare SUITE.yaml [--out DIR] [--jobs N] [--set ...]`: runs every
// method of a suite on every seed of its families and writes the results.
// Exit codes as the other commands: 0 done, 1 a write failed, 2 a bad suite
// (nothing run, nothing written).
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <memory>

#include "../cli_hooks.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform::experiments {

namespace {

struct CompareArgs {
  std::string suite;
  std::string out;                        // empty: out/<suite name>
  int jobs = -1;                          // -1: the suite's `jobs`
  std::vector<std::string> sets;          // --set on the suite file's keys
  std::vector<std::string> scenario_sets; // --scenario-set on every episode's scenario
  int seeds = 0;                          // > 0: every family draws this many seeds
  bool figures = true;
  bool quiet = false;
};

int compare_command(const CompareArgs& args) {
  Suite suite;
  try {
    SuiteLoadOptions options;
    for (const std::string& s : args.sets) options.overrides.push_back(parse_override(s));
    for (const std::string& s : args.scenario_sets) options.scenario_overrides.push_back(parse_override(s));
    options.seeds = args.seeds;
    suite = load_suite_file(args.suite, strategies(), options);
  } catch (const ScenarioError& e) {
    for (const ScenarioIssue& issue : e.issues()) std::cerr << "error: " << issue.message() << "\n";
    std::cerr << "nothing was run or written\n";
    return 2;
  }
  const std::string dir = args.out.empty() ? "out/" + suite.name : args.out;
  const int jobs = args.jobs >= 0 ? args.jobs : suite.jobs;
  const SuiteResults results = run_suite(suite, strategies(), jobs, args.quiet ? ProgressCallback{} : stderr_progress(suite.name));
  try {
    write_compare(dir, suite, results, CompareWriteOptions{args.figures});
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\nnothing was written to " << dir << "\n";
    return 1;
  }
  if (!args.quiet) {
    std::size_t reached = 0;
    for (const EpisodeResult& e : results.episodes) reached += e.reached() ? 1 : 0;
    std::cout << "suite " << suite.name << ": " << results.episodes.size() << " episodes (" << reached
              << " reached the target) on " << results.jobs << " worker(s) in " << results.wall_time << " s\n"
              << "  wrote " << dir << "/ (results.csv, report.md, benchmark.log, paths/"
              << (args.figures ? ", plots" : "") << ")\n";
  }
  return 0;
}

/// The families and their knobs, for `lcform compare --help`.
std::string families_help() {
  std::ostringstream out;
  out << "Families (families[i].type) and their knobs (defaults; `difficulty:` sets the starred one):\n";
  for (const FamilyInfo& info : family_infos()) {
    out << "  " << to_string(info.type) << ": " << info.description << "\n";
    for (const FamilyKnob& k : info.knobs) {
      out << "    " << (k.name == info.difficulty ? "*" : " ") << std::left << std::setw(14) << k.name << std::setw(7)
          << (k.unit.empty() ? "-" : k.unit) << "default " << std::setw(6) << k.default_value << " " << k.description
          << "\n";
    }
  }
  return out.str();
}

}  // namespace

void add_compare_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand("compare", "Compare methods over seeded scenario families (results.csv, report.md, benchmark.log, plots)");
  cmd->add_option("suite", args->suite, "Suite file (YAML): methods, families, seeds")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out,-o", args->out, "Output folder (default: out/<suite name>); replaced whole, or left as it was");
  cmd->add_option("--jobs,-j", args->jobs, "Worker threads (default: the suite's jobs; 0: every core); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", args->sets, "Override a suite key: key.path=value, e.g. families[1].density=0.4 (repeatable)");
  cmd->add_option("--scenario-set", args->scenario_sets, "Override a key of every episode's scenario, e.g. simulation.dt=0.005 (repeatable)");
  cmd->add_option("--seeds", args->seeds, "Seeds per family, for every family (a quick look)")->check(CLI::PositiveNumber);
  cmd->add_flag("--no-plots", [args](std::int64_t) { args->figures = false; }, "Do not draw the PNG plots");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress bar and nothing printed on success");
  cmd->footer(families_help());
  cmd->callback([args, exit_code] { *exit_code = compare_command(*args); });
}

}  // namespace lcform::experiments
