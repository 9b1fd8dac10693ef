// Loading plugins into the program's registry (plugins.hpp). The ABI tag is
// checked before the entry point is called; the entry point fills an empty
// registry, which joins the program's only if none of its names is taken.
#include "lcform/experiments/plugins.hpp"

#include <dlfcn.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <ostream>
#include <sstream>

#include "lcform/core/plugin.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/yaml_reader.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/experiments/version.hpp"
#include "strategies_internal.hpp"

namespace lcform::experiments {

namespace fs = std::filesystem;

// Every kind of strategy must be merged below: a new member of
// StrategyRegistry changes its size and stops the build here until it is.
static_assert(sizeof(StrategyRegistry) == sizeof(ReferenceRegistry) + sizeof(TrackerRegistry) + sizeof(FormationRegistry) +
                                              sizeof(FaultRegistry) + sizeof(SafetyFilterRegistry) +
                                              sizeof(std::map<std::string, FormationPreset>) + sizeof(std::string),
              "a new kind of strategy in StrategyRegistry: add it to merge_plugin() and plugins_used_by()");

namespace {

std::mutex& load_mutex() {
  static std::mutex m;
  return m;
}

std::vector<LoadedPlugin>& plugin_list() {
  static std::vector<LoadedPlugin> list;
  return list;
}

constexpr const char* kBuiltIn = "built-in";  // the origin of a strategy lcform registers itself (registry.hpp)

std::string origin_text(const std::string& origin) { return origin == kBuiltIn ? "built in" : "from plugin " + origin; }

/// Each name `from` registers that `into` already has: "KIND 'NAME' (built in)".
template <class Map>
void find_clashes(const Map& into, const Map& from, const char* kind, std::vector<std::string>* clashes) {
  for (const auto& [name, entry] : from) {
    const auto it = into.find(name);
    if (it != into.end()) clashes->push_back(std::string(kind) + " '" + name + "' (" + origin_text(it->second.origin) + ")");
  }
}

template <class Interface, class JetInterface>
void move_entries(Registry<Interface, JetInterface>& into, const Registry<Interface, JetInterface>& from,
                  const char* kind, const std::string& origin, std::vector<std::string>* names) {
  for (const auto& [name, registered] : from.entries()) {
    auto entry = registered;
    entry.origin = origin;
    names->push_back(std::string(kind) + " '" + name + "'");
    into.add(std::move(entry));
  }
}

void move_entries(std::map<std::string, FormationPreset>& into, const std::map<std::string, FormationPreset>& from,
                  const char* kind, const std::string& origin, std::vector<std::string>* names) {
  for (const auto& [name, registered] : from) {
    FormationPreset preset = registered;
    preset.origin = origin;
    names->push_back(std::string(kind) + " '" + name + "'");
    into[name] = std::move(preset);
  }
}

/// Adds every strategy of `from` to `into` marked with `origin`, or none if
/// a name is taken (PluginError listing each).
std::vector<std::string> merge_plugin(StrategyRegistry& into, const StrategyRegistry& from, const std::string& origin) {
  std::vector<std::string> clashes;
  find_clashes(into.references.entries(), from.references.entries(), "reference generator", &clashes);
  find_clashes(into.trackers.entries(), from.trackers.entries(), "tracking controller", &clashes);
  find_clashes(into.formations.entries(), from.formations.entries(), "formation law", &clashes);
  find_clashes(into.faults.entries(), from.faults.entries(), "fault model", &clashes);
  find_clashes(into.filters.entries(), from.filters.entries(), "safety filter", &clashes);
  find_clashes(into.formation_presets, from.formation_presets, "formation preset", &clashes);
  // The dropout fallback is one law for the whole program: a plugin may name
  // one only where lcform has none.
  if (!from.dropout_fallback.empty() && !into.dropout_fallback.empty() && from.dropout_fallback != into.dropout_fallback)
    clashes.push_back("the dropout fallback (already '" + into.dropout_fallback + "', the plugin names '" +
                      from.dropout_fallback + "')");
  if (!clashes.empty()) {
    std::string text;
    for (const std::string& c : clashes) text += (text.empty() ? "" : ", ") + c;
    throw PluginError(origin + ": it registers a name that is taken: " + text +
                      "; rename its strategies (nothing of it was loaded)");
  }
  std::vector<std::string> names;
  move_entries(into.references, from.references, "reference generator", origin, &names);
  move_entries(into.trackers, from.trackers, "tracking controller", origin, &names);
  move_entries(into.formations, from.formations, "formation law", origin, &names);
  move_entries(into.faults, from.faults, "fault model", origin, &names);
  move_entries(into.filters, from.filters, "safety filter", origin, &names);
  move_entries(into.formation_presets, from.formation_presets, "formation preset", origin, &names);
  if (into.dropout_fallback.empty() && !from.dropout_fallback.empty()) into.dropout_fallback = from.dropout_fallback;
  return names;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) throw PluginError(path.string() + ": cannot read the file");
  return bytes.str();
}

std::string dl_error() {
  const char* e = dlerror();
  return e != nullptr ? e : "unknown reason";
}

}  // namespace

const LoadedPlugin& load_plugin(const std::string& path_text) {
  const std::lock_guard<std::mutex> lock(load_mutex());
  std::error_code ec;
  const fs::path given(path_text);
  if (!fs::exists(given, ec)) throw PluginError(path_text + ": no such plugin file");
  if (!fs::is_regular_file(given, ec)) throw PluginError(path_text + ": not a file (a plugin is a shared library)");
  const std::string path = fs::canonical(given, ec).string();
  for (const LoadedPlugin& p : plugin_list())
    if (p.path == path) return p;

  LoadedPlugin plugin;
  plugin.path = path;
  plugin.file_hash = fnv1a_hex(read_bytes(path));
  // RTLD_NOW: an unresolved symbol is an error now, not in the middle of a
  // run. The library is never closed: the strategies it registers run its code.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) throw PluginError(path_text + ": cannot load it as a shared library: " + dl_error());
  dlerror();
  const auto tag_function = reinterpret_cast<PluginTextFunction>(dlsym(handle, kPluginAbiTagFunction));
  if (tag_function == nullptr)
    throw PluginError(path_text + ": not an lcform plugin: it exports no " + std::string(kPluginAbiTagFunction) +
                      "() (declare the plugin with LCFORM_PLUGIN, lcform/core/plugin.hpp)");
  const char* tag = tag_function();
  const std::string plugin_tag = tag != nullptr ? tag : "";
  if (plugin_tag != abi_tag())
    throw PluginError(path_text + ": ABI tag mismatch: the plugin was built for '" + plugin_tag + "', this lcform is '" +
                      abi_tag() + "'; rebuild the plugin against this lcform");
  const auto entry = reinterpret_cast<PluginEntryPoint>(dlsym(handle, kPluginEntryPoint));
  if (entry == nullptr)
    throw PluginError(path_text + ": not an lcform plugin: it exports no entry point " + std::string(kPluginEntryPoint) +
                      "(lcform::StrategyRegistry&) (declare it with LCFORM_PLUGIN, lcform/core/plugin.hpp)");
  if (const auto version_function = reinterpret_cast<PluginTextFunction>(dlsym(handle, kPluginVersionFunction)))
    if (const char* v = version_function()) plugin.version = v;

  StrategyRegistry own;
  try {
    entry(own);
  } catch (const std::exception& e) {
    throw PluginError(path_text + ": its registration failed: " + e.what());
  } catch (...) {
    throw PluginError(path_text + ": its registration failed (a non-standard exception)");
  }
  plugin.strategies = merge_plugin(detail::mutable_strategies(), own, path);
  plugin_list().push_back(std::move(plugin));
  return plugin_list().back();
}

const std::vector<LoadedPlugin>& loaded_plugins() { return plugin_list(); }

nlohmann::json plugins_json() {
  nlohmann::json list = nlohmann::json::array();
  for (const LoadedPlugin& p : loaded_plugins()) {
    nlohmann::json j;
    j["path"] = p.path;
    j["version"] = p.version ? nlohmann::json(*p.version) : nlohmann::json();
    j["file_hash"] = p.file_hash;
    list.push_back(j);
  }
  return list;
}

std::vector<std::string> plugins_used_by(const Scenario& scenario, const StrategyRegistry& registry) {
  std::vector<std::string> used;
  auto note = [&used](const auto* entry) {
    // A strategy registered from Python (origin "python:MODULE.CLASS") comes from no file to load.
    if (entry == nullptr || entry->origin == kBuiltIn || entry->origin.rfind("python:", 0) == 0) return;
    for (const std::string& u : used)
      if (u == entry->origin) return;
    used.push_back(entry->origin);
  };
  for (const TeamConfig& team : scenario.teams) {
    note(registry.references.find(team.reference.type));
    note(registry.trackers.find(team.tracking.type));
    for (const FollowerConfig& f : team.followers) note(registry.formations.find(f.law.type));
  }
  for (const StrategyConfig& f : scenario.faults) note(registry.faults.find(f.type));
  for (const RobotSpec& r : scenario.robots)
    if (!r.safety_filter.type.empty()) note(registry.filters.find(r.safety_filter.type));
  return used;
}

std::string resolved_plugins_yaml(const Scenario& scenario, const StrategyRegistry& registry) {
  const std::vector<std::string> used = plugins_used_by(scenario, registry);
  if (used.empty()) return "";
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "plugins" << YAML::Value << YAML::BeginSeq;
  for (const std::string& p : used) out << YAML::DoubleQuoted << p;
  out << YAML::EndSeq << YAML::EndMap;
  return std::string("# The plugins whose strategies this scenario names (absolute paths):\n") + out.c_str() + "\n";
}

std::vector<DeclaredPlugin> declared_plugins(const std::string& file) {
  YAML::Node root;
  try {
    // The one reader's checks: a FIFO, a device or a huge file is never read
    // (nor waited on) here; the file's loader then reports it.
    root = parse_yaml(read_input_file(file), file);
  } catch (const ScenarioError&) {
    return {};  // unreadable or malformed: the file's loader says so
  } catch (const YAML::Exception&) {
    return {};
  }
  if (!root.IsMap() || !root["plugins"] || root["plugins"].IsNull()) return {};
  const YAML::Node list = root["plugins"];
  auto issue = [&file](const std::string& key, const std::string& reason, const YAML::Node& at) {
    return ScenarioIssue{file, key, ErrorKind::wrong_type, reason, at.Mark().line + 1, at.Mark().column + 1};
  };
  if (!list.IsSequence())
    throw ScenarioError({issue("plugins", "expected a list of plugin files (shared libraries, paths relative to this file)", list)});
  const fs::path folder = fs::path(file).parent_path();
  std::vector<DeclaredPlugin> out;
  std::vector<ScenarioIssue> issues;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = "plugins[" + std::to_string(i) + "]";
    const YAML::Node item = list[i];
    if (!item.IsScalar() || item.Scalar().empty()) {
      issues.push_back(issue(key, "expected the path of a plugin file", item));
      continue;
    }
    const fs::path written(item.Scalar());
    DeclaredPlugin d;
    d.path = (written.is_absolute() ? written : folder / written).lexically_normal().string();
    d.location = file + ":" + std::to_string(item.Mark().line + 1) + ":" + std::to_string(item.Mark().column + 1) +
                 ": key '" + key + "'";
    out.push_back(std::move(d));
  }
  if (!issues.empty()) throw ScenarioError(issues);
  return out;
}

namespace {

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

}  // namespace

int load_requested_plugins(const PluginRequest& request, const std::string& file, std::ostream& err) {
  std::vector<std::string> problems;
  std::vector<std::string> to_load;
  for (const std::string& p : request.plugins) {
    std::error_code ec;
    if (!fs::exists(p, ec)) problems.push_back("--plugin " + p + ": no such plugin file");
    else to_load.push_back(p);
  }
  std::vector<DeclaredPlugin> declared;
  if (!file.empty()) {
    try {
      declared = declared_plugins(file);
    } catch (const ScenarioError& e) {
      for (const ScenarioIssue& i : e.issues()) problems.push_back(i.message());
    }
  }
  for (const DeclaredPlugin& d : declared) {
    std::error_code ec;
    if (!fs::exists(d.path, ec)) {
      // A file written on another machine names its plugin where it was
      // built there; a --plugin of the same file name is that plugin here.
      bool stands_in = false;
      for (const std::string& p : request.plugins)
        stands_in = stands_in || fs::path(p).filename() == fs::path(d.path).filename();
      if (!stands_in)
        problems.push_back(d.location + ": no such plugin file: " + d.path + " (--plugin FILE loads a build of it from elsewhere)");
      continue;
    }
    bool named = false;
    for (const std::string& p : request.plugins) named = named || same_file(p, d.path);
    if (named) continue;  // loaded with the --plugin files
    if (!request.allow_file_plugins) {
      problems.push_back(d.location + ": the file needs plugin " + d.path +
                         ", which is not loaded: loading a plugin runs its code, so the command line must allow "
                         "it (--allow-plugins, or --plugin " + d.path + ")");
      continue;
    }
    to_load.push_back(d.path);
  }
  if (problems.empty()) {
    for (const std::string& p : to_load) {
      try {
        load_plugin(p);
      } catch (const PluginError& e) {
        problems.push_back(e.what());
        break;  // later plugins may depend on this one's names; stop at the first
      }
    }
  }
  for (const std::string& p : problems) err << "error: " << p << "\n";
  return problems.empty() ? 0 : 2;
}

}  // namespace lcform::experiments
