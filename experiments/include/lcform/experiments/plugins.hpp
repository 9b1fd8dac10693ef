// Plugins: shared libraries that add strategies to the program's registry
// (strategies()). The contract a plugin meets is lcform/core/plugin.hpp; how
// to build one is docs/extending.md, "Plugins".
//
// How lcform::experiments and plugins interact: strategies() is the one
// registry every command reads -- run, validate, list, the suite loader and
// every worker thread of run_suite, the tuner's problem builder. load_plugin()
// adds a plugin's strategies to it, so a plugin loaded before a file is read
// serves every later use, compare's workers included (they read the same
// registry and never write it). Loading writes the registry: load every
// plugin first, before any file is read and before any thread starts (the
// `lcform` program does it right after parsing its command line). A loaded
// plugin stays loaded until the process ends (its code is behind every
// strategy it registered). A program of one's own built on lcform::experiments
// does the same: load_plugin(path) for each plugin, then use strategies().
#pragma once

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/core/scenario.hpp"

namespace lcform::experiments {

/// A plugin that could not be loaded: the message names the file and the
/// reason (missing, not loadable, not an lcform plugin, ABI tag mismatch,
/// a strategy name already taken, its registration threw).
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LoadedPlugin {
  std::string path;                    // absolute, symbolic links resolved
  std::optional<std::string> version;  // what its lcform_plugin_version() says; absent if it has none
  std::string file_hash;               // FNV-1a 64 of the file's bytes, 16 hex digits
  std::vector<std::string> strategies; // what it registered, e.g. "reference generator 'tangent_bug'"
};

/// Loads the plugin at `path` and adds its strategies to strategies(), each
/// marked with its origin (the plugin's path). All or nothing: a plugin with
/// any problem adds nothing. Loading a file that is already loaded does
/// nothing. Throws PluginError. Not to be called while another thread reads
/// strategies().
const LoadedPlugin& load_plugin(const std::string& path);

/// Every plugin loaded so far, in load order.
const std::vector<LoadedPlugin>& loaded_plugins();

/// [{path, version, file_hash}, ...] of the loaded plugins, for provenance.
nlohmann::json plugins_json();

/// The plugins (their paths, the entries' origin) that registered a strategy
/// `scenario` names in `registry`: its reference, tracking controller,
/// formation laws and fault models.
std::vector<std::string> plugins_used_by(const Scenario& scenario, const StrategyRegistry& registry);

/// A top-level `plugins:` list of plugins_used_by (absolute paths) as YAML
/// text, for scenario.resolved.yaml, so that the resolved file names what it
/// needs; empty when the scenario uses built-in strategies only.
std::string resolved_plugins_yaml(const Scenario& scenario, const StrategyRegistry& registry);

/// One entry of a file's `plugins:` list.
struct DeclaredPlugin {
  std::string path;      // as written, resolved against the file's folder
  std::string location;  // "FILE:LINE:COLUMN: key 'plugins[i]'", for messages
};

/// The top-level `plugins:` list of a scenario, suite or tuning file: the
/// plugins the file's strategies come from, paths relative to the file. Read
/// on its own, before the file is loaded and validated (the file names
/// strategies only a plugin provides). A list that is not a list of paths
/// throws ScenarioError (file, line, key, reason); a file that cannot be read
/// or parsed gives none (its loader then reports what is wrong with it).
std::vector<DeclaredPlugin> declared_plugins(const std::string& file);

/// What a command line asks for.
struct PluginRequest {
  std::vector<std::string> plugins;  // --plugin FILE (repeatable), relative to the working folder
  bool allow_file_plugins = false;   // --allow-plugins: load what the file lists
};

/// Loads what a command asks for: the --plugin files, then the plugins its
/// `file` lists (if `file` is not empty). A listed plugin is loaded only
/// when the command line allows it, by --allow-plugins or by naming the
/// same file with --plugin, since loading a library runs its code. Checks
/// every request first and loads nothing if one is refused. Prints every
/// problem to `err` ("error: ...") and returns 2; returns 0 when all loaded.
int load_requested_plugins(const PluginRequest& request, const std::string& file, std::ostream& err);

}  // namespace lcform::experiments
