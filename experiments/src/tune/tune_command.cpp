// `lcform tune TUNE.yaml`: gain tuning over simulated runs (issue 4; being built).
#include <CLI/CLI.hpp>
#include <iostream>

#include "../cli_hooks.hpp"

namespace lcform::experiments {

void add_tune_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("tune", "Tune gains over simulated runs (not available yet)");
  cmd->callback([exit_code] {
    std::cerr << "error: lcform tune is not available in this build yet\n";
    *exit_code = 1;
  });
}

}  // namespace lcform::experiments
