// Subcommands defined in their own folders or files (src/compare, src/tune, animate_command.cpp): each adds
// itself to the program and sets *exit_code when it runs.
#pragma once

namespace CLI {
class App;
}

namespace lcform::experiments {

void add_compare_command(CLI::App& app, int* exit_code);
void add_merge_command(CLI::App& app, int* exit_code);
void add_tune_command(CLI::App& app, int* exit_code);
void add_animate_command(CLI::App& app, int* exit_code);
/// --plugin and --allow-plugins on run, validate, compare, tune, list, plot and animate,
/// loaded before any of them runs (plugin_options.cpp). Call after adding them.
void add_plugin_options(CLI::App& app);

}  // namespace lcform::experiments
