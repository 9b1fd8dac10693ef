// `formation_schedule:` of a team: the triggers, the new set-points or graph
// of each change, and the static checks of docs/equations.md section 17.
#include "formation_schedule_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <variant>

#include "formation_graph.hpp"
#include "scenario_checks.hpp"
#include "strategy_reader.hpp"

namespace lcform::detail {

namespace {

const std::vector<std::string> kChangeKeys = {"at",          "on",          "robot",           "look_ahead",
                                              "margin",      "width",       "setpoints",       "followers",
                                              "preset",      "l_rate_max",  "l_accel_max",     "psi_rate_max_deg",
                                              "psi_accel_max_deg"};
const std::vector<std::string> kTriggers = {"dropout", "cycle_enter", "cycle_leave", "narrow", "clear"};
constexpr std::size_t kMaxChanges = 1000;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// The options of a law that carry a set-point role, in table order (a
/// distance or bearing option is one set-point, a displacement list two per
/// point: law_setpoints).
std::vector<const ParamInfo*> setpoint_options(const std::vector<ParamInfo>& params) {
  std::vector<const ParamInfo*> out;
  for (const ParamInfo& p : params)
    if ((p.roles & (kRoleDistanceSetpoint | kRoleBearingSetpoint | kRoleDisplacementSetpoint)) != 0) out.push_back(&p);
  return out;
}

/// The law's singular margin (kRoleSingularMargin) as this follower's law
/// sets it (the user's value or the declared default); 0 if it declares none.
double singular_margin(const FollowerConfig& f, const StrategyRegistry& registry) {
  const auto* entry = registry.formations.find(f.law.type);
  if (entry == nullptr) return 0.0;
  for (const ParamInfo& p : entry->params) {
    if ((p.roles & kRoleSingularMargin) == 0) continue;
    const auto it = f.law.params.find(p.name);
    if (it != f.law.params.end() && std::holds_alternative<double>(it->second)) return std::get<double>(it->second);
  }
  return 0.0;
}

/// The name of the law's k-th set-point option (setpoint_options), or `fallback`.
std::string setpoint_name(const FollowerConfig& f, const StrategyRegistry& registry, std::size_t k, const char* fallback) {
  const auto* entry = registry.formations.find(f.law.type);
  if (entry == nullptr) return fallback;
  const std::vector<const ParamInfo*> options = setpoint_options(entry->params);
  return k < options.size() ? options[k]->name : fallback;
}

/// " (a law that takes set-points, such as X, can)": X the registry's
/// dropout fallback, a law with set-points by its declaration; empty if none.
std::string takes_setpoints_note(const StrategyRegistry& registry) {
  if (registry.dropout_fallback.empty()) return "";
  return " (a law that takes set-points, such as " + registry.dropout_fallback + ", can)";
}

int robot_in_team(const Scenario& sc, const TeamConfig& team, const std::string& name) {
  for (int i = team.first_robot; i < team.first_robot + team.num_robots; ++i)
    if (sc.robots[static_cast<std::size_t>(i)].name == name) return i;
  return -1;
}

/// One follower's set-points in constraint order (law_setpoints); empty for an unknown law.
std::vector<LawSetpoint> setpoints_of(const FollowerConfig& f, const StrategyRegistry& registry) {
  const auto* entry = registry.formations.find(f.law.type);
  return entry == nullptr ? std::vector<LawSetpoint>{} : law_setpoints(entry->params, f.law.params);
}

/// The constraint kind a set-point is for, by the convention of set_setpoint.
ConstraintKind kind_of(const LawSetpoint& p) {
  if (p.bearing) return ConstraintKind::bearing;
  if (p.point < 0) return ConstraintKind::distance;
  return p.axis == 0 ? ConstraintKind::displacement_x : ConstraintKind::displacement_y;
}

/// Whether the law of `f` can change its set-points during a run, by the
/// convention of set_setpoint (the k-th set-point of law_setpoints is constraint k's, of its kind).
bool adjustable(const FollowerConfig& f, const StrategyRegistry& registry) {
  const auto* entry = registry.formations.find(f.law.type);
  if (entry == nullptr) return false;
  const std::vector<LawSetpoint> points = law_setpoints(entry->params, f.law.params);
  const auto law = entry->create(f.law.params);
  bool ok = static_cast<int>(points.size()) == law->num_constraints() && !points.empty();
  for (std::size_t o = 0; ok && o < points.size(); ++o)
    ok = law->constraint(static_cast<int>(o)).kind == kind_of(points[o]) &&
         law->set_setpoint(static_cast<int>(o), points[o].value);
  return ok;
}

/// The team's robots placed on the set-points of `graph` as `pose: setpoints`
/// places them (the scenario loader): the leader at its start pose, each
/// follower in robot order with its first leader's heading; an l-l follower
/// on the side of its leaders that it starts on (the law never changes sides,
/// section 17.4). This is the formation moving straight at rest on its
/// set-points. Absent for a robot that cannot be placed (or whose leaders cannot).
std::map<int, Pose> place_graph(const Scenario& sc, const TeamConfig& team, const std::map<int, FollowerConfig>& graph,
                                const StrategyRegistry& registry) {
  std::map<int, Pose> placed;
  placed[team.first_robot] = sc.robots[static_cast<std::size_t>(team.first_robot)].initial_pose;
  for (const auto& [robot, f] : graph) {
    const auto* entry = registry.formations.find(f.law.type);
    if (entry == nullptr || f.leaders.empty()) continue;
    std::vector<Pose> leaders;
    bool known = true;
    for (int l : f.leaders) {
      const auto it = placed.find(l);
      // A neighbour after it (a consensus law's) stands where it starts.
      if (it != placed.end()) leaders.push_back(it->second);
      else if (l > robot) leaders.push_back(sc.robots[static_cast<std::size_t>(l)].initial_pose);
      else known = false;
    }
    if (!known) continue;
    const RobotSpec& spec = sc.robots[static_cast<std::size_t>(robot)];
    bool mirror = false;
    if (leaders.size() == 2) {
      // The side of the directed line from leader a to leader b its head starts on: right is the mirror image.
      const Pose& a = sc.robots[static_cast<std::size_t>(f.leaders[0])].initial_pose;
      const Pose& b = sc.robots[static_cast<std::size_t>(f.leaders[1])].initial_pose;
      const double hx = spec.initial_pose.x + spec.head_offset * std::cos(spec.initial_pose.theta);
      const double hy = spec.initial_pose.y + spec.head_offset * std::sin(spec.initial_pose.theta);
      mirror = (b.x - a.x) * (hy - a.y) - (b.y - a.y) * (hx - a.x) < 0.0;
    }
    auto law = entry->create(f.law.params);
    law->setup(FollowerGeometry{spec.head_offset});
    if (const auto pose = law->place_on_setpoints(leaders, leaders.front().theta, mirror)) placed[robot] = *pose;
  }
  return placed;
}

/// What the law of `f` measures with every robot at `placed` [m | rad], in
/// constraint order (its own samples); empty if a pose is missing.
std::vector<double> measured_at(const FollowerConfig& f, const std::map<int, Pose>& placed, const Scenario& sc,
                                const StrategyRegistry& registry, int team_leader) {
  const auto self = placed.find(f.robot);
  if (self == placed.end()) return {};
  std::vector<LeaderState> leaders;
  for (int l : f.leaders) {
    const auto it = placed.find(l);
    if (it == placed.end()) return {};
    leaders.push_back(LeaderState{it->second, Twist{}});
  }
  auto law = registry.formations.find(f.law.type)->create(f.law.params);
  // A law that reads its team leader (a consensus law's leader frame) is given it, as in the run.
  if (law->specs().reads_team_leader) {
    const auto it = placed.find(team_leader);
    if (it == placed.end()) return {};
    leaders.push_back(LeaderState{it->second, Twist{}});
  }
  law->setup(FollowerGeometry{sc.robots[static_cast<std::size_t>(f.robot)].head_offset});
  std::vector<ConstraintSample> samples(static_cast<std::size_t>(law->num_constraints()));
  law->command(self->second, leaders, samples);
  std::vector<double> out;
  for (const ConstraintSample& s : samples) out.push_back(s.value);
  return out;
}

}  // namespace

void read_formation_schedule(YamlReader& r, const YAML::Node& node, const std::string& key, std::size_t k,
                             Scenario& sc, const StrategyRegistry& registry) {
  if (!node || node.IsNull()) return;
  if (!r.check_sequence(node, key, kMaxChanges)) return;
  TeamConfig& team = sc.teams[k];
  const std::string team_text = sc.teams.size() > 1 ? " in team '" + team.name + "'" : "";
  // The graph as the schedule leaves it, change by change: each follower's
  // entry, with the set-point options the changes so far gave it.
  std::map<int, FollowerConfig> graph;  // robot -> its entry now
  for (const FollowerConfig& f : team.followers) graph[f.robot] = f;
  std::set<int> moved;  // robots whose set-points or law this change or an earlier one changed
  StrategyCheckContext context;
  context.dt = sc.simulation.dt;
  std::vector<std::string> names;
  for (const RobotSpec& rs : sc.robots) names.push_back(rs.name);
  context.robot_names = names;
  const std::string robots_key = sc.teams.size() > 1 ? index_key("teams", k) + ".robots" : std::string("robots");
  const RobotLookup lookup = [&](const YAML::Node& n, const std::string& name_key) -> std::optional<int> {
    const auto name = r.text(n, name_key);
    if (!name) return std::nullopt;
    const int robot = robot_in_team(sc, team, *name);
    if (robot >= 0) return robot;
    r.error(name_key, ErrorKind::infeasible, "no robot named '" + *name + "'" + team_text, &n);
    return std::nullopt;
  };
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node c = node[i];
    const std::string ckey = index_key(key, i);
    if (!c.IsMap()) {
      r.check_map(c, ckey, kChangeKeys);
      continue;
    }
    if (!c["preset"]) r.check_map(c, ckey, kChangeKeys);  // with a preset: its keys too (read_preset_graph)
    const std::size_t errors_before = r.issues().size();
    FormationChange change;
    // The trigger: exactly one of at: and on:.
    if (c["at"] && c["on"]) {
      r.error(child_key(ckey, "on"), ErrorKind::infeasible, "give either `at:` (a time) or `on:` (an event), not both", c);
      continue;
    }
    if (!c["at"] && !c["on"]) {
      r.error(child_key(ckey, "at"), ErrorKind::missing_key,
              "required: `at: t` [s] or `on:` one of dropout, cycle_enter, cycle_leave, narrow, clear", c);
      continue;
    }
    if (c["at"]) {
      const auto at = r.number(c["at"], child_key(ckey, "at"), Range::non_negative());
      if (!at) continue;
      if (*at > sc.simulation.duration) {
        r.error(child_key(ckey, "at"), ErrorKind::out_of_range,
                "at " + num(*at) + " s is after the run's duration (" + num(sc.simulation.duration) + " s): it would never fire",
                c["at"]);
        continue;
      }
      change.at = *at;
    } else {
      const auto on = r.text(c["on"], child_key(ckey, "on"));
      if (!on) continue;
      const auto it = std::find(kTriggers.begin(), kTriggers.end(), *on);
      if (it == kTriggers.end()) {
        r.error(child_key(ckey, "on"), ErrorKind::out_of_range,
                "no event '" + *on + "'; known: dropout, cycle_enter, cycle_leave, narrow, clear", c["on"]);
        continue;
      }
      change.trigger = static_cast<ScheduleTrigger>(1 + (it - kTriggers.begin()));
    }
    const bool width_event = change.trigger == ScheduleTrigger::narrow || change.trigger == ScheduleTrigger::clear;
    for (const char* only : {"look_ahead", "margin", "width"})
      if (c[only] && !width_event)
        r.error(child_key(ckey, only), ErrorKind::infeasible, std::string("`") + only + "` only applies with on: narrow or on: clear", c);
    if (c["robot"] && change.trigger != ScheduleTrigger::dropout)
      r.error(child_key(ckey, "robot"), ErrorKind::infeasible, "`robot` only applies with on: dropout", c);
    if (change.trigger == ScheduleTrigger::dropout) {
      if (!c["robot"]) {
        r.error(child_key(ckey, "robot"), ErrorKind::missing_key, "required with on: dropout: the robot whose dropout fires the change", c);
      } else if (const auto name = r.text(c["robot"], child_key(ckey, "robot"))) {
        change.robot = robot_in_team(sc, team, *name);
        if (change.robot < 0)
          r.error(child_key(ckey, "robot"), ErrorKind::infeasible, "no robot named '" + *name + "'" + team_text, c["robot"]);
      }
    }
    if (width_event) {
      r.optional_number(c, ckey, "look_ahead", Range{0.0, 100.0, true, false}, &change.look_ahead);
      r.optional_number(c, ckey, "margin", Range::closed(0.0, 100.0), &change.margin);
      if (c["width"]) {
        if (const auto w = r.number(c["width"], child_key(ckey, "width"), Range{0.0, 1000.0, true, false})) change.width = *w;
      }
    }
    // The transition's bounds.
    TransitionLimits& lim = change.limits;
    const Range rate{0.0, 1000.0, true, false};
    r.optional_number(c, ckey, "l_rate_max", rate, &lim.l_rate_max);
    r.optional_number(c, ckey, "l_accel_max", rate, &lim.l_accel_max);
    r.optional_number(c, ckey, "psi_rate_max_deg", Range{0.0, 36000.0, true, false}, &lim.psi_rate_max_deg);
    r.optional_number(c, ckey, "psi_accel_max_deg", Range{0.0, 36000.0, true, false}, &lim.psi_accel_max_deg);

    // What the change gives: new set-points, a new graph (followers or a preset), or both.
    const YAML::Node sp = c["setpoints"];
    const std::string skey = child_key(ckey, "setpoints");
    if (c["followers"] && c["preset"]) {
      r.error(child_key(ckey, "followers"), ErrorKind::infeasible,
              "give either a preset or followers (the new graph), not both", c);
      continue;
    }
    if (!sp && !c["followers"] && !c["preset"]) {
      r.error(skey, ErrorKind::missing_key,
              "required: `setpoints:` (a map from follower names to their new set-points), or a new graph: "
              "`followers:` (as formation.followers) or `preset:`",
              c);
      continue;
    }

    // The new graph, read as `formation:` reads one; its keys for the messages.
    std::vector<std::string> entry_keys;
    const std::string gkey = child_key(ckey, c["preset"] ? "preset" : "followers");
    if (c["followers"]) {
      std::vector<std::string> law_keys;
      read_follower_list(r, c["followers"], gkey, registry.formations, lookup, &change.followers, &law_keys);
      for (std::size_t e = 0; e < change.followers.size(); ++e) entry_keys.push_back(index_key(gkey, e));
    } else if (c["preset"]) {
      if (auto preset = read_preset_graph(r, c, ckey, registry, team.first_robot, team.num_robots,
                                          sc.teams.size() > 1 ? "team '" + team.name + "'" : std::string("the scenario"),
                                          kChangeKeys)) {
        change.followers = std::move(preset->followers);
        entry_keys.assign(change.followers.size(), gkey);
        // The preset's gains against dt, at its own keys (as formation: with a preset).
        check_rates(r, ckey, preset->preset->params, preset->values, sc.simulation.dt);
      }
    }
    if (r.issues().size() != errors_before) continue;
    std::set<int> regraphed;  // the followers the new graph gives a law
    for (std::size_t e = 0; e < change.followers.size(); ++e) {
      const FollowerConfig& f = change.followers[e];
      const std::string lkey = c["preset"] ? gkey : entry_keys[e] + ".law";
      // The law's own checks and its rates against dt (as for formation.followers).
      if (const auto* entry = registry.formations.find(f.law.type)) {
        check_strategy(r, *entry, f.law.params, lkey, context, c);
        if (!c["preset"]) check_rates(r, lkey, entry->params, f.law.params, sc.simulation.dt);
      }
      // No jump: the new law starts from the set-points it measures at the
      // change, so it must take set-points during the run.
      if (!adjustable(f, registry))
        r.error(lkey, ErrorKind::infeasible,
                "the formation law '" + f.law.type + "' of robot '" + names[static_cast<std::size_t>(f.robot)] +
                    "' cannot change its set-points during a run, so it cannot start from the geometry it measures when "
                    "the change fires" + takes_setpoints_note(registry),
                c);
      regraphed.insert(f.robot);
    }
    if (r.issues().size() != errors_before) continue;
    // The graph after the change: its entries, the rest kept; checked as formation.followers is.
    std::map<int, FollowerConfig> after = graph;
    if (!change.followers.empty()) {
      std::vector<FollowerConfig> combined = change.followers;
      GraphKeys keys;
      keys.entry = entry_keys;
      for (const auto& [robot, f] : graph)
        if (!regraphed.count(robot)) {
          combined.push_back(f);
          keys.entry.push_back(gkey);  // a follower the change keeps: named in the message
        }
      keys.missing = gkey;
      keys.robots = robots_key;
      std::vector<int> entry_of;
      if (!check_formation_graph(r, registry.formations, combined, team.first_robot, team.first_robot + team.num_robots,
                                 names, keys, &entry_of))
        continue;
      for (const FollowerConfig& f : change.followers) after[f.robot] = f;
    }

    // The new set-points: follower name -> the law's set-point options (of its law after the change).
    if (sp) {
      if (!sp.IsMap() || sp.size() == 0) {
        r.error(skey, ErrorKind::wrong_type, "expected a map from follower names to their new set-points, at least one", sp);
        continue;
      }
      bool ok = true;
      for (const auto& item : sp) {
        const auto name = r.text(item.first, skey);
        if (!name) { ok = false; continue; }
        const std::string fkey = child_key(skey, *name);
        const int robot = robot_in_team(sc, team, *name);
        const auto it = robot < 0 ? after.end() : after.find(robot);
        if (it == after.end()) {
          r.error(fkey, ErrorKind::infeasible,
                  robot < 0 ? "no robot named '" + *name + "'" + team_text
                            : "robot '" + *name + "' leads the team: it has no set-points",
                  item.first);
          ok = false;
          continue;
        }
        if (regraphed.count(robot)) {
          r.error(fkey, ErrorKind::infeasible,
                  "robot '" + *name + "' gets a new law in this change: give its new set-points in its law (" + gkey + ")",
                  item.first);
          ok = false;
          continue;
        }
        FollowerConfig& f = it->second;
        const auto* entry = registry.formations.find(f.law.type);
        const std::vector<const ParamInfo*> options = setpoint_options(entry->params);
        std::vector<std::string> allowed;
        for (const ParamInfo* p : options) allowed.push_back(p->name);
        if (!adjustable(f, registry)) {
          r.error(fkey, ErrorKind::infeasible,
                  "the formation law '" + f.law.type + "' of robot '" + *name + "' cannot change its set-points during a run",
                  item.first);
          ok = false;
          continue;
        }
        if (!r.check_map(item.second, fkey, allowed)) { ok = false; continue; }
        if (item.second.size() == 0) {
          r.error(fkey, ErrorKind::wrong_type, "expected at least one of the law's set-points", item.second);
          ok = false;
          continue;
        }
        FollowerSetpoints given;
        given.follower = robot;
        const std::vector<LawSetpoint> before = law_setpoints(entry->params, f.law.params);
        for (const ParamInfo* option : options) {
          const YAML::Node v = item.second[option->name];
          if (!v) continue;
          const std::string okey = child_key(fkey, option->name);
          const auto value = r.param(v, okey, *option);
          if (!value) { ok = false; continue; }
          if ((option->roles & kRoleDisplacementSetpoint) != 0) {
            // The whole list, one point per neighbour: the law's constraints stay the same.
            const std::size_t has = static_cast<std::size_t>(
                std::count_if(before.begin(), before.end(), [&](const LawSetpoint& q) { return q.option == option && q.axis == 0; }));
            const std::size_t got = std::get<std::vector<Vec2>>(*value).size();
            if (got != has) {
              r.error(okey, ErrorKind::wrong_type,
                      "expected the whole list of " + std::to_string(has) + " [dx, dy] point(s), one per neighbour of robot '" +
                          *name + "' in the order of its leaders, got " + std::to_string(got),
                      v);
              ok = false;
              continue;
            }
          }
          given.values[option->name] = *value;
          f.law.params[option->name] = *value;  // the graph after the change keeps them
        }
        // Every set-point of the options given, in constraint order (a displacement list: 2 per point).
        const std::vector<LawSetpoint> now = law_setpoints(entry->params, f.law.params);
        for (std::size_t q = 0; q < now.size(); ++q)
          if (given.values.count(now[q].option->name))
            change.setpoints.push_back(SetpointChange{robot, static_cast<int>(q), now[q].bearing, now[q].value});
        change.given.push_back(given);
      }
      if (!ok) continue;
    }
    if (r.issues().size() != errors_before) continue;
    // Every set-point of each new law moves from what it measures at the change to its option's value.
    for (const FollowerConfig& f : change.followers) {
      const std::vector<LawSetpoint> to = setpoints_of(f, registry);
      for (std::size_t q = 0; q < to.size(); ++q)
        change.setpoints.push_back(SetpointChange{f.robot, static_cast<int>(q), to[q].bearing, to[q].value});
    }

    // Static checks. Where each set-point starts: a kept law's set-point as
    // the schedule leaves it; a new law's, what it would measure in the
    // previous graph's formation placed on its set-points (its values at the
    // change depend on the run; a formation at rest on its set-points, moving
    // straight, measures these).
    const std::map<int, Pose> before_placed = change.followers.empty() ? std::map<int, Pose>{}
                                                                       : place_graph(sc, team, graph, registry);
    std::map<int, std::vector<double>> from;  // robot -> per constraint [m | rad]; absent: not known before the run
    std::map<int, std::vector<double>> to;
    std::map<int, std::vector<bool>> bearing;
    std::map<int, std::vector<LawSetpoint>> slots;  // robot -> its set-points after the change
    std::set<int> checked;  // the followers the change moves
    for (const SetpointChange& s : change.setpoints) checked.insert(s.follower);
    for (int robot : checked) {
      const std::vector<LawSetpoint> now = setpoints_of(after.at(robot), registry);
      slots[robot] = now;
      for (const LawSetpoint& q : now) {
        to[robot].push_back(q.value);
        bearing[robot].push_back(q.bearing);
      }
      if (regraphed.count(robot)) {
        std::vector<double> m = measured_at(after.at(robot), before_placed, sc, registry, team.first_robot);
        if (m.size() == now.size()) from[robot] = m;
      } else {
        for (const LawSetpoint& q : setpoints_of(graph.at(robot), registry)) from[robot].push_back(q.value);
      }
    }
    // The transition's duration: the slowest set-point at its bounds.
    double duration = 0.0;
    for (const auto& [robot, f] : from) {
      for (std::size_t o = 0; o < f.size(); ++o) {
        const double t_o = bearing[robot][o] ? transition_time(bearing_step(f[o], to[robot][o]), lim.psi_rate_max(), lim.psi_accel_max())
                                             : transition_time(to[robot][o] - f[o], lim.l_rate_max, lim.l_accel_max);
        duration = std::max(duration, t_o);
      }
    }
    // Rates against the drive limits: the follower must move with the
    // reference (its `speed` option, where it has one) plus what its set-points ask.
    // The reference's speed: the largest of its options in m/s (core knows no
    // option by name; a generator's speed is such an option, a larger one only
    // makes the check stricter).
    double v_ref = 0.0;
    if (const auto* gen = registry.references.find(team.reference.type)) {
      for (const ParamInfo& p : gen->params) {
        const auto it = team.reference.params.find(p.name);
        if (p.unit == "m/s" && it != team.reference.params.end() && std::holds_alternative<double>(it->second))
          v_ref = std::max(v_ref, std::abs(std::get<double>(it->second)));
      }
    }
    for (int robot : checked) moved.insert(robot);
    std::optional<std::map<int, Pose>> after_placed;  // placed when an l-l check needs it
    for (int robot : checked) {
      const RobotSpec& spec = sc.robots[static_cast<std::size_t>(robot)];
      const std::string where = regraphed.count(robot) ? gkey : child_key(skey, spec.name);
      const auto from_it = from.find(robot);
      if (from_it != from.end()) {
        const std::vector<double>& f = from_it->second;
        const std::vector<double>& t = to[robot];
        const std::vector<LawSetpoint>& q = slots[robot];
        double l_max = 0.0, l_rate = 0.0, l_accel = 0.0, psi_rate = 0.0, psi_accel = 0.0;
        double offset_rate = 0.0, offset_accel = 0.0;  // the fastest displacement set-point (offset vector)
        for (std::size_t o = 0; o < f.size(); ++o)
          if (!q[o].bearing && q[o].point < 0) l_max = std::max({l_max, f[o], t[o]});
        for (std::size_t o = 0; o < f.size() && duration > 0.0; ++o) {
          if (q[o].point >= 0) {
            // A displacement (dx, dy; law_setpoints gives x then y): the head
            // point moves relative to that neighbour's at the offset vector's rate.
            if (q[o].axis != 0 || o + 1 >= f.size()) continue;
            const double delta = std::hypot(t[o] - f[o], t[o + 1] - f[o + 1]);
            offset_rate = std::max(offset_rate, kTransitionPeakRate * delta / duration);
            offset_accel = std::max(offset_accel, kTransitionPeakAccel * delta / (duration * duration));
            continue;
          }
          const double delta = bearing[robot][o] ? std::abs(bearing_step(f[o], t[o])) : std::abs(t[o] - f[o]);
          const double rate_o = kTransitionPeakRate * delta / duration;
          const double accel_o = kTransitionPeakAccel * delta / (duration * duration);
          (bearing[robot][o] ? psi_rate : l_rate) += rate_o;
          (bearing[robot][o] ? psi_accel : l_accel) += accel_o;
        }
        // The head point relative to its leader: radial l' and tangential l psi';
        // its acceleration: l'' + l psi'' + l psi'^2 + 2 l' psi'. Relative to a
        // consensus neighbour: |d offset| 1.5 / T, accelerating at |d offset| 4.5 / T^2.
        l_rate += offset_rate;
        l_accel += offset_accel;
        const double speed = v_ref + l_rate + l_max * psi_rate;
        const double accel = l_accel + l_max * psi_accel + l_max * psi_rate * psi_rate + 2.0 * l_rate * psi_rate;
        const double v_cap = std::min(spec.limits.v_max, spec.limits.wheel_speed_max);
        const std::string which = l_rate >= l_max * psi_rate ? "l_rate_max" : "psi_rate_max_deg";
        const std::string start = regraphed.count(robot) ? " (from where its new law measures the previous formation, on its set-points)" : "";
        if (speed > v_cap) {
          r.error(child_key(ckey, which), ErrorKind::infeasible,
                  "robot '" + spec.name + "' cannot follow the transition: its set-points move at up to " +
                      num(l_rate + l_max * psi_rate) + " m/s relative to its leader" + start + ", which with the reference's speed " +
                      num(v_ref) + " m/s asks " + num(speed) + " m/s of a robot limited to " + num(v_cap) +
                      " m/s (limits.v_max, wheel_speed_max); lower l_rate_max or psi_rate_max_deg",
                  c);
        } else if (accel > spec.limits.accel_max) {
          const std::string which_accel = l_accel >= l_max * psi_accel ? "l_accel_max" : "psi_accel_max_deg";
          r.error(child_key(ckey, which_accel), ErrorKind::infeasible,
                  "robot '" + spec.name + "' cannot follow the transition: its set-points accelerate at up to " +
                      num(accel) + " m/s^2 relative to its leader" + start + ", beyond its limits.accel_max " +
                      num(spec.limits.accel_max) + " m/s^2; lower l_accel_max or psi_accel_max_deg (or the rates)",
                  c);
        }
      }
      // An l-l follower (two distance constraints to two leaders): its new
      // set-points must form a triangle with its leaders' distance, with the
      // law's det_min margin. The leaders' distance: at the start while no
      // change has moved either leader; else in the formation after the
      // change, placed on its set-points; not checked where that cannot be placed.
      const FollowerConfig& f = after.at(robot);
      const std::vector<bool>& b = bearing[robot];
      if (f.leaders.size() != 2 || b.size() != 2 || b[0] || b[1] || slots[robot][0].point >= 0) continue;
      double L = -1.0;
      if (!moved.count(f.leaders[0]) && !moved.count(f.leaders[1])) {
        const Pose& pa = sc.robots[static_cast<std::size_t>(f.leaders[0])].initial_pose;
        const Pose& pb = sc.robots[static_cast<std::size_t>(f.leaders[1])].initial_pose;
        L = std::hypot(pa.x - pb.x, pa.y - pb.y);
      } else {
        if (!after_placed) after_placed = place_graph(sc, team, after, registry);
        if (after_placed->count(f.leaders[0]) && after_placed->count(f.leaders[1])) {
          const Pose& pa = after_placed->at(f.leaders[0]);
          const Pose& pb = after_placed->at(f.leaders[1]);
          L = std::hypot(pa.x - pb.x, pa.y - pb.y);
        }
      }
      if (L < 0.0) continue;
      // The margin: the threshold of the law's normalised determinant,
      // sin(gamma_b - gamma_a) (docs/equations.md section 4), as the law
      // declares it (kRoleSingularMargin) with this follower's value.
      const double margin = singular_margin(f, registry);
      const double la = to[robot][0], lb = to[robot][1];
      const double cos_head = (la * la + lb * lb - L * L) / (2.0 * la * lb);
      const double sin_head = cos_head >= 1.0 || cos_head <= -1.0 ? 0.0 : std::sqrt(1.0 - cos_head * cos_head);
      if (!(sin_head > margin))
        r.error(where, ErrorKind::infeasible,
                "robot '" + spec.name + "' would lose its side of its leaders: " + setpoint_name(f, registry, 0, "the first set-point") +
                    " = " + num(la) + " m and " + setpoint_name(f, registry, 1, "the second") + " = " + num(lb) +
                    " m with its leaders " + num(L) + " m apart " +
                    (sin_head > 0.0 ? "leave an angle at its head whose sine " + num(sin_head) + " is not above " + num(margin)
                                    : "form no triangle (the two mirror solutions meet or none exists)"),
                c);
    }
    if (r.issues().size() != errors_before) continue;
    graph = std::move(after);
    team.schedule.push_back(change);
  }
}

}  // namespace lcform::detail
