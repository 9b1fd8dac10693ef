// `lcform compare SUITE.yaml`: comparison experiments (issue 3; being built).
#include <CLI/CLI.hpp>
#include <iostream>

#include "../cli_hooks.hpp"

namespace lcform::experiments {

void add_compare_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("compare", "Compare methods over seeded scenario families (not available yet)");
  cmd->callback([exit_code] {
    std::cerr << "error: lcform compare is not available in this build yet\n";
    *exit_code = 1;
  });
}

}  // namespace lcform::experiments
