// Physical checks of a scenario (scenario_checks.hpp). Every check is
// generic: the set-points are read through FormationController (its
// constraints and their set-points), the gains through their declared roles,
// and the reference through its own set-up, so core names no strategy.
#include "scenario_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

namespace lcform::detail {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string robot_key(const CheckContext& ctx, int i) { return ctx.robot_key[static_cast<std::size_t>(i)] + ".pose"; }

/// One distance or bearing constraint of a follower, with its set-point.
struct Constraint {
  ConstraintKind kind = ConstraintKind::distance;
  int leader = -1;         // robot index
  double setpoint = 0.0;   // l [m] or psi [rad]
};

/// The constraints of follower entry `f`, read from its law: a command at the
/// robots' current poses reports every set-point (no allocation in the law,
/// never NaN, no exception).
std::vector<Constraint> constraints_of(const FollowerConfig& f, const Scenario& sc, const StrategyRegistry& registry) {
  const auto* entry = registry.formations.find(f.law.type);
  if (entry == nullptr) return {};
  auto law = entry->create(f.law.params);
  if (static_cast<int>(f.leaders.size()) != law->num_leaders()) return {};
  law->setup(FollowerGeometry{sc.robots[static_cast<std::size_t>(f.robot)].head_offset});
  std::vector<LeaderState> leaders;
  for (int l : f.leaders) leaders.push_back({sc.robots[static_cast<std::size_t>(l)].initial_pose, Twist{}});
  std::vector<ConstraintSample> samples(static_cast<std::size_t>(law->num_constraints()));
  law->command(sc.robots[static_cast<std::size_t>(f.robot)].initial_pose, leaders, samples);
  std::vector<Constraint> out;
  for (int c = 0; c < law->num_constraints(); ++c) {
    const ConstraintInfo info = law->constraint(c);
    if (info.leader_slot < 0 || info.leader_slot >= static_cast<int>(f.leaders.size())) continue;
    out.push_back({info.kind, f.leaders[static_cast<std::size_t>(info.leader_slot)],
                   samples[static_cast<std::size_t>(c)].setpoint});
  }
  return out;
}

/// The key that holds robot `robot`'s set-point towards robot `leader`: its
/// law (`formation.followers[i].law`), or for a preset its l<leader><robot>
/// parameter where it has one (`formation.l23`, robots numbered within the
/// team), else the preset's `.preset`.
std::string setpoint_key(const Scenario& sc, const CheckContext& ctx, int robot, int leader) {
  const int k = sc.team_of(robot);
  const TeamCheck& team = ctx.teams[static_cast<std::size_t>(k)];
  if (!team.preset) return ctx.law_key[static_cast<std::size_t>(robot)];
  const int first = sc.teams[static_cast<std::size_t>(k)].first_robot;
  const std::string name = "l" + std::to_string(leader - first + 1) + std::to_string(robot - first + 1);
  for (const ParamInfo& p : team.preset_params)
    if (p.name == name) return child_key(team.preset_key, name);
  return child_key(team.preset_key, "preset");
}

const std::string& robot_name(const Scenario& sc, int i) { return sc.robots[static_cast<std::size_t>(i)].name; }

/// Every follower of every team, in team and robot order.
std::vector<const FollowerConfig*> all_followers(const Scenario& sc) {
  std::vector<const FollowerConfig*> out;
  for (const TeamConfig& t : sc.teams)
    for (const FollowerConfig& f : t.followers) out.push_back(&f);
  return out;
}

/// Discs indexed for "which discs come within `reach` of a point": a grid per
/// size class (cells of 2^k m for discs of diameter up to 2^k), so a query
/// costs the discs near the point, whatever the mix of sizes, and building it
/// is a sort (O(n log n)). Replaces the pairwise loops of the start checks.
class DiscIndex {
 public:
  explicit DiscIndex(const std::vector<Circle>& discs) : discs_(discs) {
    items_.reserve(discs.size());
    for (std::size_t i = 0; i < discs.size(); ++i) {
      const Circle& c = discs[i];
      if (!std::isfinite(c.center.x) || !std::isfinite(c.center.y) || !(c.radius >= 0.0)) continue;
      const int level = std::clamp(static_cast<int>(std::ceil(std::log2(std::max(2.0 * c.radius, 1e-12)))), -40, 40);
      const double cell = std::ldexp(1.0, level);
      items_.push_back({level, cell_of(c.center.x, cell), cell_of(c.center.y, cell), static_cast<int>(i)});
    }
    std::sort(items_.begin(), items_.end());
  }

  /// Indices (ascending) of the discs whose circle comes within `reach` of `p`:
  /// |p - c| <= reach + radius.
  std::vector<int> near(Vec2 p, double reach) const {
    std::vector<int> out;
    auto level_begin = items_.begin();
    while (level_begin != items_.end()) {
      const int level = level_begin->level;
      const auto level_end = std::upper_bound(level_begin, items_.end(), Item{level, INT64_MAX, INT64_MAX, INT32_MAX});
      const double cell = std::ldexp(1.0, level);
      const double r = reach + 0.5 * cell;  // a disc of this level has radius <= cell / 2
      const std::int64_t x0 = cell_of(p.x - r, cell), x1 = cell_of(p.x + r, cell);
      const std::int64_t y0 = cell_of(p.y - r, cell), y1 = cell_of(p.y + r, cell);
      auto consider = [&](int i) {
        const Circle& c = discs_[static_cast<std::size_t>(i)];
        if (std::hypot(p.x - c.center.x, p.y - c.center.y) <= reach + c.radius) out.push_back(i);
      };
      if (x1 - x0 <= 64) {
        for (std::int64_t x = x0; x <= x1; ++x) {
          auto it = std::lower_bound(level_begin, level_end, Item{level, x, y0, INT32_MIN});
          for (; it != level_end && it->x == x && it->y <= y1; ++it) consider(it->index);
        }
      } else {  // a reach of many cells: the strip of columns x0..x1
        auto it = std::lower_bound(level_begin, level_end, Item{level, x0, INT64_MIN, INT32_MIN});
        for (; it != level_end && it->x <= x1; ++it)
          if (it->y >= y0 && it->y <= y1) consider(it->index);
      }
      level_begin = level_end;
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  struct Item {
    int level;
    std::int64_t x, y;
    int index;
    bool operator<(const Item& o) const {
      if (level != o.level) return level < o.level;
      if (x != o.x) return x < o.x;
      if (y != o.y) return y < o.y;
      return index < o.index;
    }
  };
  static std::int64_t cell_of(double v, double cell) {
    const double c = std::floor(v / cell);
    return static_cast<std::int64_t>(std::clamp(c, -4e18, 4e18));
  }
  const std::vector<Circle>& discs_;
  std::vector<Item> items_;
};

/// The interval that |p_a p_b| is held in by a distance set-point between a
/// and b (either one following the other): l runs from the leader's centre to
/// the follower's head, which lies d ahead of the follower's centre, so for a
/// free heading the centres are anywhere in [|l - d|, l + d] apart.
std::optional<std::pair<double, double>> held_distance(const Scenario& sc, const std::vector<std::vector<Constraint>>& cs,
                                                       int a, int b, std::string* why) {
  for (const auto& [follower, leader] : {std::pair{a, b}, std::pair{b, a}}) {
    if (sc.follower_of(follower) == nullptr) continue;
    for (const Constraint& c : cs[static_cast<std::size_t>(follower)]) {
      if (c.kind != ConstraintKind::distance || c.leader != leader) continue;
      const double d = sc.robots[static_cast<std::size_t>(follower)].head_offset;
      *why = "robot '" + robot_name(sc, follower) + "' keeps l = " + num(c.setpoint) + " m from '" +
             robot_name(sc, leader) + "'s centre to its head (d = " + num(d) + " m), so their centres are " +
             num(std::abs(c.setpoint - d)) + " to " + num(c.setpoint + d) + " m apart";
      return std::pair{std::abs(c.setpoint - d), c.setpoint + d};
    }
  }
  return std::nullopt;
}

}  // namespace

void check_setpoint_geometry(YamlReader& r, const Scenario& sc, const CheckContext& ctx) {
  std::vector<std::vector<Constraint>> cs(sc.robots.size());  // per robot
  const std::vector<const FollowerConfig*> followers = all_followers(sc);
  for (const FollowerConfig* f : followers) cs[static_cast<std::size_t>(f->robot)] = constraints_of(*f, sc, *ctx.registry);
  for (const FollowerConfig* fp : followers) {
    const FollowerConfig& f = *fp;
    const int e = f.robot;
    const RobotSpec& self = sc.robots[static_cast<std::size_t>(f.robot)];
    const double d = self.head_offset;
    std::vector<const Constraint*> distances;
    for (const Constraint& c : cs[static_cast<std::size_t>(e)]) {
      if (c.kind != ConstraintKind::distance) continue;
      distances.push_back(&c);
      // Footprints on top of each other for every heading: the centre is at
      // most l + d from the leader's centre.
      const RobotSpec& leader = sc.robots[static_cast<std::size_t>(c.leader)];
      if (c.setpoint + d <= self.radius + leader.radius)
        r.error(setpoint_key(sc, ctx, e, c.leader), ErrorKind::infeasible,
                "the set-point l = " + num(c.setpoint) + " m puts robot '" + self.name + "'s footprint on robot '" +
                    leader.name + "'s for every heading: its centre is at most l + d = " + num(c.setpoint + d) +
                    " m from '" + leader.name + "'s centre, within the sum of their radii " +
                    num(self.radius + leader.radius) + " m");
    }
    // Two distance set-points (l-l): the head lies on both circles, so the
    // leaders' centres must be |l_a - l_b| to l_a + l_b apart.
    if (distances.size() != 2 || distances[0]->leader == distances[1]->leader) continue;
    const Constraint& ca = *distances[0];
    const Constraint& cb = *distances[1];
    std::string why;
    const auto held = held_distance(sc, cs, ca.leader, cb.leader, &why);
    if (!held) continue;
    const double lo = std::abs(ca.setpoint - cb.setpoint);
    const double hi = ca.setpoint + cb.setpoint;
    if (held->first > hi || held->second < lo)
      r.error(setpoint_key(sc, ctx, e, cb.leader), ErrorKind::infeasible,
              "no placement of the head points meets the set-points of robot '" + self.name + "': its head must be " +
                  num(ca.setpoint) + " m from '" + robot_name(sc, ca.leader) + "'s centre and " + num(cb.setpoint) +
                  " m from '" + robot_name(sc, cb.leader) + "'s, so those centres must be " + num(lo) + " to " +
                  num(hi) + " m apart; but " + why);
  }
}

void check_displacement_consistency(YamlReader& r, const Scenario& sc, const CheckContext& ctx,
                                    std::vector<ScenarioIssue>* warnings) {
  if (warnings == nullptr) return;
  struct Edge {
    int follower, neighbour;
    Vec2 offset;  // p_follower - p_neighbour [m]
  };
  for (const TeamConfig& team : sc.teams) {
    std::vector<Edge> edges;
    for (const FollowerConfig& f : team.followers) {
      const std::vector<Constraint> cs = constraints_of(f, sc, *ctx.registry);
      for (std::size_t c = 0; c + 1 < cs.size(); ++c)
        if (cs[c].kind == ConstraintKind::displacement_x && cs[c + 1].kind == ConstraintKind::displacement_y &&
            cs[c].leader == cs[c + 1].leader)
          edges.push_back({f.robot, cs[c].leader, Vec2{cs[c].setpoint, cs[c + 1].setpoint}});
    }
    if (edges.size() < 2) continue;
    // Place the head points along a spanning tree (breadth first from each
    // edge's first robot not yet placed), then check every edge.
    std::map<int, Vec2> placed;
    std::map<int, std::vector<std::size_t>> at;  // robot -> its edges
    for (std::size_t e = 0; e < edges.size(); ++e) {
      at[edges[e].follower].push_back(e);
      at[edges[e].neighbour].push_back(e);
    }
    double scale = 0.0;
    for (const Edge& e : edges) scale = std::max(scale, std::hypot(e.offset.x, e.offset.y));
    for (const Edge& root : edges) {
      if (placed.count(root.follower) != 0) continue;
      placed[root.follower] = Vec2{0.0, 0.0};
      std::vector<int> queue{root.follower};
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const int u = queue[q];
        const Vec2 pu = placed[u];
        for (const std::size_t ei : at[u]) {
          const Edge& e = edges[ei];
          const int v = e.follower == u ? e.neighbour : e.follower;
          if (placed.count(v) != 0) continue;
          // p_follower = p_neighbour + offset
          placed[v] = e.follower == v ? Vec2{pu.x + e.offset.x, pu.y + e.offset.y} : Vec2{pu.x - e.offset.x, pu.y - e.offset.y};
          queue.push_back(v);
        }
      }
    }
    const Edge* worst = nullptr;
    double miss = 0.0;
    for (const Edge& e : edges) {
      const Vec2 pf = placed[e.follower], pn = placed[e.neighbour];
      const double m = std::hypot(pf.x - pn.x - e.offset.x, pf.y - pn.y - e.offset.y);
      if (m > miss) {
        miss = m;
        worst = &e;
      }
    }
    if (worst == nullptr || miss <= 1e-9 * std::max(1.0, scale)) continue;
    const auto& entry = *ctx.registry->formations.find(sc.follower_of(worst->follower)->law.type);
    std::string option = "law";
    for (const ParamInfo& p : entry.params)
      if ((p.roles & kRoleDisplacementSetpoint) != 0) option = p.name;
    warnings->push_back(r.issue(
        child_key(ctx.law_key[static_cast<std::size_t>(worst->follower)], option), ErrorKind::infeasible,
        "the displacement set-points of " + (team.name.empty() ? std::string("the formation") : "team '" + team.name + "'") +
            " are inconsistent: no formation meets them all. Placed along " +
            "the others, robot '" + robot_name(sc, worst->follower) + "'s offset [" + num(worst->offset.x) + ", " +
            num(worst->offset.y) + "] m from '" + robot_name(sc, worst->neighbour) + "' misses by " + num(miss) +
            " m (around a cycle the offsets must sum to zero; two robots that keep offsets to each other keep opposite ones): "
            "the law settles where the squared errors' sum is least, and its errors do not decay to zero"));
  }
}

void check_start(YamlReader& r, const Scenario& sc, const CheckContext& ctx, std::vector<ScenarioIssue>* warnings) {
  const int n = static_cast<int>(sc.robots.size());
  // Spatial indexes of the obstacles' covering circles and of the robots'
  // footprints: each robot is checked against what is near it only.
  std::vector<Circle> obstacle_circles, footprints;
  obstacle_circles.reserve(sc.world.obstacles.size());
  for (const Obstacle& o : sc.world.obstacles) obstacle_circles.push_back(bounding_circle(o));
  for (const RobotSpec& a : sc.robots) footprints.push_back({{a.initial_pose.x, a.initial_pose.y}, a.radius});
  const DiscIndex obstacles(obstacle_circles), robots(footprints);
  const std::string touching = " (footprints whose clearance is at most " + num(kTouchingClearance) + " m touch)";
  for (int i = 0; i < n; ++i) {
    const RobotSpec& a = sc.robots[static_cast<std::size_t>(i)];
    const Vec2 pa{a.initial_pose.x, a.initial_pose.y};
    for (int k : obstacles.near(pa, a.radius + kTouchingClearance)) {
      const Obstacle& o = sc.world.obstacles[static_cast<std::size_t>(k)];
      if (surface_distance(o, pa) <= a.radius + kTouchingClearance)
        r.error(robot_key(ctx, i), ErrorKind::infeasible,
                "robot '" + a.name + "' starts overlapping obstacle '" + o.name + "'" +
                    (o.motion ? " (where it is at t = 0)" : "") +
                    (ctx.on_setpoints[static_cast<std::size_t>(i)] ? " (placed on its set-points)" : ""));
    }
    // Footprints that overlap or touch are refused; closer than the safety
    // distance is a warning. Index j < i: each pair once, named by the later robot.
    for (int j : robots.near(pa, a.radius + kSafetyMargin)) {
      if (j >= i) break;
      const RobotSpec& b = sc.robots[static_cast<std::size_t>(j)];
      const double gap = norm(pa - Vec2{b.initial_pose.x, b.initial_pose.y});
      const double clearance = gap - (a.radius + b.radius);  // footprint to footprint [m]
      const FollowerConfig* f = sc.follower_of(i);
      // Placed by its set-points: they are what to change.
      const bool placed = ctx.on_setpoints[static_cast<std::size_t>(i)] && f != nullptr && sc.team_of(i) == sc.team_of(j);
      std::string key = robot_key(ctx, i);
      if (placed) {
        const std::vector<int>& leaders = f->leaders;
        key = setpoint_key(sc, ctx, i, std::find(leaders.begin(), leaders.end(), j) != leaders.end() ? j : leaders.front());
      }
      if (clearance > kTouchingClearance) {
        if (warnings != nullptr && clearance < kSafetyMargin)
          warnings->push_back(r.issue(key, ErrorKind::infeasible,
                                      "robots '" + a.name + "' and '" + b.name + "' start " + num(clearance) +
                                          " m apart, footprint to footprint" + (placed ? " (placed on the set-points)" : "") +
                                          ", closer than the safety margin " + num(kSafetyMargin) +
                                          " m: they may touch as soon as they move"));
        continue;
      }
      if (placed) {
        r.error(key, ErrorKind::infeasible,
                "the set-points put robot '" + a.name + "'s footprint on robot '" + b.name + "'s: placed on them, its centre is " +
                    num(gap) + " m from '" + b.name + "'s, against the sum of their radii " + num(a.radius + b.radius) +
                    " m: clearance " + num(clearance) + " m" + touching);
      } else {
        r.error(key, ErrorKind::infeasible,
                "robot '" + a.name + "' starts overlapping robot '" + b.name + "': clearance " + num(clearance) + " m" + touching);
      }
    }
  }
  for (std::size_t k = 0; k < sc.teams.size(); ++k) {
    const TeamConfig& team = sc.teams[k];
    if (!team.target) continue;
    // A moving obstacle over the target moves on: only the static ones make it unreachable.
    for (const Obstacle& o : sc.world.obstacles) {
      if (!o.motion && surface_distance(o, *team.target) <= 0.0)
        r.error(ctx.teams[k].target_key, ErrorKind::infeasible, "the target lies inside obstacle '" + o.name + "'");
    }
  }
}

namespace {

constexpr const char* kSampledLoop =
    "with the command held over a step the error obeys e_{k+1} = (1 - k dt) e_k, which decays without overshoot "
    "up to k dt = 1 (dead-beat), oscillates for k dt > 1 and diverges for k dt > 2: lower the gain or simulation.dt";

void check_rate(YamlReader& r, const std::string& key, const std::string& what, double rate, double dt) {
  if (rate * dt <= 1.0) return;
  r.error(key, ErrorKind::out_of_range,
          what + " times dt = " + num(rate) + " 1/s * " + num(dt) + " s = " + num(rate * dt) + " must be <= 1: " + kSampledLoop);
}

}  // namespace

/// Every decay rate [1/s] among `params` (declared with kRoleDecayRate; values `values`) against dt.
void check_rates(YamlReader& r, const std::string& key, const std::vector<ParamInfo>& params, const ParamValues& values,
                 double dt) {
  for (const ParamInfo& p : params) {
    if (p.kind != ParamKind::real || (p.roles & kRoleDecayRate) == 0) continue;
    const auto it = values.find(p.name);
    if (it == values.end() || !std::holds_alternative<double>(it->second)) continue;
    const double k = std::get<double>(it->second);
    check_rate(r, child_key(key, p.name), p.name, k, dt);
  }
}

void check_gains(YamlReader& r, const Scenario& sc, const CheckContext& ctx) {
  const double dt = sc.simulation.dt;
  const StrategyRegistry& reg = *ctx.registry;
  std::set<std::string> checked;  // a default shared by several teams or robots is reported once
  for (std::size_t k = 0; k < sc.teams.size(); ++k) {
    const TeamConfig& team = sc.teams[k];
    const TeamCheck& tc = ctx.teams[k];
    // The leader's tracking law: its rates [1/s] (Kanayama's k1: e1' = -k1 e1).
    // Gains per metre (Kanayama's k2, k3) act through v_r, which changes over
    // a run and is zero where the lateral error has no dynamics; they are not
    // bounded here.
    const std::string tracking_key = child_key(tc.leader_key, "tracking");
    if (const auto* tracker = reg.trackers.find(team.tracking.type); tracker && checked.insert(tracking_key).second)
      check_rates(r, tracking_key, tracker->params, team.tracking.params, dt);
    // The formation laws: a preset's own gains, or each follower's law.
    if (tc.preset) {
      if (checked.insert(tc.preset_key).second) check_rates(r, tc.preset_key, tc.preset_params, tc.preset_values, dt);
      continue;
    }
    for (const FollowerConfig& f : team.followers) {
      const std::string& key = ctx.law_key[static_cast<std::size_t>(f.robot)];
      if (const auto* law = reg.formations.find(f.law.type); law && checked.insert(key).second)
        check_rates(r, key, law->params, f.law.params, dt);
    }
  }
  // Safety filters' rates (the barrier gain: B' >= -gamma B).
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const StrategyConfig& filter = sc.robots[i].safety_filter;
    if (filter.type.empty() || !checked.insert(ctx.filter_key[i]).second) continue;
    if (const auto* entry = reg.filters.find(filter.type)) check_rates(r, ctx.filter_key[i], entry->params, filter.params, dt);
  }
}

void check_reference_setup(YamlReader& r, const Scenario& sc, const CheckContext& ctx,
                           std::vector<ScenarioIssue>* warnings) {
  // Only a reactive generator's failed set-up is a property of the scenario's
  // geometry (the limit cycle: the target inside an r_v circle). A planner's
  // (or a trajectory's) failure is a run outcome, no_path, and its set-up may
  // be a search under a time budget: it is not run here.
  for (std::size_t k = 0; k < sc.teams.size(); ++k) {
    const TeamConfig& team = sc.teams[k];
    const std::string key = child_key(ctx.teams[k].leader_key, "reference");
    const auto* entry = ctx.registry->references.find(team.reference.type);
    if (entry == nullptr) continue;
    auto generator = entry->create(team.reference.params);
    const GeneratorSpecs specs = generator->specs();
    if (!specs.reactive || !specs.can_fail || specs.plans_ahead) continue;
    if (specs.needs_target && !team.target) continue;
    const World world = team_world(sc, k);
    PlanningProblem problem = planning_problem(sc, k);
    problem.world = &world;
    const SetupResult setup = generator->setup(problem);
    if (!setup.ok) {
      r.error(key, ErrorKind::infeasible,
              setup.message + " (formation radius r_r = " + num(problem.formation_radius) + " m at the start)");
      continue;
    }
    // The generator's own checks of the start against its set-up (the
    // limit cycle's: its r_v circles against the obstacles).
    if (!entry->check_start) continue;
    const StartCheckContext context{&world, &problem, &setup};
    for (const StrategyProblem& p : entry->check_start(team.reference.params, context)) {
      const std::string at = p.key.empty() ? key : child_key(key, p.key);
      if (!p.warning)
        r.error(at, ErrorKind::infeasible, p.reason);
      else if (warnings != nullptr)
        warnings->push_back(r.issue(at, ErrorKind::infeasible, p.reason));
    }
  }
}

}  // namespace lcform::detail
