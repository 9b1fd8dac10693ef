// A team's formation graph as a file gives it: a `followers:` list or a
// formation preset, and the graph check (every follower once, leaders of its
// team, no robot follows itself, the team's leader follows no one, no cycle
// except among laws that need only their neighbours' poses). One
// implementation for `formation:` (the scenario loader) and for a
// `formation_schedule` change that gives a new graph (formation_schedule_reader.cpp).
// Private to lcform_core.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/yaml_reader.hpp"

namespace lcform::detail {

/// The index of the robot named by `node` (at `key`) among the team's
/// robots; records an error (naming the key) and gives nothing if none is.
using RobotLookup = std::function<std::optional<int>(const YAML::Node& node, const std::string& key)>;

/// Reads a `followers:` list at `key`: each entry's `robot`, `leaders` (names,
/// resolved by `robot_index`) and `law` (a formation law of `laws` with its
/// options), with the law's number of leaders checked. Appends one entry per
/// item to `out` (robot -1 where its name is wrong) and its law's key to `law_keys`.
void read_follower_list(YamlReader& r, const YAML::Node& node, const std::string& key, const FormationRegistry& laws,
                        const RobotLookup& robot_index, std::vector<FollowerConfig>* out,
                        std::vector<std::string>* law_keys);

/// A formation preset as read: which one, its values (defaults filled) and
/// the followers it expands into, with the team's robot indices.
struct PresetGraph {
  const FormationPreset* preset = nullptr;
  ParamValues values;
  std::vector<FollowerConfig> followers;
};

/// Reads `preset:` of the map `node` (at `key`) with the preset's own keys
/// beside it (the map may also hold `other_keys`) and expands it, by the
/// preset's one expander, for the team of `num_robots` robots from
/// `first_robot` (`team_text` names it in a message: "the scenario", "team 'x'").
std::optional<PresetGraph> read_preset_graph(YamlReader& r, const YAML::Node& node, const std::string& key,
                                             const StrategyRegistry& registry, int first_robot, int num_robots,
                                             const std::string& team_text, std::vector<std::string> other_keys);

/// Where a graph's entries are written, for the messages.
struct GraphKeys {
  std::vector<std::string> entry;  // per entry of the graph: its key (`formation.followers[2]`)
  std::string missing;             // where a follower without an entry is reported
  std::string robots;              // the team's robot list: `robots` or `teams[k].robots`
};

/// The graph check of a team's robots [first, end) whose followers are
/// `followers` (`names`: every robot's name). Records every problem; fills
/// `entry_of` (robot -> index into `followers`, -1 for none); false if the
/// graph is broken.
bool check_formation_graph(YamlReader& r, const FormationRegistry& laws, const std::vector<FollowerConfig>& followers,
                           int first, int end, const std::vector<std::string>& names, const GraphKeys& keys,
                           std::vector<int>* entry_of);

}  // namespace lcform::detail
