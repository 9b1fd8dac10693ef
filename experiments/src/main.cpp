// lcform: formation control and obstacle avoidance of nonholonomic robots.
// The command line: run, validate, plot, list.
//
// Exit codes (README "Quick start"): 0 success, 2 bad input (a file, an
// option or an output folder lcform may not write; nothing run, nothing
// written), 3 a run that did not reach its target, 1 a failure while running
// or writing, and "internal error: ..." for anything unforeseen (never an
// abort). CLI11's own exit codes do not leak out: its parse errors are bad
// input (2), --help is 0.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <functional>
#include <iostream>
#include <new>

#include "cli_hooks.hpp"
#include "lcform/core/scenario_error.hpp"
#include "lcform/experiments/commands.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/version.hpp"

namespace {

int lcform_main(int argc, char** argv) {
  using namespace lcform::experiments;
  CLI::App app{
      "lcform: formation control and limit-cycle obstacle avoidance of nonholonomic mobile robots.\n"
      "--set takes key.path=value, keys joined by '.', list items by [i], the value read as YAML,\n"
      "e.g. --set simulation.dt=0.005 --set 'robots[0].pose=[0,0,1.57]'"};
  app.require_subcommand(1);

  RunArgs run;
  std::string run_seed, run_max_output;
  CLI::App* run_cmd = app.add_subcommand("run", "Simulate a scenario and write its results and figures");
  run_cmd->add_option("scenario", run.scenario, "Scenario file (YAML)")->required();
  run_cmd->add_option("--out,-o", run.out,
                      "Output folder (default: out/<scenario name>); replaced whole only if lcform wrote it, or left as it was");
  run_cmd->add_option("--set", run.sets, "Override a scenario key: key.path=value (repeatable)");
  run_cmd->add_option("--params", run.params, "A file of key: value overrides (e.g. tuned.yaml), applied before --set");
  run_cmd->add_option("--seed", run_seed, "Seed for every random choice, 0 to 2^64-1 (overrides the scenario's)");
  run_cmd->add_option("--max-output", run_max_output,
                      "Largest estimated memory and CSV output of the run, e.g. 8G, 500M, 1e10 (default 4G)");
  run_cmd->add_flag("--no-plots", [&](std::int64_t) { run.figures = false; }, "Do not draw the PNG figures");
  run_cmd->add_flag("--quiet,-q", run.quiet, "Print nothing on success");
  run_cmd->add_option("--format", run.format, "Figure format: png, pdf or svg")->check(CLI::IsMember({"png", "pdf", "svg"}));
  run_cmd->add_flag("--animate", run.animate, "Also write animation.mp4 of the run (ffmpeg)");
  run_cmd->add_flag("--gif", run.gif, "With --animate: animation.gif instead of the MP4");

  std::string validate_file;
  std::vector<std::string> validate_sets;
  CLI::App* validate_cmd = app.add_subcommand("validate", "Check a scenario, suite or tuning file without running it");
  validate_cmd->add_option("file", validate_file, "Scenario, suite or tuning file (YAML)")->required();
  validate_cmd->add_option("--set", validate_sets, "Override a key: key.path=value (repeatable)");
  std::string validate_params;
  validate_cmd->add_option("--params", validate_params, "A file of key: value overrides (e.g. tuned.yaml), applied before --set");

  std::string plot_dir;
  CLI::App* plot_cmd = app.add_subcommand("plot", "Redraw the figures of a run from its CSV files");
  plot_cmd->add_option("dir", plot_dir, "A run's output folder")->required();
  std::string plot_format = "png";
  plot_cmd->add_option("--format", plot_format, "Figure format: png, pdf or svg")->check(CLI::IsMember({"png", "pdf", "svg"}));

  CLI::App* list_cmd = app.add_subcommand("list", "Print every registered strategy with its options, defaults and units");

  int hook_exit_code = 0;
  add_compare_command(app, &hook_exit_code);
  add_merge_command(app, &hook_exit_code);
  add_tune_command(app, &hook_exit_code);
  add_animate_command(app, &hook_exit_code);
  add_plugin_options(app);
  app.set_version_flag("--version", version_text(), "Print the version, the commit and the ABI tag, and exit");

  std::string command_line = "lcform";
  for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];
  set_output_command(command_line);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help (and --version) are CLI11 "errors" with exit code 0: print and succeed.
    const std::function<bool(CLI::App*)> any = [](CLI::App*) { return true; };
    const std::vector<CLI::App*> commands = app.get_subcommands(any);
    const bool known_command = argc > 1 && std::any_of(commands.begin(), commands.end(),
                                                       [&](CLI::App* s) { return s->check_name(argv[1]); });
    if (argc > 1 && argv[1][0] != '-' && !known_command) {
      std::string known;
      for (const CLI::App* s : commands) known += (known.empty() ? "" : ", ") + s->get_name();
      std::cerr << "error: no command '" << argv[1] << "' (the commands: " << known << "; see lcform --help)\n";
      return 2;
    }
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*run_cmd) {
    const std::optional<std::string> seed = run_cmd->count("--seed") > 0 ? std::optional(run_seed) : std::nullopt;
    const std::optional<std::string> max_output =
        run_cmd->count("--max-output") > 0 ? std::optional(run_max_output) : std::nullopt;
    if (!parse_run_options(seed, max_output, &run, std::cerr)) return 2;
    return run_command(run, std::cout, std::cerr);
  }
  if (*validate_cmd) return validate_command(validate_file, validate_sets, std::cout, std::cerr, validate_params);
  if (*plot_cmd) return plot_command(plot_dir, std::cout, std::cerr, plot_format);
  if (*list_cmd) return list_command(std::cout);
  return hook_exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  // The last line of defence: whatever a command did not handle ends with a
  // message and exit code 1, never with std::terminate's abort.
  try {
    return lcform_main(argc, argv);
  } catch (const lcform::ScenarioError& e) {
    for (const lcform::ScenarioIssue& issue : e.issues()) std::cerr << "error: " << issue.message() << "\n";
    return 2;
  } catch (const lcform::experiments::OutputRefused& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "internal error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "internal error: an unknown exception\n";
    return 1;
  }
}
