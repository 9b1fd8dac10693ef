// A comparison suite (`lcform compare SUITE.yaml`): the methods to compare,
// the scenario families they run on and how many seeds each family draws.
// The format is documented in README.md ("Comparison suites"); errors are
// reported as scenario errors are: file, key, kind and reason, all at once.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/core/scenario_io.hpp"

namespace lcform::experiments {

/// One method: a reference generator with its options, and optionally other
/// scenario keys (tracking gains, formation gains) as overrides.
struct MethodSpec {
  std::string name;                  // unique; a column value and a planner name in benchmark.log
  std::string description;
  std::string reference_type;        // registered reference generator
  /// The generator's options as given, in file order: (name, YAML text).
  std::vector<std::pair<std::string, std::string>> reference_options;
  std::string params;                // its `params:` file, resolved (empty: none); its keys lead `sets`
  std::vector<Override> sets;        // applied to each of its scenarios after the family's world
};

/// The family types. To add one: a value here, its entry (description,
/// knobs, defaults) in families.cpp's table, a case in generate_family, and
/// its world function in a families_*.cpp file of its own (README of the suites).
enum class FamilyType { single_obstacle, disc_field, corridor, u_trap, fixed, perturbed, map, stream, team_swap };

/// One scenario family: a generator of worlds from a seed, its knobs and how
/// many seeds it draws.
struct FamilySpec {
  std::string name;                  // unique; defaults to the type's name
  FamilyType type = FamilyType::single_obstacle;
  int seeds = 1;                     // episodes per method (fixed: one per file)
  std::map<std::string, double> knobs;  // every knob of the type, defaults filled in (file units)
  /// fixed: the scenario files, one episode each; perturbed: its base scenario
  /// (the suite's base unless the family names its own). Paths as resolved
  /// from the suite file's folder, and the files' texts.
  std::vector<std::string> scenario_files;
  std::vector<std::string> scenario_texts;
  std::string map_file;              // map: the occupancy map (`map:`, resolved from the suite file's folder)
};

struct Suite {
  std::string name = "suite";
  std::string description;
  std::string file;                  // where it was loaded from (for messages)
  std::uint64_t seed = 1;            // the suite seed: every episode's seed derives from it
  /// Reproducible mode: planners that can plan to an iteration budget do so
  /// (their `reproducible` option is set), so their paths repeat run to run.
  bool reproducible = true;
  int jobs = 0;                      // default worker count; 0: every core
  int plot_seeds = 3;                // seeds per family whose paths are saved and overlaid
  double path_every = 0.1;           // [s] spacing of the saved path samples
  std::string base_yaml;             // the base scenario as YAML text (file contents or the inline `base:`)
  std::string base_source;           // its file name, or "<suite>:base"
  std::vector<Override> sets;        // applied to every scenario before the family's world
  std::vector<MethodSpec> methods;
  std::vector<FamilySpec> families;
  /// Danger zone: a frame counts towards danger_time_share when any robot's
  /// footprint is closer than this to an obstacle or another robot [m].
  double safety_distance = kSafetyMargin;
  /// World validity: the formation's disc (formation radius at the start)
  /// inflated by this must be able to go from start to target [m].
  double world_clearance = 0.05;
  /// An impossible world is drawn again from the episode seed this many
  /// times at most before the episode is reported as world_invalid.
  int world_redraws = 20;
  /// Cell of the reachability grid [m]; 0: (formation radius + world_clearance) / 8.
  double world_cell = 0.0;
  /// Wall-clock limit of one episode's run loop [s]; 0: none. An episode
  /// past it ends as timeout, "wall-clock limit": a machine-dependent row,
  /// so a suite with any is not reproducible (the report says so).
  double episode_timeout = 0.0;
  /// r_r of the base scenario (with the suite's `set:`) at the start [m]: the
  /// built-in families' clear zones and gaps are multiples of it.
  double formation_radius = 0.0;
  /// The command-line changes the suite was loaded with (to name the command
  /// that reruns one episode).
  std::vector<Override> cli_overrides;
  std::vector<Override> cli_scenario_overrides;
  int cli_seeds = 0;
  /// The plugins loaded when the suite was read (absolute paths, load
  /// order): the rerun command loads them too (--plugin), since the suite's
  /// strategies may come from them. Not part of the suite's identity (its
  /// hash, suite.json): where a plugin file lies is no result; a merge takes
  /// them from the shards' shard.json.
  std::vector<std::string> cli_plugins;
};

/// What the command line changes in a suite before it is checked.
struct SuiteLoadOptions {
  std::vector<Override> overrides;           // --set: keys of the suite file
  std::vector<Override> scenario_overrides;  // --scenario-set: appended to the suite's `set:`
  int seeds = 0;                             // --seeds: > 0 sets every family's seed count
};

/// Reads and validates a suite: its own keys, then every method on every
/// family at the first seed is loaded as a scenario, so that bad options or
/// overrides are reported before anything runs. Throws ScenarioError listing
/// every problem (file, key, kind, reason).
Suite load_suite_file(const std::string& path, const StrategyRegistry& registry, const SuiteLoadOptions& options = {});
/// `base_dir`: the folder that a relative base_scenario is relative to.
Suite load_suite_text(const std::string& text, const std::string& file_name, const std::string& base_dir,
                      const StrategyRegistry& registry, const SuiteLoadOptions& options = {});

const char* to_string(FamilyType type);

}  // namespace lcform::experiments
