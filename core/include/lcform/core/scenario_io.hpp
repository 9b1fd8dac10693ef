// Loading scenarios from YAML, with `--set` overrides, and writing them back
// fully resolved. The format is documented in README.md ("Scenario format").
//
// `--set` path syntax, shared by every command that takes it: keys joined by
// dots, list elements by [index] or by [name] (the item whose `name:` or, for
// formation followers, `robot:` is that name), the value read as YAML:
//   simulation.dt=0.005   robots[2].pose=[0,0,1.57]   leader.tracking.k1=3
//   formation.followers[r3].law.k_l=2.5   robots[r2].radius=0.06
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/scenario_error.hpp"

namespace YAML {
class Node;
}

namespace lcform {

/// One `--set key.path=value` override.
struct Override {
  Override() = default;
  Override(std::string path_, std::string value_, std::string source_ = {})
      : path(std::move(path_)), value(std::move(value_)), source(std::move(source_)) {}
  std::string path;   // e.g. robots[2].pose, or by name: formation.followers[r3].law.k_l
  std::string value;  // YAML text, e.g. [0,0,1.57]
  std::string source; // where it came from, for messages: empty for --set, else the --params file
};

/// Parses "key.path=value"; throws ScenarioError (file "--set") when malformed.
Override parse_override(const std::string& text);

/// The overrides of a parameter file (`--params FILE`, a suite method's
/// `params:`): a map of key paths to values, as `lcform tune` writes tuned.yaml.
/// Applied before `--set`. Throws ScenarioError naming the file and the key.
std::vector<Override> load_params_file(const std::string& path);

/// Applies overrides to a parsed YAML tree. Missing map keys are created (the
/// loader then rejects the ones the format does not know); a list index past
/// the end is an error. Throws ScenarioError naming `file`.
void apply_overrides(YAML::Node& root, const std::vector<Override>& overrides, const std::string& file);

struct LoadOptions {
  std::vector<Override> overrides;
  std::optional<std::uint64_t> seed;  // --seed: wins over the file's seed
  /// false: skip the reference generator's own set-up check (the limit
  /// cycle's target-inside-r_v), keeping every method-independent check;
  /// lcform compare judges a world this way.
  bool check_reference = true;
  /// A run whose estimated memory or CSV output exceeds this is refused
  /// (run_size.hpp; `lcform run --max-output`) [bytes].
  double max_output_bytes = 4e9;
  /// If set, receives what the loader accepts but warns about (e.g. an r_v
  /// that leaves less than the formation's radius beside an obstacle).
  std::vector<ScenarioIssue>* warnings = nullptr;
};

/// The caps on a scenario (README "Caps"): more is refused when loading.
inline constexpr std::size_t kMaxRobots = 100000;
inline constexpr std::size_t kMaxObstacles = 1000000;
/// |x|, |y| of every position and every length in a file [m].
inline constexpr double kMaxCoordinate = 1e6;

/// Reads, overrides, validates and resolves a scenario. Throws ScenarioError
/// listing every problem found (file, key, kind, reason).
Scenario load_scenario_file(const std::string& path, const StrategyRegistry& registry,
                            const LoadOptions& options = {});
Scenario load_scenario_text(const std::string& text, const std::string& file_name,
                            const StrategyRegistry& registry, const LoadOptions& options = {});

/// The resolved scenario as YAML (every default filled in, angles in radians,
/// 17 significant digits): loading it gives the same Scenario.
std::string write_scenario_yaml(const Scenario& scenario);

/// 64-bit FNV-1a hash of a text, printed as 16 hex digits (provenance).
std::string fnv1a_hex(const std::string& text);

}  // namespace lcform
