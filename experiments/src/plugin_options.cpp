// `--plugin FILE` (repeatable) and `--allow-plugins` on every subcommand that
// reads strategies, and their loading before any subcommand runs: after the
// whole command line is parsed and before compare's and tune's callbacks
// (the top-level parse-complete callback runs first), so that the
// `plugins:` list is read and loaded before the file itself is validated.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli_hooks.hpp"
#include "lcform/experiments/plugins.hpp"

namespace lcform::experiments {

namespace {

struct CommandFile {
  const char* command;
  const char* file_option;  // the positional naming the file whose `plugins:` is read; "" for none
};

constexpr CommandFile kCommands[] = {{"run", "scenario"}, {"validate", "file"}, {"compare", "suite"},
                                     {"tune", "file"},    {"list", ""},         {"plot", ""},
                                     {"animate", ""}};

}  // namespace

void add_plugin_options(CLI::App& app) {
  auto request = std::make_shared<PluginRequest>();
  for (const CommandFile& c : kCommands) {
    CLI::App* cmd = app.get_subcommand(c.command);
    cmd->add_option("--plugin", request->plugins,
                    "Load the strategies of this plugin (a shared library, see docs/extending.md; repeatable)");
    cmd->add_flag("--allow-plugins", request->allow_file_plugins,
                  "Load the plugins the file lists under `plugins:` (loading a plugin runs its code)");
  }
  app.parse_complete_callback([&app, request] {
    for (const CommandFile& c : kCommands) {
      CLI::App* cmd = app.get_subcommand(c.command);
      if (!cmd->parsed()) continue;
      std::string file;
      if (*c.file_option != '\0') {
        const CLI::Option* option = cmd->get_option(c.file_option);
        if (option->count() > 0) file = option->as<std::string>();
      }
      // CLI11 prints nothing for a RuntimeError and exits with its code.
      if (load_requested_plugins(*request, file, std::cerr) != 0) throw CLI::RuntimeError(2);
    }
  });
}

}  // namespace lcform::experiments
