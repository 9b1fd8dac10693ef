// Writes a resolved scenario back as YAML: every default filled in, poses in
// radians, numbers with 17 significant digits so the file loads to the same
// doubles and a rerun gives the same results bit for bit.
#include <yaml-cpp/yaml.h>

#include <limits>

#include "lcform/core/occupancy_map.hpp"
#include "lcform/core/scenario_io.hpp"

namespace lcform {

namespace {

void emit_value(YAML::Emitter& out, const ParamValue& value) {
  struct Visitor {
    YAML::Emitter& out;
    void operator()(double v) const { out << v; }
    void operator()(bool b) const { out << b; }
    void operator()(const Vec2& p) const { out << YAML::Flow << YAML::BeginSeq << p.x << p.y << YAML::EndSeq; }
    void operator()(const std::vector<Vec2>& ps) const {
      out << YAML::Flow << YAML::BeginSeq;
      for (const Vec2& p : ps) out << YAML::Flow << YAML::BeginSeq << p.x << p.y << YAML::EndSeq;
      out << YAML::EndSeq;
    }
    void operator()(const std::string& t) const { out << YAML::DoubleQuoted << t; }
    void operator()(const std::vector<double>& xs) const {
      out << YAML::Flow << YAML::BeginSeq;
      for (double x : xs) out << x;
      out << YAML::EndSeq;
    }
    void operator()(const ParamRecords& records) const {
      out << YAML::BeginSeq;
      for (const ParamValues& item : record_items(records)) {
        out << YAML::Flow << YAML::BeginMap;
        for (const auto& [name, v] : item) {
          out << YAML::Key << name << YAML::Value;
          std::visit(*this, v);
        }
        out << YAML::EndMap;
      }
      out << YAML::EndSeq;
    }
  };
  std::visit(Visitor{out}, value);
}

void emit_params(YAML::Emitter& out, const ParamValues& params) {
  for (const auto& [name, value] : params) {
    out << YAML::Key << name << YAML::Value;
    emit_value(out, value);
  }
}

void emit_strategy(YAML::Emitter& out, const StrategyConfig& s) {
  out << YAML::BeginMap << YAML::Key << "type" << YAML::Value << s.type;
  emit_params(out, s.params);
  out << YAML::EndMap;
}

void emit_point(YAML::Emitter& out, Vec2 p) { out << YAML::Flow << YAML::BeginSeq << p.x << p.y << YAML::EndSeq; }

void emit_motion(YAML::Emitter& out, const ObstacleMotion& motion) {
  out << YAML::Flow << YAML::BeginMap << YAML::Key << "type" << YAML::Value << motion_name(motion);
  if (const auto* c = std::get_if<ConstantVelocityMotion>(&motion)) {
    out << YAML::Key << "velocity" << YAML::Value;
    emit_point(out, c->velocity);
  } else if (const auto* w = std::get_if<WaypointMotion>(&motion)) {
    out << YAML::Key << "points" << YAML::Value;
    emit_value(out, ParamValue{w->points});
    out << YAML::Key << "speed" << YAML::Value << w->speed << YAML::Key << "loop" << YAML::Value << w->loop;
  } else if (const auto* r = std::get_if<CircularMotion>(&motion)) {
    out << YAML::Key << "center" << YAML::Value;
    emit_point(out, r->center);
    out << YAML::Key << "radius" << YAML::Value << r->radius << YAML::Key << "angular_speed" << YAML::Value
        << r->angular_speed;
  }
  out << YAML::EndMap;
}

void emit_limit(YAML::Emitter& out, const char* name, double value) {
  // Infinite limits are simply absent (absent means unlimited).
  if (value < std::numeric_limits<double>::infinity()) out << YAML::Key << name << YAML::Value << value;
}

/// A team's robots, in full (a single team: every robot).
void emit_robots(YAML::Emitter& out, const Scenario& sc, const TeamConfig& team) {
  out << YAML::BeginSeq;
  for (int i = team.first_robot; i < team.first_robot + team.num_robots; ++i) {
    const RobotSpec& r = sc.robots[static_cast<std::size_t>(i)];
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << r.name;
    out << YAML::Key << "pose" << YAML::Value << YAML::Flow << YAML::BeginSeq << r.initial_pose.x << r.initial_pose.y
        << r.initial_pose.theta << YAML::EndSeq;
    out << YAML::Key << "radius" << YAML::Value << r.radius;
    out << YAML::Key << "head_offset" << YAML::Value << r.head_offset;
    out << YAML::Key << "wheel_separation" << YAML::Value << r.wheel_separation;
    out << YAML::Key << "limits" << YAML::Value << YAML::BeginMap;
    emit_limit(out, "v_max", r.limits.v_max);
    emit_limit(out, "omega_max", r.limits.omega_max);
    emit_limit(out, "accel_max", r.limits.accel_max);
    emit_limit(out, "angular_accel_max", r.limits.angular_accel_max);
    emit_limit(out, "wheel_speed_max", r.limits.wheel_speed_max);
    out << YAML::EndMap;
    // Written only when the robot has one, so a file without filters resolves as before.
    if (!r.safety_filter.type.empty()) {
      out << YAML::Key << "safety_filter" << YAML::Value;
      emit_strategy(out, r.safety_filter);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

/// A `followers:` list: each follower's robot, leaders and law (a preset is written expanded).
void emit_followers(YAML::Emitter& out, const Scenario& sc, const std::vector<FollowerConfig>& followers) {
  out << YAML::BeginSeq;
  for (const FollowerConfig& f : followers) {
    out << YAML::BeginMap;
    out << YAML::Key << "robot" << YAML::Value << sc.robots[static_cast<std::size_t>(f.robot)].name;
    out << YAML::Key << "leaders" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int l : f.leaders) out << sc.robots[static_cast<std::size_t>(l)].name;
    out << YAML::EndSeq;
    out << YAML::Key << "law" << YAML::Value;
    emit_strategy(out, f.law);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

/// A team's leader: and formation: maps.
void emit_team_strategies(YAML::Emitter& out, const Scenario& sc, const TeamConfig& team) {
  out << YAML::Key << "leader" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "reference" << YAML::Value;
  emit_strategy(out, team.reference);
  out << YAML::Key << "tracking" << YAML::Value;
  emit_strategy(out, team.tracking);
  out << YAML::EndMap;
  if (team.followers.empty()) return;
  out << YAML::Key << "formation" << YAML::Value << YAML::BeginMap << YAML::Key << "followers" << YAML::Value;
  emit_followers(out, sc, team.followers);
  out << YAML::EndMap;
  // Written only when the team has one, so a file without schedules resolves as before.
  if (team.schedule.empty()) return;
  out << YAML::Key << "formation_schedule" << YAML::Value << YAML::BeginSeq;
  for (const FormationChange& c : team.schedule) {
    out << YAML::BeginMap;
    if (c.trigger == ScheduleTrigger::time) {
      out << YAML::Key << "at" << YAML::Value << c.at;
    } else {
      out << YAML::Key << "on" << YAML::Value << to_string(c.trigger);
      if (c.trigger == ScheduleTrigger::dropout)
        out << YAML::Key << "robot" << YAML::Value << sc.robots[static_cast<std::size_t>(c.robot)].name;
      if (c.trigger == ScheduleTrigger::narrow || c.trigger == ScheduleTrigger::clear) {
        out << YAML::Key << "look_ahead" << YAML::Value << c.look_ahead << YAML::Key << "margin" << YAML::Value << c.margin;
        if (c.width) out << YAML::Key << "width" << YAML::Value << *c.width;
      }
    }
    out << YAML::Key << "l_rate_max" << YAML::Value << c.limits.l_rate_max;
    out << YAML::Key << "l_accel_max" << YAML::Value << c.limits.l_accel_max;
    out << YAML::Key << "psi_rate_max_deg" << YAML::Value << c.limits.psi_rate_max_deg;
    out << YAML::Key << "psi_accel_max_deg" << YAML::Value << c.limits.psi_accel_max_deg;
    if (!c.given.empty()) {
      out << YAML::Key << "setpoints" << YAML::Value << YAML::BeginMap;
      for (const FollowerSetpoints& g : c.given) {
        out << YAML::Key << sc.robots[static_cast<std::size_t>(g.follower)].name << YAML::Value << YAML::Flow << YAML::BeginMap;
        emit_params(out, g.values);
        out << YAML::EndMap;
      }
      out << YAML::EndMap;
    }
    if (!c.followers.empty()) {
      out << YAML::Key << "followers" << YAML::Value;
      emit_followers(out, sc, c.followers);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

}  // namespace

std::string write_scenario_yaml(const Scenario& sc) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << sc.name;
  if (!sc.description.empty()) out << YAML::Key << "description" << YAML::Value << sc.description;
  out << YAML::Key << "seed" << YAML::Value << sc.seed;

  out << YAML::Key << "simulation" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "dt" << YAML::Value << sc.simulation.dt;
  out << YAML::Key << "duration" << YAML::Value << sc.simulation.duration;
  out << YAML::Key << "integrator" << YAML::Value << std::string(to_string(sc.simulation.integrator));
  out << YAML::Key << "record_every" << YAML::Value << sc.simulation.record_every;
  out << YAML::Key << "settling_time" << YAML::Value << sc.simulation.settling_time;
  out << YAML::Key << "string_stability_from" << YAML::Value << sc.simulation.string_stability_start();
  out << YAML::Key << "stop_on_collision" << YAML::Value << sc.simulation.stop_on_collision;
  out << YAML::Key << "stop_at_target" << YAML::Value << sc.simulation.stop_at_target;
  out << YAML::Key << "stuck_window" << YAML::Value << sc.simulation.stuck_window;
  out << YAML::Key << "stuck_progress" << YAML::Value << sc.simulation.stuck_progress;
  out << YAML::EndMap;

  out << YAML::Key << "world" << YAML::Value << YAML::BeginMap;
  // With several teams each gives its own target. One team is written as a
  // single formation: its target (a file with one `teams:` entry keeps it
  // there, not in world.target) becomes the world's.
  const bool one_team = sc.teams.size() == 1;
  const std::optional<Vec2> target = one_team && sc.teams[0].target ? sc.teams[0].target : sc.world.target;
  if (sc.teams.size() <= 1) {
    out << YAML::Key << "target" << YAML::Value;
    if (target) {
      out << YAML::Flow << YAML::BeginSeq << target->x << target->y << YAML::EndSeq;
    } else {
      out << YAML::Null;
    }
  }
  out << YAML::Key << "arrival_radius" << YAML::Value
      << (one_team && sc.teams[0].target ? sc.teams[0].arrival_radius : sc.world.arrival_radius);
  if (sc.world.map) out << YAML::Key << "map" << YAML::Value << sc.world.map->yaml_path;  // absolute: reruns from anywhere
  out << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < sc.world.obstacles.size(); ++i) {
    if (sc.world.from_map(i)) break;  // the map's boxes come from world.map again
    const Obstacle& o = sc.world.obstacles[i];
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << o.name << YAML::Key << "type"
        << YAML::Value << shape_name(o.shape);
    if (const auto* c = std::get_if<Circle>(&o.shape)) {
      out << YAML::Key << "center" << YAML::Value << YAML::Flow << YAML::BeginSeq << c->center.x << c->center.y
          << YAML::EndSeq << YAML::Key << "radius" << YAML::Value << c->radius;
    } else if (const auto* b = std::get_if<Box>(&o.shape)) {
      out << YAML::Key << "center" << YAML::Value << YAML::Flow << YAML::BeginSeq << b->center.x << b->center.y
          << YAML::EndSeq << YAML::Key << "size" << YAML::Value << YAML::Flow << YAML::BeginSeq << b->size.x
          << b->size.y << YAML::EndSeq << YAML::Key << "angle" << YAML::Value << b->angle;
    } else if (const auto* p = std::get_if<Polygon>(&o.shape)) {
      out << YAML::Key << "points" << YAML::Value;
      emit_value(out, ParamValue{p->vertices});
    }
    if (o.motion) {
      out << YAML::Key << "motion" << YAML::Value;
      emit_motion(out, *o.motion);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;

  const bool teams = sc.teams.size() > 1;
  if (!teams) {
    out << YAML::Key << "robots" << YAML::Value;
    emit_robots(out, sc, sc.teams[0]);
    emit_team_strategies(out, sc, sc.teams[0]);
  } else {
    out << YAML::Key << "teams" << YAML::Value << YAML::BeginSeq;
    for (const TeamConfig& team : sc.teams) {
      out << YAML::BeginMap << YAML::Key << "name" << YAML::Value << team.name;
      out << YAML::Key << "target" << YAML::Value;
      if (team.target) emit_point(out, *team.target);
      else out << YAML::Null;
      out << YAML::Key << "arrival_radius" << YAML::Value << team.arrival_radius;
      out << YAML::Key << "robots" << YAML::Value;
      emit_robots(out, sc, team);
      emit_team_strategies(out, sc, team);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  // Faults: written only when the scenario has any, so a file without faults resolves as before.
  if (!sc.faults.empty()) {
    out << YAML::Key << "faults" << YAML::Value << YAML::BeginMap;
    for (const StrategyConfig& f : sc.faults) {
      out << YAML::Key << f.type << YAML::Value << YAML::BeginMap;
      emit_params(out, f.params);
      out << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace lcform
