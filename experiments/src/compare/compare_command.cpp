// `lcform compare SUITE.yaml [--out DIR] [--jobs N] [--set ...]`: runs every
// method of a suite on every seed of its families and writes the results.
// Exit codes as the other commands: 0 done, 1 a write failed, 2 a bad suite,
// a bad option or an output folder lcform may not write (nothing run,
// nothing written).
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <memory>

#include "../cli_hooks.hpp"
#include "mpi_runner.hpp"
#include "shards.hpp"
#include "suite_json.hpp"
#include "suite_run.hpp"
#include "lcform/experiments/commands.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/plugins.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform::experiments {

namespace {

struct CompareArgs {
  std::string suite;
  std::string out;                        // empty: out/<suite name>
  long long jobs = -1;                    // -1: the suite's `jobs`
  std::vector<std::string> sets;          // --set on the suite file's keys
  std::vector<std::string> scenario_sets; // --scenario-set on every episode's scenario
  long long seeds = 0;                    // > 0: every family draws this many seeds
  bool jobs_given = false, seeds_given = false;
  bool figures = true;
  bool quiet = false;
  std::string format = "png";             // png, pdf or svg
  std::string episode;                    // METHOD/FAMILY/SEED_INDEX: rerun one episode into a run folder
  std::string shard;                      // K/N: the K-th of N slices (shards.hpp)
  bool resume = false;                    // continue a killed run from its journal
  bool mpi = false;                       // spread the episodes over the ranks of mpirun
};

/// The caps of the options (README "Caps").
constexpr long long kMaxJobs = 1024;
constexpr long long kMaxSeeds = 1000000;

/// `--episode METHOD/FAMILY/SEED_INDEX`: that episode's world, scenario and
/// run, written as `lcform run` writes one (the same trajectory hash as its
/// row of results.csv). Exit codes as `lcform run`: 0 reached, 3 any other
/// outcome or a world or scenario that cannot run (nothing written), 2 an
/// unknown episode, 1 a failed write.
int episode_command_run(const CompareArgs& args, const Suite& suite) {
  const auto first = args.episode.find('/');
  const auto last = args.episode.rfind('/');
  int method = -1, family = -1, seed_index = -1;
  if (first != std::string::npos && last != first) {
    const std::string m = args.episode.substr(0, first);
    const std::string f = args.episode.substr(first + 1, last - first - 1);
    for (std::size_t i = 0; i < suite.methods.size(); ++i)
      if (suite.methods[i].name == m) method = static_cast<int>(i);
    for (std::size_t j = 0; j < suite.families.size(); ++j)
      if (suite.families[j].name == f) family = static_cast<int>(j);
    try {
      std::size_t used = 0;
      seed_index = std::stoi(args.episode.substr(last + 1), &used);
      if (used != args.episode.size() - last - 1) seed_index = -1;
    } catch (const std::exception&) {
      seed_index = -1;
    }
  }
  if (method < 0 || family < 0 || seed_index < 0 ||
      seed_index >= suite.families[static_cast<std::size_t>(family)].seeds) {
    std::cerr << "error: --episode " << args.episode << ": expected METHOD/FAMILY/SEED_INDEX of suite " << suite.name
              << " (methods:";
    for (const MethodSpec& m : suite.methods) std::cerr << " " << m.name;
    std::cerr << "; families:";
    for (const FamilySpec& f : suite.families) std::cerr << " " << f.name << " (" << f.seeds << " seeds)";
    std::cerr << ")\nnothing was run or written\n";
    return 2;
  }
  const FamilyWorld world = episode_world(suite, family, seed_index, strategies());
  if (!world.valid) {
    std::cerr << "episode " << args.episode << ": world_invalid: " << world.invalid_reason
              << "\nnothing was run or written\n";
    return 3;
  }
  const std::uint64_t seed = episode_seed(suite.seed, suite.families[static_cast<std::size_t>(family)].name, seed_index);
  Scenario scenario;
  try {
    scenario = episode_scenario(suite, method, world, seed, strategies(), episode_label(suite, family, seed_index, world));
  } catch (const ScenarioError& e) {
    std::cerr << "episode " << args.episode << ": invalid (the method refused the world):\n";
    for (const ScenarioIssue& issue : e.issues()) std::cerr << "  " << issue.message() << "\n";
    std::cerr << "nothing was run or written\n";
    return 3;
  }
  const std::string dir = args.out.empty() ? "out/" + suite.name + "-episodes/" + suite.methods[static_cast<std::size_t>(method)].name +
                                                 "_" + suite.families[static_cast<std::size_t>(family)].name + "_" +
                                                 std::to_string(seed_index)
                                           : args.out;
  try {
    check_output_destination(dir);  // before the run (output_folder.hpp)
  } catch (const OutputRefused& e) {
    std::cerr << "error: " << e.what() << "\nnothing was run or written\n";
    return 2;
  }
  const RunResult run = simulate(scenario, strategies());
  try {
    WriteOptions options;
    options.figures = args.figures;
    options.format = args.format;
    write_run(dir, run, options);
  } catch (const OutputRefused& e) {
    std::cerr << "error: " << e.what() << "\nnothing was written to " << dir << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\nnothing was written to " << dir << "\n";
    return 1;
  }
  if (!args.quiet) {
    std::cout << "episode " << args.episode << " (seed " << seed << ", world draw " << world.attempt << "): "
              << to_string(run.summary.status) << ", trajectory hash " << run.trajectory_hash << "\n"
              << run.summary.brief_report(run.simulator->scenario()) << "  wrote " << dir << "/\n";
  }
  return run.summary.status == RunStatus::reached || run.summary.status == RunStatus::completed ? 0 : 3;
}

/// The suite the command line names, changed as it says: 0, or 2 with the errors printed.
int load_compare_suite(const CompareArgs& args, Suite* suite, std::ostream& err) {
  try {
    SuiteLoadOptions options;
    for (const std::string& s : args.sets) options.overrides.push_back(parse_override(s));
    for (const std::string& s : args.scenario_sets) options.scenario_overrides.push_back(parse_override(s));
    options.seeds = static_cast<int>(args.seeds);
    *suite = load_suite_file(args.suite, strategies(), options);
  } catch (const ScenarioError& e) {
    print_issues(e, err);
    err << "nothing was run or written\n";
    return 2;
  }
  return 0;
}

/// --out, --shard, --resume and the figures: 0, or 2 with the error printed.
int suite_run_options(const CompareArgs& args, const Suite& suite, detail::SuiteRunOptions* options, std::ostream& err) {
  if (!args.shard.empty() && !detail::parse_shard(args.shard, &options->shard)) {
    err << "error: --shard " << args.shard << ": expected K/N, 1 <= K <= N (N at most 100000)\n"
        << "nothing was run or written\n";
    return 2;
  }
  options->out = !args.out.empty() ? args.out
                 : options->shard.whole() ? "out/" + suite.name
                                          : detail::default_shard_folder(suite, options->shard);
  options->resume = args.resume;
  options->figures = args.figures;
  options->format = args.format;
  options->quiet = args.quiet;
  return 0;
}

/// `mpirun -np N lcform compare SUITE --mpi`: every rank loads the suite
/// and runs episodes; rank 0 hands them out as ranks ask (mpi_runner.hpp),
/// journals what comes back and writes the outputs. Exit codes as without
/// --mpi, on rank 0 (the other ranks end with 0, or with rank 0's refusal).
int mpi_compare_command(const CompareArgs& args) {
  if (!detail::mpi_built_in()) {
    std::cerr << "error: --mpi: this lcform was built without MPI (it is built in when CMake finds MPI: "
                 "apt-get install libopenmpi-dev openmpi-bin, then configure with -DLCFORM_WITH_MPI=ON)\n"
                 "nothing was run or written\n";
    return 2;
  }
  if (args.jobs > 1) {
    std::cerr << "error: --mpi runs one episode at a time on each rank: start one rank per core (mpirun -np N) "
                 "instead of --jobs\nnothing was run or written\n";
    return 2;
  }
  detail::MpiSession mpi;
  const bool root = mpi.rank() == 0;
  Suite suite;
  // Rank 0 speaks for the command; another rank only when it alone fails.
  std::ostringstream quiet;
  int code = load_compare_suite(args, &suite, root ? std::cerr : quiet);
  if (const int any = mpi.agree(code); any != 0) {
    if (!root && code != 0) std::cerr << "rank " << mpi.rank() << " (" << mpi.host() << "): " << quiet.str();
    return root ? any : 0;
  }
  // Every rank must run the same suite with the same lcform.
  const std::string mine = detail::suite_hash(suite) + " " + detail::lcform_build_version();
  const std::string theirs = mpi.broadcast(mine);
  if (mine != theirs) {
    std::cerr << "error: rank " << mpi.rank() << " (" << mpi.host() << ") has suite and lcform " << mine
              << ", rank 0 has " << theirs << ": every rank must see the same files and run the same build\n";
    code = 2;
  }
  // ... and the same plugin builds (their files' hashes, as lcform merge compares shards').
  std::string plugins;
  for (const LoadedPlugin& p : loaded_plugins()) plugins += (plugins.empty() ? "" : ", ") + p.file_hash;
  const std::string their_plugins = mpi.broadcast(plugins);
  if (code == 0 && plugins != their_plugins) {
    std::cerr << "error: rank " << mpi.rank() << " (" << mpi.host() << ") loaded plugins with file hashes ["
              << plugins << "], rank 0 [" << their_plugins
              << "]: every rank must load the same plugin builds\nnothing was run or written\n";
    code = 2;
  }
  if (const int any = mpi.agree(code); any != 0) {
    if (root && code == 0)
      std::cerr << "error: another rank has another suite, build or plugin build\nnothing was run or written\n";
    return root ? any : 0;
  }
  // Rank 0 takes over the journal (or starts one) and works out what is left.
  std::unique_ptr<detail::SuiteRun> run;
  if (root) {
    detail::SuiteRunOptions options;
    code = suite_run_options(args, suite, &options, std::cerr);
    if (code == 0) {
      run = std::make_unique<detail::SuiteRun>(suite, strategies(), options);
      code = run->prepare(std::cerr);
    }
  }
  if (const int any = mpi.agree(code); any != 0) return root ? any : 0;
  if (!root) {
    detail::mpi_work(mpi, suite, strategies());
    return 0;
  }
  try {
    detail::mpi_collect(mpi, *run, strategies());
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    run->report_kept(std::cerr);
    mpi.abort(1);
  }
  return run->finish(std::cout, std::cerr, mpi.size());
}

int compare_command(const CompareArgs& args) {
  if (args.jobs_given && (args.jobs < 0 || args.jobs > kMaxJobs)) {
    std::cerr << "error: --jobs: must be 0 (every core) to " << kMaxJobs << ", got " << args.jobs
              << "\nnothing was run or written\n";
    return 2;
  }
  if (args.seeds_given && (args.seeds < 1 || args.seeds > kMaxSeeds)) {
    std::cerr << "error: --seeds: must be 1 to " << kMaxSeeds << " seeds per family, got " << args.seeds
              << "\nnothing was run or written\n";
    return 2;
  }
  if (!args.episode.empty() && (!args.shard.empty() || args.resume || args.mpi)) {
    std::cerr << "error: --episode reruns one episode: it takes neither --shard, --resume nor --mpi\n"
              << "nothing was run or written\n";
    return 2;
  }
  if (args.mpi) return mpi_compare_command(args);
  Suite suite;
  if (const int code = load_compare_suite(args, &suite, std::cerr); code != 0) return code;
  if (!args.episode.empty()) return episode_command_run(args, suite);
  detail::SuiteRunOptions options;
  if (const int code = suite_run_options(args, suite, &options, std::cerr); code != 0) return code;
  detail::SuiteRun run(suite, strategies(), options);
  if (const int refused = run.prepare(std::cerr); refused != 0) return refused;
  const int jobs = detail::resolve_jobs(args.jobs >= 0 ? static_cast<int>(args.jobs) : suite.jobs, run.total());
  try {
    run.run_threads(jobs);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    run.report_kept(std::cerr);
    return 1;
  }
  return run.finish(std::cout, std::cerr, jobs);
}

/// The families and their knobs, for `lcform compare --help`.
std::string families_help() {
  std::ostringstream out;
  out << "Families (families[i].type) and their knobs (defaults; `difficulty:` sets the starred one;\n"
         "r_f: the base scenario's formation radius at the start):\n";
  for (const FamilyInfo& info : family_infos()) {
    out << "  " << to_string(info.type) << ": " << info.description << "\n";
    for (const FamilyKnob& k : info.knobs) {
      std::ostringstream def;
      if (k.per_formation_radius > 0.0) def << k.per_formation_radius << " r_f";
      else def << k.default_value;
      out << "    " << (k.name == info.difficulty ? "*" : " ") << std::left << std::setw(20) << k.name << std::setw(7)
          << (k.unit.empty() ? "-" : k.unit) << "default " << std::setw(8) << def.str() << " " << k.description << "\n";
    }
  }
  out << "Suite keys of the world check and the danger zone: safety_distance [m] (0.05), world_clearance [m] (0.05),\n"
         "world_redraws (20), world_cell [m] (0: (r_f + world_clearance) / 8).\n";
  return out.str();
}

}  // namespace

void add_compare_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand("compare", "Compare methods over seeded scenario families (results.csv, report.md, benchmark.log, plots)");
  cmd->add_option("suite", args->suite, "Suite file (YAML): methods, families, seeds")->required();
  cmd->add_option("--out,-o", args->out,
                  "Output folder (default: out/<suite name>); replaced whole only if lcform wrote it, or left as it was");
  cmd->add_option("--jobs,-j", args->jobs,
                  "Worker threads, 0 (every core) to 1024 (default: the suite's jobs); results do not depend on it");
  cmd->add_option("--set", args->sets, "Override a suite key: key.path=value, e.g. families[1].density=0.4 (repeatable)");
  cmd->add_option("--scenario-set", args->scenario_sets, "Override a key of every episode's scenario, e.g. simulation.dt=0.005 (repeatable)");
  cmd->add_option("--seeds", args->seeds, "Seeds per family, 1 to 10^6, for every family (a quick look)");
  cmd->add_flag("--no-plots", [args](std::int64_t) { args->figures = false; }, "Do not draw the plots");
  cmd->add_option("--format", args->format, "Figure format: png, pdf or svg")
      ->check(CLI::IsMember({"png", "pdf", "svg"}));
  cmd->add_option("--episode", args->episode,
                  "Rerun one episode, METHOD/FAMILY/SEED_INDEX, into its own run folder (--out; default "
                  "out/<suite>-episodes/METHOD_FAMILY_SEED): CSV files, figures, scenario.resolved.yaml");
  cmd->add_option("--shard", args->shard,
                  "Run the K-th of N disjoint slices of the episodes, K/N (a job array's task); "
                  "lcform merge joins the shards' folders (default out/<suite>-shard-K-of-N)");
  cmd->add_flag("--resume", args->resume,
                "Continue a killed run of the same command from its journal (the staging folder beside --out)");
  cmd->add_flag("--mpi", args->mpi,
                "Spread the episodes over the ranks of mpirun -np N (one thread each); rank 0 writes the outputs");
  cmd->add_flag("--quiet,-q", args->quiet, "No progress bar and nothing printed on success");
  cmd->footer(families_help());
  cmd->callback([args, exit_code, cmd] {
    args->jobs_given = cmd->count("--jobs") > 0;
    args->seeds_given = cmd->count("--seeds") > 0;
    *exit_code = compare_command(*args);
  });
}

}  // namespace lcform::experiments
