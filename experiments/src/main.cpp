// lcform: formation control and obstacle avoidance of nonholonomic robots.
// The command line: run, validate, plot, list.
#include <CLI/CLI.hpp>
#include <iostream>

#include "cli_hooks.hpp"
#include "lcform/experiments/commands.hpp"

int main(int argc, char** argv) {
  using namespace lcform::experiments;
  CLI::App app{
      "lcform: formation control and limit-cycle obstacle avoidance of nonholonomic mobile robots.\n"
      "--set takes key.path=value, keys joined by '.', list items by [i], the value read as YAML,\n"
      "e.g. --set simulation.dt=0.005 --set 'robots[0].pose=[0,0,1.57]'"};
  app.require_subcommand(1);

  RunArgs run;
  CLI::App* run_cmd = app.add_subcommand("run", "Simulate a scenario and write its results and figures");
  run_cmd->add_option("scenario", run.scenario, "Scenario file (YAML)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--out,-o", run.out, "Output folder (default: out/<scenario name>); replaced whole, or left as it was");
  run_cmd->add_option("--set", run.sets, "Override a scenario key: key.path=value (repeatable)");
  run_cmd->add_option("--params", run.params, "A file of key: value overrides (e.g. tuned.yaml), applied before --set");
  run_cmd->add_option("--seed", run.seed, "Seed for every random choice (overrides the scenario's)");
  run_cmd->add_flag("--no-plots", [&](std::int64_t) { run.figures = false; }, "Do not draw the PNG figures");
  run_cmd->add_flag("--quiet,-q", run.quiet, "Print nothing on success");
  run_cmd->add_option("--format", run.format, "Figure format: png, pdf or svg")->check(CLI::IsMember({"png", "pdf", "svg"}));
  run_cmd->add_flag("--animate", run.animate, "Also write animation.mp4 of the run (ffmpeg)");
  run_cmd->add_flag("--gif", run.gif, "With --animate: animation.gif instead of the MP4");

  std::string validate_file;
  std::vector<std::string> validate_sets;
  CLI::App* validate_cmd = app.add_subcommand("validate", "Check a scenario file without running it");
  validate_cmd->add_option("file", validate_file, "Scenario file (YAML)")->required();
  validate_cmd->add_option("--set", validate_sets, "Override a scenario key: key.path=value (repeatable)");
  std::string validate_params;
  validate_cmd->add_option("--params", validate_params, "A file of key: value overrides (e.g. tuned.yaml), applied before --set");

  std::string plot_dir;
  CLI::App* plot_cmd = app.add_subcommand("plot", "Redraw the figures of a run from its CSV files");
  plot_cmd->add_option("dir", plot_dir, "A run's output folder")->required()->check(CLI::ExistingDirectory);
  std::string plot_format = "png";
  plot_cmd->add_option("--format", plot_format, "Figure format: png, pdf or svg")->check(CLI::IsMember({"png", "pdf", "svg"}));

  CLI::App* list_cmd = app.add_subcommand("list", "Print every registered strategy with its options, defaults and units");

  int hook_exit_code = 0;
  add_compare_command(app, &hook_exit_code);
  add_tune_command(app, &hook_exit_code);
  add_animate_command(app, &hook_exit_code);

  CLI11_PARSE(app, argc, argv);
  if (*run_cmd) return run_command(run, std::cout, std::cerr);
  if (*validate_cmd) return validate_command(validate_file, validate_sets, std::cout, std::cerr, validate_params);
  if (*plot_cmd) return plot_command(plot_dir, std::cout, std::cerr, plot_format);
  if (*list_cmd) return list_command(std::cout);
  return hook_exit_code;
}
