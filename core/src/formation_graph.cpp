// A team's formation graph: the `followers:` list, a preset's expansion and
// the graph check (formation_graph.hpp), for `formation:` and for a
// `formation_schedule` change's new graph.
#include "formation_graph.hpp"

#include <utility>

#include "strategy_reader.hpp"

namespace lcform::detail {

void read_follower_list(YamlReader& r, const YAML::Node& node, const std::string& key, const FormationRegistry& laws,
                        const RobotLookup& robot_index, std::vector<FollowerConfig>* out,
                        std::vector<std::string>* law_keys) {
  if (!r.check_sequence(node, key)) return;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node f = node[i];
    const std::string fkey = index_key(key, i);
    if (!r.check_map(f, fkey, {"robot", "leaders", "law"})) continue;
    FollowerConfig cfg;
    if (const YAML::Node n = f["robot"]) {
      if (const auto idx = robot_index(n, child_key(fkey, "robot"))) cfg.robot = *idx;
    } else {
      r.error(child_key(fkey, "robot"), ErrorKind::missing_key, "required: the follower's robot name", &f);
    }
    const YAML::Node leaders = f["leaders"];
    if (!leaders) {
      r.error(child_key(fkey, "leaders"), ErrorKind::missing_key, "required: the names of the robots it follows", &f);
    } else if (r.check_sequence(leaders, child_key(fkey, "leaders"))) {
      for (std::size_t j = 0; j < leaders.size(); ++j)
        if (const auto idx = robot_index(leaders[j], index_key(child_key(fkey, "leaders"), j))) cfg.leaders.push_back(*idx);
    }
    if (const auto law = read_strategy(r, f["law"], child_key(fkey, "law"), laws, "formation law")) {
      cfg.law = *law;
      const int arity = laws.find(law->type)->create(law->params)->num_leaders();
      if (leaders && leaders.IsSequence() && static_cast<int>(leaders.size()) != arity)
        r.error(child_key(fkey, "leaders"), ErrorKind::infeasible,
                 "law '" + law->type + "' needs " + std::to_string(arity) + " leader(s), got " +
                     std::to_string(leaders.size()),
                 &leaders);
    }
    out->push_back(cfg);
    law_keys->push_back(child_key(fkey, "law"));
  }
}

std::optional<PresetGraph> read_preset_graph(YamlReader& r, const YAML::Node& node, const std::string& key,
                                             const StrategyRegistry& registry, int first_robot, int num_robots,
                                             const std::string& team_text, std::vector<std::string> other_keys) {
  const YAML::Node preset_node = node["preset"];
  const auto name = r.text(preset_node, child_key(key, "preset"));
  if (!name) return std::nullopt;
  const auto it = registry.formation_presets.find(*name);
  if (it == registry.formation_presets.end()) {
    std::vector<std::string> names;
    std::string known;
    for (const auto& [n, p] : registry.formation_presets) {
      names.push_back(n);
      known += (known.empty() ? "" : ", ") + n;
    }
    std::string reason = "no formation preset named '" + *name + "'";
    if (const auto guess = closest_match(*name, names)) reason += " (did you mean '" + *guess + "'?)";
    r.error(child_key(key, "preset"), ErrorKind::unknown_strategy, reason + "; known: " + known, &preset_node);
    return std::nullopt;
  }
  const FormationPreset& preset = it->second;
  std::vector<std::string> allowed = std::move(other_keys);
  allowed.push_back("preset");
  for (const ParamInfo& p : preset.params) allowed.push_back(p.name);
  r.check_map(node, key, allowed);
  ParamValues values;
  for (const ParamInfo& p : preset.params) {
    const YAML::Node v = node[p.name];
    if (!v) {
      values[p.name] = p.default_value;
    } else if (const auto pv = r.param(v, child_key(key, p.name), p)) {
      values[p.name] = *pv;
    }
  }
  if (num_robots != preset.num_robots) {
    r.error(child_key(key, "preset"), ErrorKind::infeasible,
            "preset '" + *name + "' is for " + std::to_string(preset.num_robots) + " robots, " + team_text + " has " +
                std::to_string(num_robots),
            &node);
    return std::nullopt;
  }
  if (values.size() != preset.params.size()) return std::nullopt;  // a value was refused: already reported
  // The preset names robots by position (robot 1 leads): shift its indices to the team's.
  PresetGraph out;
  out.preset = &preset;
  out.values = values;
  out.followers = preset.expand(values, registry.formations);
  for (FollowerConfig& f : out.followers) {
    f.robot += first_robot;
    for (int& l : f.leaders) l += first_robot;
  }
  return out;
}

namespace {

/// The strongly connected component of every robot in [first, end) of the
/// graph "robot follows each of edges[robot]" (component ids are robot
/// indices of a member; robots outside the range: -1). Kosaraju's two passes,
/// each depth-first with an explicit stack (chains of 10^5 robots).
std::vector<int> strongly_connected_components(const std::vector<std::vector<int>>& edges, int first, int end) {
  const std::size_t n = edges.size();
  std::vector<std::vector<int>> reverse(n);
  for (int robot = first; robot < end; ++robot)
    for (int to : edges[static_cast<std::size_t>(robot)])
      if (to >= first && to < end) reverse[static_cast<std::size_t>(to)].push_back(robot);
  std::vector<char> seen(n, 0);
  std::vector<int> order;  // by finishing time
  for (int start = first; start < end; ++start) {
    if (seen[static_cast<std::size_t>(start)]) continue;
    std::vector<std::pair<int, std::size_t>> stack{{start, 0}};
    seen[static_cast<std::size_t>(start)] = 1;
    while (!stack.empty()) {
      auto& [robot, next] = stack.back();
      const std::vector<int>& out = edges[static_cast<std::size_t>(robot)];
      if (next < out.size()) {
        const int to = out[next++];
        if (to >= first && to < end && !seen[static_cast<std::size_t>(to)]) {
          seen[static_cast<std::size_t>(to)] = 1;
          stack.push_back({to, 0});
        }
      } else {
        order.push_back(robot);
        stack.pop_back();
      }
    }
  }
  std::vector<int> component(n, -1);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    if (component[static_cast<std::size_t>(*it)] >= 0) continue;
    std::vector<int> stack{*it};
    component[static_cast<std::size_t>(*it)] = *it;
    while (!stack.empty()) {
      const int robot = stack.back();
      stack.pop_back();
      for (int from : reverse[static_cast<std::size_t>(robot)])
        if (component[static_cast<std::size_t>(from)] < 0) {
          component[static_cast<std::size_t>(from)] = *it;
          stack.push_back(from);
        }
    }
  }
  return component;
}

}  // namespace

/// A team's formation graph: exactly one entry per follower robot of the
/// team, each leader before its follower in the team's robots (so no
/// cycles), except for laws that need only their neighbours' poses, which may
/// form cycles among themselves (FormationSpecs).
bool check_formation_graph(YamlReader& r, const FormationRegistry& laws, const std::vector<FollowerConfig>& followers,
                           int first, int end, const std::vector<std::string>& names, const GraphKeys& keys,
                           std::vector<int>* entry_of) {
  const int n = static_cast<int>(names.size());
  entry_of->assign(static_cast<std::size_t>(n), -1);
  const std::string& robots_key = keys.robots;
  auto name = [&](int robot) { return "'" + names[static_cast<std::size_t>(robot)] + "'"; };
  const std::size_t errors_before = r.issues().size();
  for (std::size_t i = 0; i < followers.size(); ++i) {
    const FollowerConfig& f = followers[i];
    const std::string& key = keys.entry[i];
    if (f.robot < 0) continue;
    if (f.robot == first) {
      r.error(key + ".robot", ErrorKind::infeasible, robots_key + "[0] is the leader and follows no one");
      continue;
    }
    if ((*entry_of)[static_cast<std::size_t>(f.robot)] >= 0) {
      r.error(key + ".robot", ErrorKind::infeasible, "robot " + name(f.robot) + " has two entries");
      continue;
    }
    (*entry_of)[static_cast<std::size_t>(f.robot)] = static_cast<int>(i);
  }
  // The leaders of each robot (its first entry), to name a cycle by its robots.
  std::vector<std::vector<int>> leaders_of(static_cast<std::size_t>(n));
  for (int robot = first + 1; robot < end; ++robot)
    if (const int e = (*entry_of)[static_cast<std::size_t>(robot)]; e >= 0)
      leaders_of[static_cast<std::size_t>(robot)] = followers[static_cast<std::size_t>(e)].leaders;
  // A path from `from` along "follows" to `to`, appended to `trail`:
  // depth-first with an explicit stack (a chain of 10^5 robots would
  // overflow the call stack by recursion).
  auto path = [&](int from, int to, std::vector<int>& trail) {
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    std::vector<std::pair<int, std::size_t>> stack{{from, 0}};  // robot, its next leader to try
    seen[static_cast<std::size_t>(from)] = 1;
    while (!stack.empty()) {
      const int robot = stack.back().first;
      if (robot == to) {
        for (const auto& entry : stack) trail.push_back(entry.first);
        return true;
      }
      const std::vector<int>& leaders = leaders_of[static_cast<std::size_t>(robot)];
      const std::size_t next = stack.back().second++;
      if (next >= leaders.size()) {
        stack.pop_back();
        continue;
      }
      const int leader = leaders[next];
      if (leader >= 0 && leader < n && !seen[static_cast<std::size_t>(leader)]) {
        seen[static_cast<std::size_t>(leader)] = 1;
        stack.push_back({leader, 0});
      }
    }
    return false;
  };
  // Laws that need only their neighbours' poses (FormationSpecs) may name
  // robots after them and form cycles among themselves; a law that needs its
  // leaders' commands of the same step may be part of no cycle.
  std::vector<char> poses_only(followers.size(), 0);
  const std::string* poses_only_law = nullptr;  // the first such law of the graph, named as the example
  for (std::size_t i = 0; i < followers.size(); ++i)
    if (const auto* entry = laws.find(followers[i].law.type))
      if ((poses_only[i] = !entry->create(followers[i].law.params)->specs().needs_leader_commands) && !poses_only_law)
        poses_only_law = &followers[i].law.type;
  const std::string only_poses_note =
      poses_only_law ? " (only laws that need their neighbours' poses alone, such as `" + *poses_only_law + "`, may form cycles)"
                     : "";
  auto cycle_text = [&](const std::vector<int>& trail) {
    std::string cycle;
    for (std::size_t c = 0; c + 1 < trail.size(); ++c)
      cycle += name(trail[c]) + " follows " + name(trail[c + 1]) + (c + 2 < trail.size() ? ", " : "");
    return cycle;
  };
  int searched = 0;  // each search is O(n): the cycle is named for the first few entries only
  for (std::size_t i = 0; i < followers.size(); ++i) {
    const FollowerConfig& f = followers[i];
    if (f.robot <= first) continue;
    for (int leader : f.leaders) {
      if (leader < f.robot) continue;
      if (poses_only[i] && leader != f.robot) continue;  // checked below, with the cycles through other laws
      const std::string key = keys.entry[i] + ".leaders";
      std::vector<int> trail{f.robot};
      if (leader == f.robot) {
        r.error(key, ErrorKind::infeasible,
                 "robot " + name(f.robot) + " follows itself: a loop in the formation graph (a follower's leaders are other robots, before it in `" + robots_key + "`)");
      } else if (++searched <= 20 && path(leader, f.robot, trail)) {
        r.error(key, ErrorKind::infeasible,
                 "the formation graph has a cycle: " + cycle_text(trail) + "; every follower's leaders must come before it in `" + robots_key + "`" +
                     (poses_only_law ? ": the law of robot " + name(f.robot) + " ('" + f.law.type +
                                           "') needs its leaders' commands of the same step" + only_poses_note
                                     : std::string()));
      } else {
        r.error(key, ErrorKind::infeasible,
                 "leader " + name(leader) + " does not come before its follower " + name(f.robot) +
                     " in `" + robots_key + "` (the graph must be ordered, without cycles)");
      }
    }
  }
  if (poses_only_law && r.issues().size() == errors_before) {
    // A law that needs commands, whose leaders all come before it, can still
    // be on a cycle through laws that need poses only: one in a strongly
    // connected component of more than one robot (Kosaraju, iterative).
    const std::vector<int> component = strongly_connected_components(leaders_of, first, end);
    std::vector<int> size(static_cast<std::size_t>(n), 0);
    for (int robot = first; robot < end; ++robot) ++size[static_cast<std::size_t>(component[static_cast<std::size_t>(robot)])];
    int named = 0;
    for (std::size_t i = 0; i < followers.size() && named < 20; ++i) {
      const FollowerConfig& f = followers[i];
      if (poses_only[i] || f.robot <= first) continue;
      const int c = component[static_cast<std::size_t>(f.robot)];
      if (size[static_cast<std::size_t>(c)] < 2) continue;
      for (int leader : f.leaders) {
        if (leader < first || leader >= end || component[static_cast<std::size_t>(leader)] != c) continue;
        std::vector<int> trail{f.robot};
        path(leader, f.robot, trail);
        ++named;
        r.error(keys.entry[i] + ".leaders", ErrorKind::infeasible,
                 "the formation graph has a cycle: " + cycle_text(trail) + "; the law of robot " + name(f.robot) + " ('" +
                     f.law.type + "') needs its leaders' commands of the same step, so it may be part of no cycle" +
                     only_poses_note);
        break;
      }
    }
  }
  for (int i = first + 1; i < end; ++i) {
    if ((*entry_of)[static_cast<std::size_t>(i)] < 0)
      r.error(keys.missing, ErrorKind::missing_key, "robot " + name(i) + " has no formation law");
  }
  return r.issues().size() == errors_before;
}


}  // namespace lcform::detail
