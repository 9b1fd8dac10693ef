// summary.json: outcome, figures and provenance of one run. Schema version 1.
// Non-finite numbers (an infinite clearance when there is nothing to clear)
// are written as null, never as NaN.

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "lcform/core/occupancy_map.hpp"
#include "lcform/experiments/provenance.hpp"
#include "lcform/experiments/run.hpp"

namespace lcform::experiments {

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

/// A figure that may not have been measured: null when absent.
nlohmann::json number(const std::optional<double>& v, double scale = 1.0) {
  return v ? number(scale * *v) : nlohmann::json(nullptr);
}

nlohmann::json point(Vec2 p) { return nlohmann::json::array({p.x, p.y}); }

}  // namespace

std::string summary_json(const RunResult& run) {
  const Scenario& sc = run.simulator->scenario();
  const RunSummary& s = run.summary;
  nlohmann::json j;
  j["schema_version"] = 1;
  j["scenario"] = {{"name", sc.name}, {"description", sc.description}, {"source", sc.source}, {"hash", run.scenario_hash}};

  nlohmann::json outcome;
  outcome["status"] = std::string(to_string(s.status));
  outcome["reason"] = s.reason;
  // For status collision: what would have ended the run without it (else null).
  outcome["end_without_collision"] = s.status == RunStatus::collision && s.end_without_collision != RunStatus::running
                                         ? nlohmann::json(std::string(to_string(s.end_without_collision)))
                                         : nlohmann::json(nullptr);
  outcome["time_to_target"] = s.time_to_target ? nlohmann::json(*s.time_to_target) : nlohmann::json(nullptr);
  outcome["end_time"] = s.end_time;
  outcome["steps"] = s.steps;
  outcome["leader_path_length"] = s.robots.empty() ? nlohmann::json(nullptr) : number(s.robots[0].path_length);
  j["outcome"] = outcome;

  // teams: each formation's own outcome; outcome.status is `reached` only when
  // every team reached its target, else the worst team's status in the order
  // invalid, no_path, collision, stuck, timeout, completed (worse_status).
  j["teams"] = nlohmann::json::array();
  for (std::size_t k = 0; k < s.teams.size() && k < sc.teams.size(); ++k) {
    const TeamSummary& t = s.teams[k];
    const TeamConfig& tc = sc.teams[k];
    nlohmann::json robots = nlohmann::json::array();
    for (int i = tc.first_robot; i < tc.first_robot + tc.num_robots; ++i) robots.push_back(sc.robots[static_cast<std::size_t>(i)].name);
    j["teams"].push_back(
        {{"name", t.name},
         {"robots", robots},
         {"leader", sc.robots[static_cast<std::size_t>(tc.leader())].name},
         {"target", tc.target ? point(*tc.target) : nlohmann::json(nullptr)},
         {"arrival_radius", tc.arrival_radius},
         {"status", std::string(to_string(t.status))},
         {"reason", t.reason},
         {"end_without_collision", t.status == RunStatus::collision && t.end_without_collision != RunStatus::running
                                       ? nlohmann::json(std::string(to_string(t.end_without_collision)))
                                       : nlohmann::json(nullptr)},
         {"time_to_target", t.time_to_target ? nlohmann::json(*t.time_to_target) : nlohmann::json(nullptr)},
         {"first_collision_time", t.first_collision_time ? nlohmann::json(*t.first_collision_time) : nlohmann::json(nullptr)},
         {"leader_path_length", number(t.leader_path_length)},
         {"tracking", {{"rms_position_error", number(t.tracking.rms_position_error)},
                       {"max_position_error", number(t.tracking.max_position_error)},
                       {"rms_heading_error", number(t.tracking.rms_heading_error)},
                       {"settled_samples", t.tracking.settled_samples}}}});
  }

  nlohmann::json world;
  world["target"] = sc.world.target ? point(*sc.world.target) : nlohmann::json(nullptr);
  world["arrival_radius"] = sc.world.arrival_radius;
  world["obstacles"] = nlohmann::json::array();
  const auto& avoidance = run.simulator->setup_result().avoidance_radius;
  for (std::size_t i = 0; i < sc.world.obstacles.size(); ++i) {
    const Obstacle& o = sc.world.obstacles[i];
    const Circle c = bounding_circle(o);
    // center and radius: the shape itself for a disc, its covering circle otherwise;
    // points: the vertices (counter-clockwise) of a box or polygon.
    nlohmann::json entry = {{"name", o.name},
                            {"type", shape_name(o.shape)},
                            {"center", point(c.center)},
                            {"radius", c.radius},
                            {"avoidance_radius", i < avoidance.size() ? number(avoidance[i]) : nlohmann::json(nullptr)}};
    std::vector<Vec2> vertices;
    if (const auto* b = std::get_if<Box>(&o.shape)) vertices = box_corners(*b);
    if (const auto* p = std::get_if<Polygon>(&o.shape)) vertices = p->vertices;
    if (!vertices.empty()) {
      entry["points"] = nlohmann::json::array();
      for (const Vec2& v : vertices) entry["points"].push_back(point(v));
    }
    if (o.motion) {
      // A moving obstacle: its shape is given where it is at t = 0; obstacles.csv has where it went.
      entry["motion"] = {{"type", motion_name(*o.motion)}, {"max_speed", motion_peak_speed(*o.motion)}};
    } else {
      entry["motion"] = nullptr;
    }
    world["obstacles"].push_back(entry);
  }
  // world.map: the map whose boxes are obstacles[first_obstacle..], and map.png (its cells) beside this file.
  if (const auto& map = sc.world.map) {
    world["map"] = {{"file", map->yaml_path},
                    {"image", "map.png"},
                    {"source_image", map->image_path},
                    {"width", map->width},
                    {"height", map->height},
                    {"resolution", map->resolution},
                    {"origin", nlohmann::json::array({map->origin.x, map->origin.y, map->origin.theta})},
                    {"first_obstacle", sc.world.map_first_obstacle},
                    {"boxes", map->boxes.size()}};
  } else {
    world["map"] = nullptr;
  }
  // The circles the reference generator really keeps out of (the limit
  // cycle: one r_v circle per covering disc of each obstacle).
  world["avoidance_circles"] = nlohmann::json::array();
  for (const AvoidanceCircle& c : run.simulator->setup_result().avoidance_circles)
    world["avoidance_circles"].push_back({{"obstacle", sc.world.obstacles.at(static_cast<std::size_t>(c.obstacle)).name},
                                          {"center", point(c.center)},
                                          {"radius", c.radius},
                                          {"r_v", c.path_radius}});
  j["world"] = world;

  j["robots"] = nlohmann::json::array();
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const RobotSpec& r = sc.robots[i];
    const RobotMetrics& m = s.robots[i];
    auto name_of = [&](int index) { return index >= 0 ? nlohmann::json(sc.robots[static_cast<std::size_t>(index)].name) : nlohmann::json(nullptr); };
    j["robots"].push_back({{"name", r.name},
                           {"radius", r.radius},
                           {"head_offset", r.head_offset},
                           {"path_length", m.path_length},
                           {"min_obstacle_clearance", number(m.min_obstacle_clearance)},
                           {"min_obstacle", m.min_obstacle >= 0 ? nlohmann::json(sc.world.obstacles[static_cast<std::size_t>(m.min_obstacle)].name) : nlohmann::json(nullptr)},
                           {"min_obstacle_time", m.min_obstacle >= 0 ? nlohmann::json(m.min_obstacle_time) : nlohmann::json(nullptr)},
                           {"min_robot_clearance", number(m.min_robot_clearance)},
                           {"min_robot", name_of(m.min_robot)},
                           {"min_robot_time", m.min_robot >= 0 ? nlohmann::json(m.min_robot_time) : nlohmann::json(nullptr)},
                           {"limited_steps", m.limited_steps},
                           {"singular_steps", m.singular_steps},
                           {"team", sc.teams[static_cast<std::size_t>(sc.team_of(static_cast<int>(i)))].name},
                           {"safety_filter", r.safety_filter.type.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.safety_filter.type)},
                           {"filter_steps", m.filter_steps},
                           {"filter_infeasible_steps", m.filter_infeasible_steps},
                           {"min_filter_margin", r.safety_filter.type.empty() ? nlohmann::json(nullptr) : number(m.min_filter_margin)}});
  }

  // safety: from the FCL safety monitor, the same for every method.
  const SafetyMetrics& safety = s.safety;
  auto robot_name = [&](int index) {
    return index >= 0 ? nlohmann::json(sc.robots[static_cast<std::size_t>(index)].name) : nlohmann::json(nullptr);
  };
  auto obstacle_name = [&](int index) {
    return index >= 0 ? nlohmann::json(sc.world.obstacles[static_cast<std::size_t>(index)].name) : nlohmann::json(nullptr);
  };
  auto optional_time = [](const std::optional<double>& t) { return t ? nlohmann::json(*t) : nlohmann::json(nullptr); };
  nlohmann::json safety_json;
  safety_json["measured"] = safety.measured;
  safety_json["stop_on_collision"] = sc.simulation.stop_on_collision;
  safety_json["min_obstacle_clearance"] = {{"clearance", number(safety.min_obstacle_clearance)},
                                           {"robot", robot_name(safety.min_obstacle_robot)},
                                           {"obstacle", obstacle_name(safety.min_obstacle)},
                                           {"time", safety.min_obstacle >= 0 ? nlohmann::json(safety.min_obstacle_time) : nlohmann::json(nullptr)}};
  safety_json["min_robot_clearance"] = {
      {"clearance", number(safety.min_robot_clearance)},
      {"robots", safety.min_robot_pair[0] >= 0
                     ? nlohmann::json::array({robot_name(safety.min_robot_pair[0]), robot_name(safety.min_robot_pair[1])})
                     : nlohmann::json(nullptr)},
      {"time", safety.min_robot_pair[0] >= 0 ? nlohmann::json(safety.min_robot_time) : nlohmann::json(nullptr)}};
  safety_json["collision_steps"] = safety.collision_steps;
  safety_json["swept_collision_steps"] = safety.swept_collision_steps;
  safety_json["first_collision_time"] = optional_time(safety.first_collision_time);
  safety_json["first_collision_robot"] = robot_name(safety.first_collision_robot);
  safety_json["robots"] = nlohmann::json::array();
  for (std::size_t i = 0; i < sc.robots.size() && i < s.robots.size(); ++i) {
    const RobotMetrics& m = s.robots[i];
    safety_json["robots"].push_back(
        {{"name", sc.robots[i].name},
         {"min_obstacle_clearance", number(m.min_obstacle_clearance)},
         {"min_obstacle", obstacle_name(m.min_obstacle)},
         {"min_obstacle_time", m.min_obstacle >= 0 ? nlohmann::json(m.min_obstacle_time) : nlohmann::json(nullptr)},
         {"min_robot_clearance", number(m.min_robot_clearance)},
         {"min_robot", robot_name(m.min_robot)},
         {"min_robot_time", m.min_robot >= 0 ? nlohmann::json(m.min_robot_time) : nlohmann::json(nullptr)},
         {"collision_steps", m.collision_steps},
         {"swept_collision_steps", m.swept_collision_steps},
         {"first_collision_time", optional_time(m.first_collision_time)}});
  }
  j["safety"] = safety_json;

  // Errors after the settling time: null when no frame came after it (never 0).
  const auto& final_tracking = s.tracking.final_error;
  j["tracking"] = {{"settling_time", s.settling_time},
                   {"settled_samples", s.tracking.settled_samples},
                   {"rms_position_error", number(s.tracking.rms_position_error)},
                   {"max_position_error", number(s.tracking.max_position_error)},
                   {"rms_heading_error", number(s.tracking.rms_heading_error)},
                   {"final", final_tracking ? nlohmann::json{{"e1", number(final_tracking->e1)},
                                                             {"e2", number(final_tracking->e2)},
                                                             {"e3", number(final_tracking->e3)}}
                                            : nlohmann::json(nullptr)}};

  j["formation"] = nlohmann::json::array();
  for (const ConstraintMetrics& c : s.constraints) {
    const bool bearing = c.label.kind == ConstraintKind::bearing;
    nlohmann::json e = {{"follower", sc.robots[static_cast<std::size_t>(c.label.follower)].name},
                        {"leader", sc.robots[static_cast<std::size_t>(c.label.leader)].name},
                        {"kind", std::string(to_string(c.label.kind))},
                        {"unit", bearing ? "rad" : "m"},
                        {"setpoint", number(c.setpoint)},
                        {"rms_error", number(c.rms_error)},
                        {"max_error", number(c.max_error)},
                        {"final_error", number(c.final_error)}};
    if (bearing) {
      e["setpoint_deg"] = number(rad_to_deg(c.setpoint));
      e["max_error_deg"] = number(c.max_error, rad_to_deg(1.0));
    }
    j["formation"].push_back(e);
  }
  j["counts"] = {{"singular_steps", s.singular_steps},
                 {"limited_steps", s.limited_steps},
                 {"filter_steps", s.filter_steps},
                 {"filter_infeasible_steps", s.filter_infeasible_steps}};

  // faults: what the faults in the loop did (README "Faults"); constraints of a
  // follower that dropped out or fell back leave the metrics at formation[].ended.
  for (std::size_t c = 0; c < s.constraints.size(); ++c) {
    j["formation"][c]["ended"] = s.constraints[c].ended ? nlohmann::json(*s.constraints[c].ended) : nlohmann::json(nullptr);
    // When a formation schedule's change brought it in (null: held from the start).
    j["formation"][c]["started"] = s.constraints[c].started ? nlohmann::json(*s.constraints[c].started) : nlohmann::json(nullptr);
  }
  nlohmann::json faults;
  faults["active"] = s.faults.active;
  faults["fault_steps"] = nlohmann::json::object();
  for (std::size_t i = 0; i < sc.robots.size() && i < s.faults.fault_steps.size(); ++i)
    faults["fault_steps"][sc.robots[i].name] = s.faults.fault_steps[i];
  faults["dropouts"] = nlohmann::json::array();
  for (const DropoutEvent& d : s.faults.dropouts)
    faults["dropouts"].push_back({{"robot", robot_name(d.robot)}, {"time", d.time}, {"mode", d.mode == Availability::left ? "leave" : "stop"}});
  faults["fallbacks"] = nlohmann::json::array();
  for (const FallbackMetrics& f : s.faults.fallbacks)
    faults["fallbacks"].push_back({{"robot", robot_name(f.event.follower)},
                                   {"lost", robot_name(f.event.lost)},
                                   {"leader", robot_name(f.event.leader)},
                                   {"time", f.event.time},
                                   {"law", s.faults.fallback_law},
                                   {"l", f.event.l},
                                   {"psi_deg", rad_to_deg(f.event.psi)},
                                   {"rms_l_error", number(f.rms_l_error)},
                                   {"max_l_error", number(f.max_l_error)},
                                   {"rms_psi_error_deg", number(f.rms_psi_error, rad_to_deg(1.0))},
                                   {"max_psi_error_deg", number(f.max_psi_error, rad_to_deg(1.0))}});
  j["faults"] = faults;
  // handovers: every leader hand-over (README "Leader hand-over"), and every
  // rewiring with its time and cause (the new leader; each follower that lost
  // its leader and keeps its start (l, psi) to another robot since; each
  // follower a formation schedule's change gave a new law and leaders); with
  // dropouts or a schedule that changes a graph.
  const bool dropouts = run.simulator->has_faults() && !s.faults.dropouts.empty();
  bool graphs = false;
  for (const TeamConfig& team : sc.teams)
    for (const FormationChange& c : team.schedule) graphs = graphs || !c.followers.empty();
  if (dropouts || graphs) {
    nlohmann::json handovers = nlohmann::json::array();
    nlohmann::json rewirings = nlohmann::json::array();
    for (const HandoverEvent& e : run.simulator->handover_events()) {
      handovers.push_back({{"team", sc.teams[static_cast<std::size_t>(e.team)].name},
                           {"time", e.time},
                           {"from", robot_name(e.from)},
                           {"to", robot_name(e.to)},
                           {"reference_restarted", e.reference_moved},
                           {"reference_jump", e.jump}});
      rewirings.push_back({{"time", e.time}, {"robot", robot_name(e.to)}, {"from", robot_name(e.from)}, {"to", "lead"},
                           {"cause", "handover"}});
    }
    for (const FallbackEvent& f : run.simulator->fallback_events())
      rewirings.push_back({{"time", f.time}, {"robot", robot_name(f.follower)}, {"from", robot_name(f.lost)}, {"to", robot_name(f.leader)},
                           {"cause", "fallback"}});
    for (const GraphChangeEvent& g : run.simulator->graph_changes()) {
      const FormationChange& c = sc.teams[static_cast<std::size_t>(g.team)].schedule[static_cast<std::size_t>(g.change)];
      const auto entry = std::find_if(c.followers.begin(), c.followers.end(), [&](const FollowerConfig& f) { return f.robot == g.follower; });
      nlohmann::json leaders = nlohmann::json::array();
      for (int l : entry->leaders) leaders.push_back(robot_name(l));
      rewirings.push_back({{"time", g.time}, {"robot", robot_name(g.follower)}, {"from", robot_name(g.from)}, {"to", robot_name(g.to)},
                           {"cause", "formation_change"}, {"change", g.change}, {"law", entry->law.type}, {"leaders", leaders}});
    }
    std::stable_sort(rewirings.begin(), rewirings.end(),
                     [](const nlohmann::json& a, const nlohmann::json& b) { return a["time"].get<double>() < b["time"].get<double>(); });
    j["handovers"] = handovers;
    j["rewirings"] = rewirings;
  }
  // formation_changes: every change of a formation schedule that fired (README
  // "Formation schedules"); only for scenarios with a schedule.
  bool scheduled = false;
  for (const TeamConfig& team : sc.teams) scheduled = scheduled || !team.schedule.empty();
  if (scheduled) {
    nlohmann::json changes = nlohmann::json::array();
    for (const FormationChangeEvent& e : run.simulator->formation_changes()) {
      const TeamConfig& team = sc.teams[static_cast<std::size_t>(e.team)];
      const FormationChange& c = team.schedule[static_cast<std::size_t>(e.change)];
      nlohmann::json setpoints = nlohmann::json::object();
      for (const FollowerSetpoints& g : c.given) {
        nlohmann::json values = nlohmann::json::object();
        for (const auto& [name, value] : g.values)
          if (std::holds_alternative<double>(value)) {
            values[name] = std::get<double>(value);
          } else if (std::holds_alternative<std::vector<Vec2>>(value)) {  // a displacement list (consensus offsets)
            nlohmann::json points = nlohmann::json::array();
            for (const Vec2& q : std::get<std::vector<Vec2>>(value)) points.push_back({q.x, q.y});
            values[name] = points;
          }
        setpoints[robot_name(g.follower)] = values;
      }
      // A new graph: each follower it gives a law, with its leaders and the law's set-points (as the resolved file gives them).
      nlohmann::json followers = nlohmann::json::array();
      for (const FollowerConfig& f : c.followers) {
        nlohmann::json leaders = nlohmann::json::array();
        for (int l : f.leaders) leaders.push_back(robot_name(l));
        followers.push_back({{"robot", robot_name(f.robot)}, {"leaders", leaders}, {"law", f.law.type}});
      }
      changes.push_back({{"team", team.name},
                         {"change", e.change},
                         {"trigger", to_string(c.trigger)},
                         {"time", e.time},
                         {"transition_time", e.duration},
                         {"setpoints", setpoints},
                         {"followers", followers}});
    }
    j["formation_changes"] = changes;
  }
  // string_stability: per team, the peaks and ratios along a chain-like graph
  // (core/include/lcform/core/string_stability.hpp); a team that is not
  // chain-like says why and has no figures.
  j["string_stability"] = nlohmann::json::array();
  for (const StringStabilityTeam& t : s.string_stability) {
    auto ratios = [&](const RatioSummary& r) -> nlohmann::json {
      if (!t.chain_like) return nullptr;
      return {{"max", number(r.max)},
              {"max_robot", robot_name(r.max_robot)},
              {"links", r.links},
              {"geometric_mean", number(r.geometric_mean)},
              {"geometric_mean_links", r.geometric_mean_links}};
    };
    nlohmann::json robots = nlohmann::json::array();
    for (const StringStabilityRobot& r : t.robots)
      robots.push_back({{"robot", robot_name(r.robot)},
                        {"predecessor", robot_name(r.predecessor)},
                        {"depth", r.depth},
                        {"error", r.predecessor < 0 ? "tracking_position" : "formation"},
                        {"peak_error", number(r.peak_error)},
                        {"peak_error_time", number(r.peak_error_time)},
                        {"error_ratio", number(r.error_ratio)},
                        {"peak_yaw_rate", number(r.peak_yaw_rate)},
                        {"peak_yaw_rate_time", number(r.peak_yaw_rate_time)},
                        {"yaw_rate_ratio", number(r.yaw_rate_ratio)},
                        {"ended", number(r.ended)}});
    j["string_stability"].push_back(
        {{"team", sc.teams[static_cast<std::size_t>(t.team)].name},
         {"chain_like", t.chain_like},
         {"graph", t.chain_like ? nlohmann::json(t.branched ? "tree" : "chain") : nlohmann::json(nullptr)},
         {"reason", t.chain_like ? nlohmann::json(nullptr) : nlohmann::json(t.reason)},
         {"from", t.from},
         {"robots", robots},
         {"error_ratio", ratios(t.error_ratio)},
         {"yaw_rate_ratio", ratios(t.yaw_rate_ratio)}});
  }
  j["timing"] = {{"wall_time", s.wall_time},
                 {"mean_step_time", s.mean_step_time},
                 {"max_step_time", s.max_step_time},
                 {"planning_time", s.planning_time}};
  j["provenance"] = provenance_json();
  j["provenance"]["seed"] = sc.seed;
  j["provenance"]["scenario_hash"] = run.scenario_hash;
  // FNV-1a 64 of the recorded poses and applied commands (run.hpp, trajectory_hash).
  j["provenance"]["trajectory_hash"] = run.trajectory_hash;
  // Names are the user's text: a byte that is not UTF-8 is written as U+FFFD
  // rather than failing the whole file.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace lcform::experiments
