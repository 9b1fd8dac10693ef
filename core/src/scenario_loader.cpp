// Reads a scenario file: the format (README.md, "Scenario format"), its
// defaults and its validation. Strategies are read generically from their
// declared parameters, so a new strategy plugs in without touching this file.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "lcform/core/divergence.hpp"
#include "lcform/core/moving_world.hpp"
#include "lcform/core/occupancy_map.hpp"
#include "lcform/core/polygon.hpp"
#include "lcform/core/run_size.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/yaml_reader.hpp"
#include "formation_graph.hpp"
#include "formation_schedule_reader.hpp"
#include "occupancy_map_reader.hpp"
#include "scenario_checks.hpp"
#include "strategy_reader.hpp"

namespace lcform {

namespace {

using detail::check_strategy;
using detail::read_params;
using detail::read_strategy;

// `plugins:` is read by the program before the file (lcform::experiments::declared_plugins).
const std::vector<std::string> kTopKeys = {"name",   "description",    "seed",   "simulation", "world",
                                           "robots", "robot_defaults", "leader", "formation", "faults",
                                           "plugins", "teams", "formation_schedule"};
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Positions within +-kMaxCoordinate, lengths in (0, kMaxCoordinate] [m] (README "Caps").
const Range kCoordinate = Range::closed(-kMaxCoordinate, kMaxCoordinate);
const Range kLength = {0.0, kMaxCoordinate, true, false};
// An obstacle's speed [m/s]: at most the physical envelope of a run (divergence.hpp).
const Range kObstacleSpeed = {0.0, kDivergenceSpeed, true, false};
// Teams in one file (README "Caps"): each has at least one robot, so kMaxRobots bounds them too.
constexpr std::size_t kMaxTeams = 1000;
// Points of a polygon or of an obstacle's path.
constexpr std::size_t kMaxPoints = 10000;

/// Empty if `name` may name a robot or a team: not empty or blank, no control
/// characters (it is printed in messages and written into CSV and JSON,
/// where it is quoted by each format's rules). Else why not.
std::string name_problem(const std::string& name, const char* what) {
  const std::string w(what);
  if (name.find_first_not_of(" \t") == std::string::npos) return "a " + w + "'s name must not be empty or blank";
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f) return "a " + w + "'s name must not hold control characters (newlines, tabs, ...)";
  if (name.size() > 200) return "a " + w + "'s name has at most 200 characters";
  return {};
}
const std::vector<std::string> kRobotBodyKeys = {"radius", "head_offset", "wheel_separation", "limits", "safety_filter"};
const std::vector<std::string> kTeamKeys = {"name", "robots", "leader", "formation", "target", "arrival_radius",
                                            "formation_schedule"};
const std::vector<std::string> kLimitKeys = {"v_max", "omega_max", "accel_max", "angular_accel_max",
                                             "wheel_speed_max"};


/// `node` if the file has it, else an undefined node (a missing key's node
/// cannot be kept: yaml-cpp's reset() refuses it).
YAML::Node kept(const YAML::Node& node) { return node ? node : YAML::Node(YAML::NodeType::Undefined); }

/// A robot as read, before followers placed on set-points get their pose.
struct RobotDraft {
  RobotSpec spec;
  std::string key;         // `robots[i]`, or `teams[k].robots[i]`
  std::string filter_key;  // where its safety filter is given (empty: none)
  bool on_setpoints = false;
  bool mirror = false;
  bool has_pose = false;
  YAML::Node node;
};

class Loader {
 public:
  Loader(YamlReader& reader, const StrategyRegistry& registry, std::set<std::string> overridden, std::string file_name)
      : r_(reader), registry_(registry), overridden_(std::move(overridden)), file_name_(std::move(file_name)) {}

  Scenario load(const YAML::Node& root, const LoadOptions& options);

 private:
  /// Where the team being read comes from in the file: its keys' prefix
  /// ("" for a single-formation file, else `teams[k].`), and the nodes of its
  /// leader and formation (its own, or the file's defaults at the top level).
  struct TeamSource {
    std::string prefix;
    YAML::Node node;           // the team's map (teams form), else undefined
    YAML::Node leader;         // the leader: map that applies to it
    std::string leader_key;    // its key: `leader` or `teams[k].leader`
    YAML::Node formation;
    std::string formation_key;
    bool formation_is_preset = false;
  };

  void read_simulation(const YAML::Node& node);
  void read_world(const YAML::Node& node, bool teams);
  void read_map(const YAML::Node& node);
  std::optional<Obstacle> read_obstacle(const YAML::Node& node, const std::string& key, std::size_t index);
  std::optional<ObstacleMotion> read_motion(const YAML::Node& node, const std::string& key);
  void read_body(const YAML::Node& node, const std::string& key, RobotSpec* spec, std::string* filter_key);
  void read_robots(const YAML::Node& node, const std::string& key);
  void read_teams(const YAML::Node& root);
  void read_leader(std::size_t team);
  void read_formation(std::size_t team);
  void read_followers(std::size_t team, const YAML::Node& node, const std::string& key);
  void read_preset(std::size_t team, const YAML::Node& node, const std::string& key);
  std::optional<int> robot_index(std::size_t team, const YAML::Node& node, const std::string& key);
  bool check_graph(std::size_t team, const std::vector<std::string>& names, std::vector<int>* entry_of);
  void place_and_check(std::vector<ScenarioIssue>* warnings);
  void run_strategy_checks(const YAML::Node& root);
  void check_arrival();
  void check_size(const LoadOptions& options);

  YamlReader& r_;
  const StrategyRegistry& registry_;
  std::set<std::string> overridden_;
  std::string file_name_;  // the scenario file: world.map is relative to it
  Scenario sc_;
  RobotSpec defaults_;             // robot_defaults
  std::string default_filter_key_; // `robot_defaults.safety_filter` if it gives one
  std::vector<RobotDraft> drafts_;
  std::unordered_map<std::string, int> robot_of_name_;  // name -> index into drafts_ (first of a name)
  int unknown_names_ = 0;
  std::vector<TeamSource> sources_;  // per team
  detail::CheckContext checks_;  // keys of the laws, the presets' values: for the physical checks
};

void Loader::read_simulation(const YAML::Node& node) {
  SimulationConfig& sim = sc_.simulation;
  if (!node) return;
  if (!r_.check_map(node, "simulation",
                    {"dt", "duration", "integrator", "record_every", "settling_time", "string_stability_from",
                     "stop_on_collision", "stop_at_target", "stuck_window", "stuck_progress"}))
    return;
  r_.optional_number(node, "simulation", "dt", Range::positive(), &sim.dt);
  r_.optional_number(node, "simulation", "duration", Range::positive(), &sim.duration);
  r_.optional_number(node, "simulation", "settling_time", Range::non_negative(), &sim.settling_time);
  // String stability's peaks (string_stability.hpp): from this time; absent: the settling time.
  if (node["string_stability_from"]) {
    double from = -1.0;
    r_.optional_number(node, "simulation", "string_stability_from", Range::non_negative(), &from);
    if (from >= 0.0) sim.string_stability_from = from;
  }
  // Stuck check: 0 in either disables it.
  r_.optional_number(node, "simulation", "stuck_window", Range::non_negative(), &sim.stuck_window);
  r_.optional_number(node, "simulation", "stuck_progress", Range::non_negative(), &sim.stuck_progress);
  if (const YAML::Node n = node["stop_on_collision"]) {
    if (const auto v = r_.boolean(n, "simulation.stop_on_collision")) sim.stop_on_collision = *v;
  }
  if (const YAML::Node n = node["stop_at_target"]) {
    if (const auto v = r_.boolean(n, "simulation.stop_at_target")) sim.stop_at_target = *v;
  }
  if (const YAML::Node n = node["record_every"]) {
    if (const auto v = r_.integer(n, "simulation.record_every", Range::closed(1, 1e9))) sim.record_every = static_cast<int>(*v);
  }
  if (const YAML::Node n = node["integrator"]) {
    if (const auto v = r_.text(n, "simulation.integrator")) {
      if (*v == "rk4") sim.integrator = Integrator::rk4;
      else if (*v == "exact") sim.integrator = Integrator::exact;
      else r_.error("simulation.integrator", ErrorKind::out_of_range, "must be rk4 or exact, got '" + *v + "'", &n);
    }
  }
  if (sim.dt > sim.duration)
    r_.error("simulation.dt", ErrorKind::out_of_range, "the time step exceeds the duration", &node);
  if (sim.stuck_window > 0.0 && sim.stuck_window < sim.dt)
    r_.error("simulation.stuck_window", ErrorKind::out_of_range,
             "shorter than one time step: give at least dt, or 0 to disable the stuck check", &node);
  if (sim.duration / sim.dt > 5e7)
    r_.error("simulation.duration", ErrorKind::out_of_range, "more than 5e7 steps: raise dt or shorten the run", &node);
  // Metrics are taken after the settling time: one beyond the run would leave nothing to measure.
  if (sim.settling_time > sim.duration)
    r_.error("simulation.settling_time", ErrorKind::out_of_range,
             "the settling time " + num(sim.settling_time) + " s is longer than the duration " + num(sim.duration) +
                 " s: no error would ever be measured",
             &node);
  if (sim.string_stability_from && *sim.string_stability_from > sim.duration)
    r_.error("simulation.string_stability_from", ErrorKind::out_of_range,
             "string stability's peaks would start at " + num(*sim.string_stability_from) +
                 " s, after the duration " + num(sim.duration) + " s: no peak would ever be measured",
             &node);
}

void Loader::read_world(const YAML::Node& node, bool teams) {
  if (!node) {
    r_.error("world", ErrorKind::missing_key, "required: the world's target and obstacles");
    return;
  }
  if (!r_.check_map(node, "world", {"target", "arrival_radius", "obstacles", "map"})) return;
  World& w = sc_.world;
  if (const YAML::Node t = node["target"]) {
    if (teams && !t.IsNull())
      r_.error("world.target", ErrorKind::infeasible, "with `teams:` each team gives its own target (teams[k].target)", &t);
    else if (!t.IsNull())
      w.target = r_.point(t, "world.target", kCoordinate);
  }
  r_.optional_number(node, "world", "arrival_radius", kLength, &w.arrival_radius);
  const YAML::Node obstacles = node["obstacles"];
  if (obstacles && !obstacles.IsNull() && r_.check_sequence(obstacles, "world.obstacles", kMaxObstacles)) {
    w.obstacles.reserve(obstacles.size());
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const YAML::Node o = obstacles[i];
      const std::string key = index_key("world.obstacles", i);
      if (const auto obstacle = read_obstacle(o, key, i)) w.obstacles.push_back(*obstacle);
    }
  }
  if (const YAML::Node m = node["map"]; m && !m.IsNull()) read_map(m);
}

// `world.map`: a ROS map_server map file, relative to the scenario file
// (occupancy_map.hpp); its blocked cells become box obstacles after the
// scenario's own, named map_1, map_2, ...
void Loader::read_map(const YAML::Node& node) {
  const auto file = r_.text(node, "world.map");
  if (!file) return;
  namespace fs = std::filesystem;
  fs::path path(*file);
  if (path.is_relative()) path = fs::path(file_name_).parent_path() / path;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    r_.error("world.map", ErrorKind::io, "cannot open the map file " + path.string() + (fs::exists(path, ec) ? " (not a regular file)" : " (no such file)"), &node);
    return;
  }
  auto map = detail::read_map(path.string(), " (the map of " + file_name_ + ", key world.map)", &r_.issues());
  if (!map) return;
  World& w = sc_.world;
  w.map_first_obstacle = w.obstacles.size();
  if (w.obstacles.size() + map->boxes.size() > kMaxObstacles) {
    r_.error("world.map", ErrorKind::out_of_range,
             "the map gives " + std::to_string(map->boxes.size()) + " box obstacles, which with the file's " +
                 std::to_string(w.obstacles.size()) + " are more than the " + std::to_string(kMaxObstacles) + " accepted",
             &node);
    return;
  }
  for (std::size_t k = 0; k < map->boxes.size(); ++k) w.obstacles.push_back({"map_" + std::to_string(k + 1), map->boxes[k]});
  w.map = std::make_shared<const OccupancyMap>(std::move(*map));
}

std::optional<Obstacle> Loader::read_obstacle(const YAML::Node& o, const std::string& key, std::size_t index) {
  if (!o.IsMap()) {
    r_.error(key, ErrorKind::wrong_type, "expected a map: {type: circle|box|polygon, ...}", &o);
    return std::nullopt;
  }
  std::string type = "circle";
  if (const YAML::Node n = o["type"]) {
    if (const auto v = r_.text(n, child_key(key, "type"))) type = *v;
  }
  Obstacle obstacle;
  obstacle.name = "o" + std::to_string(index + 1);
  if (const YAML::Node n = o["name"]) {
    if (const auto v = r_.text(n, child_key(key, "name"))) obstacle.name = *v;
  }
  auto required_point = [&](const char* name) -> std::optional<Vec2> {
    if (const YAML::Node n = o[name]) return r_.point(n, child_key(key, name), kCoordinate);
    r_.error(child_key(key, name), ErrorKind::missing_key, "required: [x, y] in metres", &o);
    return std::nullopt;
  };
  if (type == "circle") {
    r_.check_map(o, key, {"name", "type", "center", "radius", "motion"});
    const auto center = required_point("center");
    const auto radius = r_.required_number(o, key, "radius", kLength);
    if (!center || !radius) return std::nullopt;
    obstacle.shape = Circle{*center, *radius};
  } else if (type == "box") {
    r_.check_map(o, key, {"name", "type", "center", "size", "angle", "angle_deg", "motion"});
    const auto center = required_point("center");
    const auto size = required_point("size");
    // The angle in degrees (angle_deg) or radians (angle, as the resolved file writes it).
    double angle = 0.0;
    if (o["angle"] && o["angle_deg"]) {
      r_.error(child_key(key, "angle_deg"), ErrorKind::infeasible, "give either angle (radians) or angle_deg", &o);
    } else if (o["angle_deg"]) {
      double angle_deg = 0.0;
      r_.optional_number(o, key, "angle_deg", Range::closed(-360.0, 360.0), &angle_deg);
      angle = deg_to_rad(angle_deg);
    } else {
      r_.optional_number(o, key, "angle", Range::closed(-2 * kPi, 2 * kPi), &angle);
    }
    if (!center || !size) return std::nullopt;
    if (!(size->x > 0.0) || !(size->y > 0.0)) {
      r_.error(child_key(key, "size"), ErrorKind::out_of_range, "both side lengths must be > 0", &o);
      return std::nullopt;
    }
    obstacle.shape = Box{*center, *size, angle};
  } else if (type == "polygon") {
    r_.check_map(o, key, {"name", "type", "points", "motion"});
    const YAML::Node pts = o["points"];
    if (!pts) {
      r_.error(child_key(key, "points"), ErrorKind::missing_key, "required: the vertices [[x, y], ...] of a simple polygon (convex or concave)", &o);
      return std::nullopt;
    }
    auto vertices = r_.points(pts, child_key(key, "points"), kCoordinate, kMaxPoints);
    if (!vertices) return std::nullopt;
    if (const std::string why = simple_polygon_problem(*vertices); !why.empty()) {
      r_.error(child_key(key, "points"), ErrorKind::infeasible, why, &pts);
      return std::nullopt;
    }
    obstacle.shape = Polygon{*vertices};
  } else {
    r_.error(child_key(key, "type"), ErrorKind::out_of_range,
             "obstacle type must be circle, box or polygon, got '" + type + "'", &o);
    return std::nullopt;
  }
  if (const YAML::Node m = o["motion"]; m && !m.IsNull()) {
    obstacle.motion = read_motion(m, child_key(key, "motion"));
    if (!obstacle.motion) return std::nullopt;
    if (const std::string why = motion_start_problem(*obstacle.motion, obstacle_reference_point(obstacle)); !why.empty()) {
      r_.error(child_key(key, "motion"), ErrorKind::infeasible, why, &m);
      return std::nullopt;
    }
    if (auto* c = std::get_if<CircularMotion>(&*obstacle.motion)) {
      const Vec2 from = obstacle_reference_point(obstacle) - c->center;
      c->phase = std::atan2(from.y, from.x);
    }
  }
  return obstacle;
}

/// An obstacle's `motion:` (motion.hpp): constant_velocity, waypoints or circle.
std::optional<ObstacleMotion> Loader::read_motion(const YAML::Node& m, const std::string& key) {
  if (!m.IsMap()) {
    r_.error(key, ErrorKind::wrong_type, "expected a map: {type: constant_velocity|waypoints|circle, ...}", &m);
    return std::nullopt;
  }
  const YAML::Node type_node = m["type"];
  if (!type_node) {
    r_.error(child_key(key, "type"), ErrorKind::missing_key, "required: constant_velocity, waypoints or circle", &m);
    return std::nullopt;
  }
  const auto type = r_.text(type_node, child_key(key, "type"));
  if (!type) return std::nullopt;
  if (*type == "constant_velocity") {
    if (!r_.check_map(m, key, {"type", "velocity"})) return std::nullopt;
    const YAML::Node v = m["velocity"];
    if (!v) {
      r_.error(child_key(key, "velocity"), ErrorKind::missing_key, "required: [vx, vy] in m/s", &m);
      return std::nullopt;
    }
    const auto velocity = r_.point(v, child_key(key, "velocity"), Range::closed(-kDivergenceSpeed, kDivergenceSpeed));
    if (!velocity) return std::nullopt;
    if (!(norm(*velocity) <= kDivergenceSpeed)) {
      r_.error(child_key(key, "velocity"), ErrorKind::out_of_range,
               "a speed of at most " + num(kDivergenceSpeed) + " m/s (the physical envelope of a run), got " +
                   num(norm(*velocity)) + " m/s",
               &v);
      return std::nullopt;
    }
    return ObstacleMotion{ConstantVelocityMotion{*velocity}};
  }
  if (*type == "waypoints") {
    if (!r_.check_map(m, key, {"type", "points", "speed", "loop"})) return std::nullopt;
    WaypointMotion w;
    const YAML::Node pts = m["points"];
    if (!pts) {
      r_.error(child_key(key, "points"), ErrorKind::missing_key, "required: the path [[x, y], ...], at least two points", &m);
      return std::nullopt;
    }
    const auto points = r_.points(pts, child_key(key, "points"), kCoordinate, kMaxPoints);
    const auto speed = r_.required_number(m, key, "speed", kObstacleSpeed);
    if (const YAML::Node l = m["loop"]) {
      if (const auto v = r_.boolean(l, child_key(key, "loop"))) w.loop = *v;
    }
    if (!points || !speed) return std::nullopt;
    if (points->size() < 2) {
      r_.error(child_key(key, "points"), ErrorKind::infeasible,
               "a path needs at least two points (the first is where the obstacle starts)", &pts);
      return std::nullopt;
    }
    for (std::size_t i = 1; i < points->size(); ++i) {
      if (norm((*points)[i] - (*points)[i - 1]) <= 0.0) {
        r_.error(index_key(child_key(key, "points"), i), ErrorKind::infeasible, "the same point as the one before", &pts);
        return std::nullopt;
      }
    }
    if (w.loop && norm(points->back() - points->front()) <= 0.0) {
      r_.error(child_key(key, "points"), ErrorKind::infeasible,
               "with loop: true the path closes itself back to the first point: leave the last point out", &pts);
      return std::nullopt;
    }
    w.points = *points;
    w.speed = *speed;
    prepare_waypoints(w);
    return ObstacleMotion{w};
  }
  if (*type == "circle") {
    if (!r_.check_map(m, key, {"type", "center", "radius", "angular_speed"})) return std::nullopt;
    CircularMotion c;
    const YAML::Node centre = m["center"];
    if (!centre) {
      r_.error(child_key(key, "center"), ErrorKind::missing_key, "required: the circle's centre [x, y] in metres", &m);
      return std::nullopt;
    }
    const auto at = r_.point(centre, child_key(key, "center"), kCoordinate);
    const auto radius = r_.required_number(m, key, "radius", kLength);
    const auto w = r_.required_number(m, key, "angular_speed", Range::closed(-kDivergenceSpeed, kDivergenceSpeed));
    if (!at || !radius || !w) return std::nullopt;
    if (!(*radius * std::abs(*w) <= kDivergenceSpeed)) {
      r_.error(child_key(key, "angular_speed"), ErrorKind::out_of_range,
               "radius times angular speed is the obstacle's speed: at most " + num(kDivergenceSpeed) +
                   " m/s (the physical envelope of a run), got " + num(*radius * std::abs(*w)) + " m/s",
               &m);
      return std::nullopt;
    }
    c.center = *at;
    c.radius = *radius;
    c.angular_speed = *w;
    return ObstacleMotion{c};
  }
  std::string reason = "motion type must be constant_velocity, waypoints or circle, got '" + *type + "'";
  if (const auto guess = closest_match(*type, {"constant_velocity", "waypoints", "circle"}))
    reason += " (did you mean '" + *guess + "'?)";
  r_.error(child_key(key, "type"), ErrorKind::out_of_range, reason, &type_node);
  return std::nullopt;
}

void Loader::read_body(const YAML::Node& node, const std::string& key, RobotSpec* spec, std::string* filter_key) {
  if (const YAML::Node f = node["safety_filter"]) {
    // null: no filter (a robot that opts out of robot_defaults' one).
    spec->safety_filter = StrategyConfig{};
    *filter_key = "";
    if (!f.IsNull()) {
      if (auto cfg = read_strategy(r_, f, child_key(key, "safety_filter"), registry_.filters, "safety filter")) {
        spec->safety_filter = *cfg;
        *filter_key = child_key(key, "safety_filter");
      }
    }
  }
  r_.optional_number(node, key, "radius", kLength, &spec->radius);
  r_.optional_number(node, key, "head_offset", kLength, &spec->head_offset);
  r_.optional_number(node, key, "wheel_separation", kLength, &spec->wheel_separation);
  if (const YAML::Node lim = node["limits"]) {
    const std::string lkey = child_key(key, "limits");
    if (r_.check_map(lim, lkey, kLimitKeys)) {
      DriveLimits& l = spec->limits;
      r_.optional_number(lim, lkey, "v_max", Range::positive(), &l.v_max);
      r_.optional_number(lim, lkey, "omega_max", Range::positive(), &l.omega_max);
      r_.optional_number(lim, lkey, "accel_max", Range::positive(), &l.accel_max);
      r_.optional_number(lim, lkey, "angular_accel_max", Range::positive(), &l.angular_accel_max);
      r_.optional_number(lim, lkey, "wheel_speed_max", Range::positive(), &l.wheel_speed_max);
    }
  }
}

/// The robots of the team being read (the last of sources_), appended to drafts_.
void Loader::read_robots(const YAML::Node& node, const std::string& key) {
  if (!node) {
    r_.error(key, ErrorKind::missing_key, "required: a list of robots, the leader first");
    return;
  }
  if (!r_.check_sequence(node, key, kMaxRobots)) return;
  if (node.size() == 0) {
    r_.error(key, ErrorKind::out_of_range, "at least one robot (the leader) is needed", &node);
    return;
  }
  if (drafts_.size() + node.size() > kMaxRobots) {
    r_.error(key, ErrorKind::out_of_range,
             "the teams have more than " + std::to_string(kMaxRobots) + " robots in all", &node);
    return;
  }
  drafts_.reserve(drafts_.size() + node.size());
  const std::size_t first = drafts_.size();
  std::vector<std::string> allowed = {"name", "pose", "pose_deg", "mirror"};
  allowed.insert(allowed.end(), kRobotBodyKeys.begin(), kRobotBodyKeys.end());
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node n = node[i];
    const std::string rkey = index_key(key, i);
    RobotDraft d;
    d.spec = defaults_;
    d.filter_key = default_filter_key_;
    d.key = rkey;
    // Default names r1, r2, ... run over every robot of the file.
    d.spec.name = "r" + std::to_string(drafts_.size() + 1);
    d.node.reset(n);
    if (!r_.check_map(n, rkey, allowed)) {
      drafts_.push_back(d);
      continue;
    }
    if (const YAML::Node v = n["name"]) {
      if (const auto name = r_.text(v, child_key(rkey, "name"))) {
        if (const std::string why = name_problem(*name, "robot"); !why.empty())
          r_.error(child_key(rkey, "name"), ErrorKind::out_of_range, why, &v);
        else
          d.spec.name = *name;
      }
    }
    if (const auto [it, fresh] = robot_of_name_.emplace(d.spec.name, static_cast<int>(drafts_.size())); !fresh) {
      const std::size_t j = static_cast<std::size_t>(it->second);
      r_.error(child_key(rkey, "name"), ErrorKind::infeasible,
               "robot name '" + d.spec.name + "' is already used by " + drafts_[j].key +
                   (j < first ? " (robot names are unique across teams)" : ""),
               &n);
    }
    read_body(n, rkey, &d.spec, &d.filter_key);
    YAML::Node pose = n["pose"];
    YAML::Node pose_deg = n["pose_deg"];
    // Both given: an override on the command line wins over the file's other form.
    const bool pose_set = overridden_.count(child_key(rkey, "pose")) > 0;
    const bool pose_deg_set = overridden_.count(child_key(rkey, "pose_deg")) > 0;
    if (pose && pose_deg && pose_set != pose_deg_set) {
      (pose_set ? pose_deg : pose).reset(YAML::Node(YAML::NodeType::Undefined));
    }
    YAML::Node mirror = n["mirror"];
    // An explicit pose set on the command line wins over the file's `mirror:`
    // as it does over the file's other pose form.
    const bool explicit_pose_set = (pose_set && !(pose && pose.IsScalar() && pose.Scalar() == "setpoints")) || pose_deg_set;
    if (mirror && explicit_pose_set && overridden_.count(child_key(rkey, "mirror")) == 0)
      mirror.reset(YAML::Node(YAML::NodeType::Undefined));
    if (pose && pose_deg) {
      r_.error(child_key(rkey, "pose_deg"), ErrorKind::infeasible, "give either pose (radians) or pose_deg, not both", &n);
    } else if (pose && pose.IsScalar() && pose.Scalar() == "setpoints") {
      d.on_setpoints = true;
      d.has_pose = true;
      if (i == 0)
        r_.error(child_key(rkey, "pose"), ErrorKind::infeasible, "the leader has no set-points: give [x, y, theta]", &pose);
    } else if (pose || pose_deg) {
      const bool degrees = static_cast<bool>(pose_deg);
      const std::string pkey = child_key(rkey, degrees ? "pose_deg" : "pose");
      if (const auto v = r_.numbers(degrees ? pose_deg : pose, pkey, 3, kCoordinate)) {
        // An angle already in (-pi, pi] is kept bit for bit, so a resolved file reloads exactly.
        const double theta = degrees ? deg_to_rad((*v)[2]) : (*v)[2];
        d.spec.initial_pose = {(*v)[0], (*v)[1], (theta > -kPi && theta <= kPi) ? theta : wrap_angle(theta)};
        d.has_pose = true;
      }
    } else {
      r_.error(child_key(rkey, "pose"), ErrorKind::missing_key,
               "required: [x, y, theta] (radians), pose_deg: [x, y, theta_deg], or pose: setpoints for a follower", &n);
    }
    if (mirror) {
      if (const auto v = r_.boolean(mirror, child_key(rkey, "mirror"))) d.mirror = *v;
      // mirror: false says nothing; mirror: true only means something with set-points.
      if (!d.on_setpoints && d.mirror)
        r_.error(child_key(rkey, "mirror"), ErrorKind::infeasible,
                 "mirror only applies with pose: setpoints (with --set, robots[i].mirror=false, or a --set pose, "
                 "overrides it)",
                 &mirror);
    }
    drafts_.push_back(d);
  }
}

/// `teams:`: every team's map, its robots read in order (the team's leader,
/// its strategies and formation later, once every robot's name is known).
void Loader::read_teams(const YAML::Node& root) {
  const YAML::Node teams = root["teams"];
  if (!r_.check_sequence(teams, "teams", kMaxTeams)) return;
  if (teams.size() == 0) {
    r_.error("teams", ErrorKind::out_of_range, "at least one team", &teams);
    return;
  }
  for (const char* top : {"robots"}) {
    if (root[top]) r_.error(top, ErrorKind::infeasible, "with `teams:` every team lists its own robots (teams[k].robots)", &root);
  }
  for (std::size_t k = 0; k < teams.size(); ++k) {
    const YAML::Node t = teams[k];
    const std::string key = index_key("teams", k);
    TeamConfig team;
    team.name = "team" + std::to_string(k + 1);
    team.arrival_radius = sc_.world.arrival_radius;
    TeamSource src;
    src.prefix = key + ".";
    src.node.reset(t);
    team.first_robot = static_cast<int>(drafts_.size());
    if (!r_.check_map(t, key, kTeamKeys)) {
      sc_.teams.push_back(team);
      sources_.push_back(src);
      continue;
    }
    if (const YAML::Node n = t["name"]) {
      if (const auto v = r_.text(n, child_key(key, "name"))) {
        if (const std::string why = name_problem(*v, "team"); !why.empty())
          r_.error(child_key(key, "name"), ErrorKind::out_of_range, why, &n);
        else
          team.name = *v;
      }
    }
    for (std::size_t j = 0; j < sc_.teams.size(); ++j)
      if (sc_.teams[j].name == team.name)
        r_.error(child_key(key, "name"), ErrorKind::infeasible,
                 "team name '" + team.name + "' is already used by " + index_key("teams", j), &t);
    if (const YAML::Node n = t["target"]) {
      if (!n.IsNull()) team.target = r_.point(n, child_key(key, "target"), kCoordinate);
    }
    r_.optional_number(t, key, "arrival_radius", kLength, &team.arrival_radius);
    // Its own leader and formation, or the file's defaults for every team.
    src.leader.reset(kept(t["leader"] ? t["leader"] : root["leader"]));
    src.leader_key = t["leader"] ? child_key(key, "leader") : "leader";
    src.formation.reset(kept(t["formation"] ? t["formation"] : root["formation"]));
    src.formation_key = t["formation"] ? child_key(key, "formation") : "formation";
    read_robots(t["robots"], child_key(key, "robots"));
    team.num_robots = static_cast<int>(drafts_.size()) - team.first_robot;
    sc_.teams.push_back(team);
    sources_.push_back(src);
  }
}

void Loader::read_leader(std::size_t k) {
  const TeamSource& src = sources_[k];
  TeamConfig& team = sc_.teams[k];
  const YAML::Node& leader = src.leader;
  const std::string& key = src.leader_key;
  if (!leader) {
    r_.error(key, ErrorKind::missing_key, "required: the leader's reference and tracking strategies");
  } else if (r_.check_map(leader, key, {"reference", "tracking"})) {
    if (auto s = read_strategy(r_, leader["reference"], child_key(key, "reference"), registry_.references, "reference generator"))
      team.reference = *s;
    if (auto s = read_strategy(r_, leader["tracking"], child_key(key, "tracking"), registry_.trackers, "tracking controller"))
      team.tracking = *s;
  }
}

std::optional<int> Loader::robot_index(std::size_t k, const YAML::Node& node, const std::string& key) {
  const auto name = r_.text(node, key);
  if (!name) return std::nullopt;
  const TeamConfig& team = sc_.teams[k];
  const int end = team.first_robot + team.num_robots;
  const auto it = robot_of_name_.find(*name);
  if (it != robot_of_name_.end() && it->second >= team.first_robot && it->second < end) return it->second;
  std::string reason = "no robot named '" + *name + "'" + (sc_.teams.size() > 1 ? " in team '" + team.name + "'" : "");
  if (it != robot_of_name_.end()) reason += " (it is in " + drafts_[static_cast<std::size_t>(it->second)].key + ")";
  // A guess costs a pass over the team's names: for the first few unknown names only.
  if (++unknown_names_ <= 20) {
    std::vector<std::string> names;
    for (int i = team.first_robot; i < end; ++i) names.push_back(drafts_[static_cast<std::size_t>(i)].spec.name);
    if (const auto guess = closest_match(*name, names)) reason += " (did you mean '" + *guess + "'?)";
  }
  r_.error(key, ErrorKind::infeasible, reason, &node);
  return std::nullopt;
}

void Loader::read_followers(std::size_t k, const YAML::Node& node, const std::string& key) {
  detail::read_follower_list(
      r_, node, key, registry_.formations,
      [&](const YAML::Node& n, const std::string& name_key) { return robot_index(k, n, name_key); },
      &sc_.teams[k].followers, &checks_.team_law_key[k]);
}

void Loader::read_preset(std::size_t k, const YAML::Node& node, const std::string& key) {
  TeamConfig& team = sc_.teams[k];
  auto graph = detail::read_preset_graph(r_, node, key, registry_, team.first_robot, team.num_robots,
                                         sc_.teams.size() > 1 ? "team '" + team.name + "'" : std::string("the scenario"), {});
  if (!graph || !r_.ok()) return;
  team.followers = std::move(graph->followers);
  checks_.team_law_key[k].assign(team.followers.size(), key);
  detail::TeamCheck& tc = checks_.teams[k];
  tc.preset = true;
  tc.preset_key = key;
  tc.preset_params = graph->preset->params;
  tc.preset_values = graph->values;
}

void Loader::read_formation(std::size_t k) {
  TeamSource& src = sources_[k];
  const YAML::Node& node = src.formation;
  const std::string& key = src.formation_key;
  src.formation_is_preset = node && node.IsMap() && node["preset"];
  if (!node || node.IsNull()) {
    if (sc_.teams[k].num_robots > 1)
      r_.error(key, ErrorKind::missing_key, "required when there is more than one robot: a preset or followers");
    return;
  }
  if (!node.IsMap()) {
    r_.error(key, ErrorKind::wrong_type, "expected a map with `preset:` or `followers:`", &node);
    return;
  }
  if (node["preset"] && node["followers"]) {
    r_.error(child_key(key, "followers"), ErrorKind::infeasible, "give either a preset or followers, not both", &node);
  } else if (node["preset"]) {
    read_preset(k, node, key);
  } else {
    r_.check_map(node, key, {"preset", "followers"});
    if (const YAML::Node f = node["followers"]) read_followers(k, f, child_key(key, "followers"));
  }
}

/// A team's formation graph (formation_graph.hpp, check_formation_graph).
/// Fills `entry_of` (robot -> entry of the team's followers); false if the graph is broken.
bool Loader::check_graph(std::size_t k, const std::vector<std::string>& names, std::vector<int>* entry_of) {
  const TeamConfig& team = sc_.teams[k];
  const TeamSource& src = sources_[k];
  const std::string fkey = child_key(src.formation_key, src.formation_is_preset ? "preset" : "followers");
  detail::GraphKeys keys;
  for (std::size_t i = 0; i < team.followers.size(); ++i) keys.entry.push_back(index_key(fkey, i));
  keys.missing = fkey;
  keys.robots = src.prefix + "robots";
  return detail::check_formation_graph(r_, registry_.formations, team.followers, team.first_robot,
                                       team.first_robot + team.num_robots, names, keys, entry_of);
}

void Loader::place_and_check(std::vector<ScenarioIssue>* warnings) {
  checks_.registry = &registry_;
  checks_.law_key.assign(drafts_.size(), std::string());
  bool graphs_ok = true;
  std::vector<std::string> names;
  names.reserve(drafts_.size());
  for (const RobotDraft& d : drafts_) names.push_back(d.spec.name);
  for (std::size_t k = 0; k < sc_.teams.size(); ++k) {
    std::vector<int> entry_of;
    if (!check_graph(k, names, &entry_of)) {
      graphs_ok = false;
      continue;
    }
    // Order the team's followers (and their keys) by robot.
    TeamConfig& team = sc_.teams[k];
    std::vector<FollowerConfig> ordered;
    for (int i = team.first_robot + 1; i < team.first_robot + team.num_robots; ++i) {
      const auto e = static_cast<std::size_t>(entry_of[static_cast<std::size_t>(i)]);
      ordered.push_back(team.followers[e]);
      checks_.law_key[static_cast<std::size_t>(i)] = checks_.team_law_key[k][e];
    }
    team.followers = ordered;
  }
  if (!graphs_ok) return;
  for (const RobotDraft& d : drafts_) {
    sc_.robots.push_back(d.spec);
    checks_.on_setpoints.push_back(d.on_setpoints);
    checks_.robot_key.push_back(d.key);
    checks_.filter_key.push_back(d.filter_key);
  }

  // Set-points no start can meet, then the gains against dt.
  detail::check_setpoint_geometry(r_, sc_, checks_);
  detail::check_gains(r_, sc_, checks_);
  if (!r_.ok()) return;

  // Place those that start on their set-points, in robot order (leaders first).
  for (const TeamConfig& team : sc_.teams) {
    for (const FollowerConfig& f : team.followers) {
      RobotDraft& d = drafts_[static_cast<std::size_t>(f.robot)];
      if (!d.on_setpoints) continue;
      auto law = registry_.formations.find(f.law.type)->create(f.law.params);
      law->setup(FollowerGeometry{d.spec.head_offset});
      std::vector<Pose> leader_poses;
      for (int leader : f.leaders) leader_poses.push_back(sc_.robots[static_cast<std::size_t>(leader)].initial_pose);
      // A neighbour after it (a consensus law's) must have its pose already.
      const auto later = std::find_if(f.leaders.begin(), f.leaders.end(), [&](int leader) {
        return leader > f.robot && drafts_[static_cast<std::size_t>(leader)].on_setpoints;
      });
      if (later != f.leaders.end()) {
        r_.error(d.key + ".pose", ErrorKind::infeasible,
                 "'" + d.spec.name + "' would be placed on its set-points from '" +
                     drafts_[static_cast<std::size_t>(*later)].spec.name +
                     "', which comes after it and is itself placed on its set-points: give one of them a pose",
                 &d.node);
        continue;
      }
      const auto placed = law->place_on_setpoints(leader_poses, leader_poses.front().theta, d.mirror);
      if (!placed) {
        r_.error(d.key + ".pose", ErrorKind::infeasible,
                 "no pose of '" + d.spec.name + "' with its leader's heading meets its set-points from where its leaders start "
                 "(mind that l runs from a leader's centre to the follower's head, d = " + std::to_string(d.spec.head_offset) + " m)",
                 &d.node);
      } else {
        sc_.robots[static_cast<std::size_t>(f.robot)].initial_pose = *placed;
      }
    }
  }
  if (!r_.ok()) return;
  detail::check_start(r_, sc_, checks_, warnings);
}

/// A target a team's leader starts at, or an arrival radius the size of the
/// world, makes "reached" mean nothing: reached in 0 s.
void Loader::check_arrival() {
  const double world_size = world_extent(sc_).diagonal();
  for (std::size_t k = 0; k < sc_.teams.size(); ++k) {
    const TeamConfig& team = sc_.teams[k];
    if (!team.target) continue;
    const bool own = sources_[k].node.IsDefined() && sources_[k].node["arrival_radius"];
    const std::string radius_key = own ? sources_[k].prefix + "arrival_radius" : "world.arrival_radius";
    const Pose& p0 = sc_.robots[static_cast<std::size_t>(team.leader())].initial_pose;
    const double distance = std::hypot(p0.x - team.target->x, p0.y - team.target->y);
    if (team.arrival_radius > world_size) {
      r_.error(radius_key, ErrorKind::out_of_range,
               "the arrival radius " + num(team.arrival_radius) +
                   " m is larger than the whole world (the box of the start, the obstacles and the target is " +
                   num(world_size) + " m across): every position would count as reached");
    } else if (distance <= team.arrival_radius) {
      r_.error(checks_.teams[k].target_key, ErrorKind::infeasible,
               "the leader starts " + num(distance) + " m from the target, within the arrival radius " +
                   num(team.arrival_radius) + " m: the run would be reached in 0 s");
    }
  }
}

/// Memory and output estimated before the run (run_size.hpp), against the cap.
void Loader::check_size(const LoadOptions& options) {
  double constraints = 0.0;
  for (const TeamConfig& team : sc_.teams)
    for (const FollowerConfig& f : team.followers) {
      if (const auto* entry = registry_.formations.find(f.law.type))
        constraints += entry->create(f.law.params)->num_constraints();
    }
  bool dropouts = false;
  for (const StrategyConfig& f : sc_.faults)
    if (const auto* entry = registry_.faults.find(f.type)) dropouts = dropouts || entry->create(f.params)->has_dropouts();
  const RunSizeEstimate e = estimate_run_size(sc_, constraints, dropouts);
  const double worst = std::max(e.memory_bytes(), e.output_bytes);
  if (worst <= options.max_output_bytes) return;
  auto gb = [](double bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g GB", bytes / 1e9);
    return std::string(text);
  };
  char frames[32];
  std::snprintf(frames, sizeof frames, "%.4g", e.recorded_frames);
  std::string reason = "the run would hold about " + gb(e.memory_bytes()) + " in memory (" +
                       std::to_string(sc_.robots.size()) + " robots x " + frames + " recorded steps x " +
                       std::to_string(sizeof(RobotRow)) + " bytes a row, plus the leaders', the moving obstacles' and " +
                       num((constraints)) + " constraints' rows" +
                       (e.setup_bytes > 0.0 ? ", and " + gb(e.setup_bytes) + " of fault buffers" : std::string()) +
                       ") and write about " + gb(e.output_bytes) + " of CSV, above the cap of " +
                       gb(options.max_output_bytes) + ": raise simulation.record_every (now " +
                       std::to_string(sc_.simulation.record_every) + "), shorten simulation.duration (now " +
                       num((sc_.simulation.duration)) + " s) or raise simulation.dt (now " +
                       num((sc_.simulation.dt)) + " s); or raise the cap (lcform run --max-output SIZE)";
  if (e.setup_bytes > options.max_output_bytes)
    r_.error("faults", ErrorKind::out_of_range,
             reason + "; with faults the simulator keeps room for robots x robots fallback events: fewer robots");
  else
    r_.error("simulation.record_every", ErrorKind::out_of_range, reason);
}

/// The `faults:` section (README "Faults in the loop"): a map from a
/// registered fault's name to its options, in the file's order; none by
/// default. `name: [...]` is short for `name: {name: [...]}` (a fault whose
/// one list option is named as the fault itself, as `dropouts`).
void read_faults(YamlReader& r, const YAML::Node& node, const StrategyRegistry& registry, Scenario* sc) {
  if (!node || node.IsNull()) return;
  if (!node.IsMap()) {
    r.error("faults", ErrorKind::wrong_type, "expected a map from fault names to their options", &node);
    return;
  }
  const std::vector<std::string> names = registry.faults.names();
  for (const auto& item : node) {
    if (!item.first.IsScalar()) {
      r.error("faults", ErrorKind::wrong_type, "a key of this map is not a fault's name", &item.first);
      continue;
    }
    const std::string type = item.first.Scalar();
    const std::string key = child_key("faults", type);
    const auto* entry = registry.faults.find(type);
    if (entry == nullptr) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      std::string reason = "no fault named '" + type + "'";
      if (const auto guess = closest_match(type, names)) reason += " (did you mean '" + *guess + "'?)";
      r.error(key, ErrorKind::unknown_key, reason + "; known: " + known, &item.first);
      continue;
    }
    const YAML::Node options = item.second;
    StrategyConfig cfg;
    cfg.type = type;
    const auto own = std::find_if(entry->params.begin(), entry->params.end(),
                                  [&](const ParamInfo& p) { return p.name == type; });
    if (options.IsSequence() && own != entry->params.end()) {
      // The short form: the list is the fault's option of its own name (keys as written: faults.dropouts[0]).
      cfg.params = default_values(entry->params);
      if (const auto v = r.param(options, key, *own)) cfg.params[type] = *v;
    } else if (options.IsNull()) {
      cfg.params = default_values(entry->params);
    } else if (!options.IsMap()) {
      r.error(key, ErrorKind::wrong_type, "expected a map of the fault's options", &item.second);
      continue;
    } else {
      cfg.params = read_params(r, options, key, entry->params, {});
    }
    sc->faults.push_back(cfg);
  }
}

Scenario Loader::load(const YAML::Node& root, const LoadOptions& options) {
  if (!root.IsMap()) {
    r_.error("", ErrorKind::wrong_type, "a scenario file is a YAML map (name, simulation, world, robots, leader, formation)", &root);
    return sc_;
  }
  r_.check_map(root, "", kTopKeys);
  sc_.name = "scenario";
  if (const YAML::Node n = root["name"]) {
    if (const auto v = r_.path_name(n, "name")) sc_.name = *v;
  }
  if (const YAML::Node n = root["description"]) {
    if (const auto v = r_.text(n, "description")) sc_.description = *v;
  }
  if (const YAML::Node n = root["seed"]) {
    if (const auto seed = r_.seed(n, "seed")) sc_.seed = *seed;
  }
  if (options.seed) sc_.seed = *options.seed;
  const bool teams = static_cast<bool>(root["teams"]) && !root["teams"].IsNull();
  read_simulation(root["simulation"]);
  read_world(root["world"], teams);
  if (const YAML::Node defaults = root["robot_defaults"]) {
    if (r_.check_map(defaults, "robot_defaults", kRobotBodyKeys))
      read_body(defaults, "robot_defaults", &defaults_, &default_filter_key_);
  }
  if (teams) {
    read_teams(root);
  } else {
    // A single-formation file: one team of every robot.
    TeamConfig team;
    team.name = "team1";
    TeamSource src;
    src.leader.reset(kept(root["leader"]));
    src.leader_key = "leader";
    src.formation.reset(kept(root["formation"]));
    src.formation_key = "formation";
    read_robots(root["robots"], "robots");
    team.num_robots = static_cast<int>(drafts_.size());
    team.target = sc_.world.target;
    team.arrival_radius = sc_.world.arrival_radius;
    sc_.teams.push_back(team);
    sources_.push_back(src);
  }
  checks_.team_law_key.assign(sc_.teams.size(), {});
  checks_.teams.assign(sc_.teams.size(), detail::TeamCheck{});
  for (std::size_t k = 0; k < sc_.teams.size(); ++k) {
    checks_.teams[k].leader_key = sources_[k].leader_key;
    checks_.teams[k].target_key = teams ? index_key("teams", k) + ".target" : "world.target";
  }
  {
    std::vector<std::string> names;
    for (const RobotDraft& d : drafts_) names.push_back(d.spec.name);
    r_.set_robot_names(std::move(names));  // for options that name a robot
  }
  for (std::size_t k = 0; k < sc_.teams.size(); ++k) {
    read_leader(k);
    read_formation(k);
  }
  read_faults(r_, root["faults"], registry_, &sc_);
  if (!r_.ok()) return sc_;
  run_strategy_checks(root);
  if (!r_.ok()) return sc_;
  place_and_check(options.warnings);
  // Formation schedules: per team with `teams:`, at the top level for a single formation.
  if (teams && root["formation_schedule"])
    r_.error("formation_schedule", ErrorKind::infeasible, "with `teams:` each team gives its own (teams[k].formation_schedule)", root);
  for (std::size_t k = 0; k < sc_.teams.size() && r_.ok(); ++k) {
    const YAML::Node node = teams ? std::as_const(sources_[k].node)["formation_schedule"] : root["formation_schedule"];
    detail::read_formation_schedule(r_, node, teams ? index_key("teams", k) + ".formation_schedule" : "formation_schedule", k,
                                    sc_, registry_);
  }
  for (std::size_t k = 0; k < sc_.teams.size() && r_.ok(); ++k) {
    const TeamConfig& team = sc_.teams[k];
    if (team.reference.type.empty()) continue;
    const auto generator = registry_.references.find(team.reference.type)->create(team.reference.params);
    if (generator->specs().needs_target && !team.target)
      r_.error(checks_.teams[k].target_key, ErrorKind::missing_key, "reference '" + team.reference.type + "' needs a target");
  }
  if (r_.ok()) check_arrival();
  if (options.check_reference && r_.ok()) detail::check_reference_setup(r_, sc_, checks_, options.warnings);
  if (r_.ok()) detail::check_displacement_consistency(r_, sc_, checks_, options.warnings);
  if (r_.ok()) check_size(options);
  return sc_;
}

/// The strategies' own checks, which see the scenario (dt, robot names).
void Loader::run_strategy_checks(const YAML::Node& root) {
  StrategyCheckContext context;
  context.dt = sc_.simulation.dt;
  for (const RobotDraft& d : drafts_) context.robot_names.push_back(d.spec.name);
  for (std::size_t k = 0; k < sc_.teams.size(); ++k) {
    const TeamConfig& team = sc_.teams[k];
    const TeamSource& src = sources_[k];
    if (const auto* e = registry_.trackers.find(team.tracking.type))
      check_strategy(r_, *e, team.tracking.params, child_key(src.leader_key, "tracking"), context, src.leader);
    if (const auto* e = registry_.references.find(team.reference.type))
      check_strategy(r_, *e, team.reference.params, child_key(src.leader_key, "reference"), context, src.leader);
    for (std::size_t i = 0; i < team.followers.size(); ++i)
      if (const auto* e = registry_.formations.find(team.followers[i].law.type))
        check_strategy(r_, *e, team.followers[i].law.params, checks_.team_law_key[k][i], context, src.formation);
  }
  std::set<std::string> filters_checked;  // robot_defaults' filter once, not per robot
  for (const RobotDraft& d : drafts_) {
    if (d.spec.safety_filter.type.empty() || !filters_checked.insert(d.filter_key).second) continue;
    if (const auto* e = registry_.filters.find(d.spec.safety_filter.type))
      check_strategy(r_, *e, d.spec.safety_filter.params, d.filter_key, context, d.node);
  }
  for (const StrategyConfig& f : sc_.faults)
    check_strategy(r_, *registry_.faults.find(f.type), f.params, child_key("faults", f.type), context, root["faults"]);
}

}  // namespace

Scenario load_scenario_text(const std::string& text, const std::string& file_name, const StrategyRegistry& registry,
                            const LoadOptions& options) {
  YAML::Node root = parse_yaml(text, file_name);
  std::set<std::string> overridden;
  for (const Override& o : options.overrides) overridden.insert(o.path);
  YamlReader reader(file_name, overridden);
  for (const Override& o : options.overrides)
    if (!o.source.empty()) reader.set_override_source(o.path, o.source);
  Scenario scenario;
  try {
    apply_overrides(root, options.overrides, file_name);
    Loader loader(reader, registry, overridden, file_name);
    scenario = loader.load(root, options);
  } catch (const YAML::Exception& e) {
    // yaml-cpp's other exceptions (a subscript or conversion the loader did
    // not foresee on a strange tree): still a problem of the file, never a crash.
    ScenarioIssue issue{file_name, "", ErrorKind::wrong_type, "unexpected YAML structure: " + e.msg, -1, -1};
    if (!e.mark.is_null()) {
      issue.line = e.mark.line + 1;
      issue.column = e.mark.column + 1;
    }
    reader.issues().push_back(issue);
  }
  if (!reader.ok()) throw ScenarioError(reader.issues());
  scenario.source = file_name;
  return scenario;
}

Scenario load_scenario_file(const std::string& path, const StrategyRegistry& registry, const LoadOptions& options) {
  return load_scenario_text(read_input_file(path), path, registry, options);
}

}  // namespace lcform
