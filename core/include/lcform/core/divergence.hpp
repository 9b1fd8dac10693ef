// Divergence: a run whose state or command leaves a physical envelope is
// over (status `invalid`, "diverged: ..."), before anything downstream (the
// safety monitor, the metrics, the CSV files) sees numbers like 1e301.
//
// The envelope (README "Safety and run outcomes"):
//  - every pose, law command and applied command is finite;
//  - |v| of the applied command and each wheel's speed are at most
//    kDivergenceSpeed = 10^3 m/s;
//  - every robot centre lies within 1000 times the world's reach of the
//    world's centre. The world is the bounding box of the robots' start
//    footprints, the obstacles' covering circles and the target; its reach
//    is half the box's diagonal + 1 m + 1 m/s times the run's duration (what
//    a robot at 1 m/s could cover).
//
// first_divergence is called inside the simulator's step: it allocates
// nothing, formats nothing and throws nothing; it returns the robot, what
// left the envelope and the value, and the message is written outside the
// step (RunSummary::reason, format_divergence).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "lcform/core/scalar.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/world.hpp"

namespace lcform {

inline constexpr double kDivergenceSpeed = 1e3;     // [m/s] applied |v| and wheel speeds
inline constexpr double kDivergenceFactor = 1e3;    // "by far": this many times the world's reach
inline constexpr double kDivergenceReachSpeed = 1.0;  // [m/s] the duration's part of the reach

/// The bounding box of a scenario's start footprints, obstacles (their
/// covering circles) and target [m].
struct WorldExtent {
  Vec2 lo{0.0, 0.0};
  Vec2 hi{0.0, 0.0};
  Vec2 center() const { return {0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y)}; }
  double diagonal() const { return std::hypot(hi.x - lo.x, hi.y - lo.y); }
};

inline WorldExtent world_extent(const Scenario& sc) {
  WorldExtent e;
  bool first = true;
  auto grow = [&](Vec2 c, double r) {
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(r)) return;
    const Vec2 lo{c.x - r, c.y - r}, hi{c.x + r, c.y + r};
    if (first) {
      e.lo = lo;
      e.hi = hi;
      first = false;
    } else {
      e.lo = {std::min(e.lo.x, lo.x), std::min(e.lo.y, lo.y)};
      e.hi = {std::max(e.hi.x, hi.x), std::max(e.hi.y, hi.y)};
    }
  };
  for (const RobotSpec& r : sc.robots) grow({r.initial_pose.x, r.initial_pose.y}, r.radius);
  for (const Obstacle& o : sc.world.obstacles) {
    const Circle c = bounding_circle(o);
    grow(c.center, c.radius);
  }
  if (sc.world.target) grow(*sc.world.target, 0.0);
  return e;
}

struct DivergenceEnvelope {
  Vec2 center{0.0, 0.0};
  double max_distance = HUGE_VAL;   // [m] from center
  double speed_limit = kDivergenceSpeed;  // [m/s]
};

inline DivergenceEnvelope divergence_envelope(const Scenario& sc) {
  const WorldExtent e = world_extent(sc);
  DivergenceEnvelope env;
  env.center = e.center();
  env.max_distance =
      kDivergenceFactor * (0.5 * e.diagonal() + 1.0 + kDivergenceReachSpeed * sc.simulation.duration);
  return env;
}

enum class DivergenceKind : std::uint8_t { none, non_finite_pose, non_finite_command, speed, wheel_speed, position };

/// What left the envelope first (robots in index order); robot -1: nothing.
struct Divergence {
  int robot = -1;
  DivergenceKind kind = DivergenceKind::none;
  double value = 0.0;  // the speed [m/s] or the distance from the centre [m]
  double x = 0.0;      // the robot's position at that frame [m]
  double y = 0.0;
  double t = 0.0;      // [s]
};

/// The first robot of a frame out of the envelope. `robots`: a range of
/// frames with members pose, command, applied and wheels (RobotFrame).
template <class Frames>
Divergence first_divergence(const Frames& robots, const DivergenceEnvelope& env, double t) noexcept {
  int i = 0;
  for (const auto& rf : robots) {
    // Values only: on Jets (the tuner's runs) the derivatives play no part.
    const double x = value_of(rf.pose.x), y = value_of(rf.pose.y), theta = value_of(rf.pose.theta);
    const double v = value_of(rf.applied.v), omega = value_of(rf.applied.omega);
    const double left = value_of(rf.wheels.left), right = value_of(rf.wheels.right);
    Divergence d;
    d.robot = i;
    d.x = x;
    d.y = y;
    d.t = t;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(theta)) {
      d.kind = DivergenceKind::non_finite_pose;
      return d;
    }
    if (!std::isfinite(value_of(rf.command.v)) || !std::isfinite(value_of(rf.command.omega)) || !std::isfinite(v) ||
        !std::isfinite(omega) || !std::isfinite(left) || !std::isfinite(right)) {
      d.kind = DivergenceKind::non_finite_command;
      return d;
    }
    if (std::abs(v) > env.speed_limit) {
      d.kind = DivergenceKind::speed;
      d.value = v;
      return d;
    }
    const double wheel = std::max(std::abs(left), std::abs(right));
    if (wheel > env.speed_limit) {
      d.kind = DivergenceKind::wheel_speed;
      d.value = wheel;
      return d;
    }
    const double distance = std::hypot(x - env.center.x, y - env.center.y);
    if (distance > env.max_distance) {
      d.kind = DivergenceKind::position;
      d.value = distance;
      return d;
    }
    ++i;
  }
  return Divergence{};
}

/// "diverged: robot 'r61' at (x, y) = (..., ...) m, t = ... s: ..." (outside the step).
inline std::string format_divergence(const Divergence& d, const Scenario& sc, const DivergenceEnvelope& env) {
  if (d.robot < 0) return {};
  const std::string name = d.robot < static_cast<int>(sc.robots.size())
                               ? sc.robots[static_cast<std::size_t>(d.robot)].name
                               : "#" + std::to_string(d.robot);
  char where[160];
  std::snprintf(where, sizeof where, " at (x, y) = (%.4g, %.4g) m, t = %.4g s: ", d.x, d.y, d.t);
  char what[200];
  switch (d.kind) {
    case DivergenceKind::non_finite_pose: std::snprintf(what, sizeof what, "its pose became non-finite"); break;
    case DivergenceKind::non_finite_command: std::snprintf(what, sizeof what, "its command became non-finite"); break;
    case DivergenceKind::speed:
      std::snprintf(what, sizeof what, "speed %.3g m/s beyond the envelope's %.3g m/s", d.value, env.speed_limit);
      break;
    case DivergenceKind::wheel_speed:
      std::snprintf(what, sizeof what, "wheel speed %.3g m/s beyond the envelope's %.3g m/s", d.value, env.speed_limit);
      break;
    case DivergenceKind::position:
      std::snprintf(what, sizeof what, "%.3g m from the world's centre, beyond the envelope's %.3g m", d.value,
                    env.max_distance);
      break;
    case DivergenceKind::none: what[0] = '\0'; break;
  }
  return "diverged: robot '" + name + "'" + where + what;
}

}  // namespace lcform
