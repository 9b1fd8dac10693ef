// Formation schedules: the names of the triggers and the free width across
// the reference's path (formation_schedule.hpp; docs/equations.md section 17).
#include "lcform/core/formation_schedule.hpp"

#include <limits>

#include "lcform/core/world.hpp"

namespace lcform {

const char* to_string(ScheduleTrigger trigger) {
  switch (trigger) {
    case ScheduleTrigger::time: return "time";
    case ScheduleTrigger::dropout: return "dropout";
    case ScheduleTrigger::cycle_enter: return "cycle_enter";
    case ScheduleTrigger::cycle_leave: return "cycle_leave";
    case ScheduleTrigger::narrow: return "narrow";
    case ScheduleTrigger::clear: return "clear";
  }
  return "time";
}

std::vector<LawSetpoint> law_setpoints(const std::vector<ParamInfo>& params, const ParamValues& values) {
  std::vector<LawSetpoint> out;
  for (const ParamInfo& p : params) {
    const auto it = values.find(p.name);
    const ParamValue& v = it != values.end() ? it->second : p.default_value;
    if ((p.roles & kRoleDisplacementSetpoint) != 0 && std::holds_alternative<std::vector<Vec2>>(v)) {
      const std::vector<Vec2>& points = std::get<std::vector<Vec2>>(v);
      for (std::size_t j = 0; j < points.size(); ++j) {
        out.push_back(LawSetpoint{&p, static_cast<int>(j), 0, false, points[j].x * p.si_per_unit});
        out.push_back(LawSetpoint{&p, static_cast<int>(j), 1, false, points[j].y * p.si_per_unit});
      }
    } else if ((p.roles & (kRoleDistanceSetpoint | kRoleBearingSetpoint)) != 0 && std::holds_alternative<double>(v)) {
      const bool bearing = (p.roles & kRoleBearingSetpoint) != 0;
      const double si = std::get<double>(v) * p.si_per_unit;
      out.push_back(LawSetpoint{&p, -1, 0, bearing, bearing ? wrap_angle(si) : si});
    }
  }
  return out;
}

namespace {

double nearest_surface(const World& world, Vec2 p) {
  double d = std::numeric_limits<double>::infinity();
  for (const Obstacle& o : world.obstacles) d = std::min(d, surface_distance(o, p));
  return d;
}

/// Sphere tracing along `dir` from `p`: the distance to the first surface, at most `cap` [m].
double free_run(const World& world, Vec2 p, Vec2 dir, double cap) {
  double s = 0.0;
  // Each step moves by the distance to the nearest surface, so it never
  // passes one; 64 steps and a 1e-6 m stop bound the work.
  for (int i = 0; i < 64 && s < cap; ++i) {
    const double d = nearest_surface(world, Vec2{p.x + s * dir.x, p.y + s * dir.y});
    if (d <= 1e-6) return s;
    s += d;
  }
  return std::min(s, cap);
}

}  // namespace

double free_width_across(const World& world, Vec2 point, double theta, double cap) {
  if (nearest_surface(world, point) <= 0.0) return 0.0;
  const Vec2 n{-std::sin(theta), std::cos(theta)};
  return free_run(world, point, n, cap) + free_run(world, point, Vec2{-n.x, -n.y}, cap);
}

}  // namespace lcform
