// Formation schedules (README "Formation schedules", docs/equations.md
// section 17): a team's list of changes, each fired at a time or by an event,
// each giving new set-points or a new graph for some followers (their laws and
// leaders), and the smooth transition that moves every changed set-point from
// where it is to its new value with bounded rate and acceleration. A follower
// given a new law starts it from the values it measures to its new leaders
// when the change fires (no error, so no jump of its feedback).
//
// The transition profile is a trapezoid of rates in thirds: accelerate over
// the first third of its duration T, cruise, decelerate over the last third.
// Every changed set-point moves along the same normalised profile s(tau),
// tau = (t - t0) / T in [0, 1], so the set-points move on a straight line in
// set-point space (which keeps an l-l follower on its side of its leaders:
// section 17). T is the shortest duration for which every set-point's rate
// and acceleration stay within its bounds. Pure functions: no allocation.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/follower_config.hpp"
#include "lcform/core/params.hpp"
#include "lcform/core/types.hpp"

namespace lcform {

struct World;

/// What fires a change (section 17). Changes of one team fire in their order:
/// a change is watched only once the one before it fired and its transition ended.
enum class ScheduleTrigger : std::uint8_t {
  time,         // `at: t` [s]: the first step at or after t
  dropout,      // `on: dropout, robot: NAME`: the robot has dropped out (faults.dropouts)
  cycle_enter,  // `on: cycle_enter`: the leader's reference starts going round an obstacle (ReferenceMode::avoiding), or turns to another
  cycle_leave,  // `on: cycle_leave`: the leader's reference stops going round one (leaves ReferenceMode::avoiding)
  narrow,       // `on: narrow`: the free width across the reference's path ahead < width + margin
  clear,        // `on: clear`: the free width from the formation's rear to the look-ahead >= width + margin, after it was not
};
const char* to_string(ScheduleTrigger trigger);

/// Bounds of a transition's set-points (per change; keys with defaults).
struct TransitionLimits {
  double l_rate_max = 0.05;                  // [m/s]  file key l_rate_max
  double l_accel_max = 0.05;                 // [m/s^2] l_accel_max
  // Bearings in the file's degrees, so that the resolved file reloads to the same bits.
  double psi_rate_max_deg = 20.0;            // [deg/s]
  double psi_accel_max_deg = 20.0;           // [deg/s^2]
  double psi_rate_max() const { return psi_rate_max_deg * kPi / 180.0; }    // [rad/s]
  double psi_accel_max() const { return psi_accel_max_deg * kPi / 180.0; }  // [rad/s^2]
};

/// One set-point of a formation law, as its options declare it: constraint
/// k's set-point (FormationController_::set_setpoint(k, value)) is the k-th
/// of law_setpoints(). An option with kRoleDistanceSetpoint or
/// kRoleBearingSetpoint gives one; a point list with
/// kRoleDisplacementSetpoint gives two per point, its x then its y [m]
/// (constraint kinds dx, dy). One mechanism for every law: core knows no
/// option by name.
struct LawSetpoint {
  const ParamInfo* option = nullptr;
  int point = -1;        // a displacement's point in the option's list; -1 for a distance or bearing
  int axis = 0;          // a displacement's component: 0 x, 1 y
  bool bearing = false;  // psi [rad] (wrapped), else [m]
  double value = 0.0;    // [m] or [rad], from `values` (else the option's default)
};
std::vector<LawSetpoint> law_setpoints(const std::vector<ParamInfo>& params, const ParamValues& values);

/// One new set-point: constraint `constraint` of follower robot `follower`.
struct SetpointChange {
  int follower = -1;    // robot index
  int constraint = 0;   // the law's constraint index (its k-th set-point option)
  bool bearing = false; // psi [rad] (wrapped; moves the short way round), else l, dx or dy [m]
  double value = 0.0;   // [m] or [rad]
};

/// The set-point options one follower is given in a change, as in the file
/// (the law's option names and file units), for writing the resolved file.
struct FollowerSetpoints {
  int follower = -1;
  ParamValues values;
};

struct FormationChange {
  ScheduleTrigger trigger = ScheduleTrigger::time;
  double at = 0.0;                   // time: [s]
  int robot = -1;                    // dropout: the robot index
  double look_ahead = 1.0;           // narrow, clear: along the reference's heading [m]
  double margin = 0.05;              // narrow, clear: [m]
  std::optional<double> width;       // narrow, clear: [m]; absent: narrow the formation's width now, clear its width at the start
  TransitionLimits limits;
  std::vector<FollowerSetpoints> given;  // `setpoints:` as in the file
  /// A new graph for some followers (`followers:`, or a preset's expansion),
  /// in robot order: each replaces that follower's law and leaders when the
  /// change fires; the followers it does not list keep theirs.
  std::vector<FollowerConfig> followers;
  /// Resolved: one per changed constraint (of `setpoints:`, and every
  /// set-point of each new law: from what it measures at the change to its options' value).
  std::vector<SetpointChange> setpoints;
};

/// A change that fired in a run (summary.json `formation_changes`).
struct FormationChangeEvent {
  int team = 0;
  int change = 0;       // index into the team's schedule
  double time = 0.0;    // [s] the step it fired at
  double duration = 0.0;  // [s] of its transition
};

/// s(tau) of the trapezoid in thirds, tau in [0, 1] (clamped): 0 -> 0, 1 -> 1;
/// s' peaks at 1.5, |s''| at 4.5 (section 17).
inline double transition_fraction(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  if (tau <= 1.0 / 3.0) return 2.25 * tau * tau;
  if (tau <= 2.0 / 3.0) return 0.25 + 1.5 * (tau - 1.0 / 3.0);
  const double u = 1.0 - tau;
  return 1.0 - 2.25 * u * u;
}
inline constexpr double kTransitionPeakRate = 1.5;   // max s'(tau)
inline constexpr double kTransitionPeakAccel = 4.5;  // max |s''(tau)|

/// The shortest T [s] for which a move of |delta| along s(t / T) keeps its
/// rate within rate_max and its acceleration within accel_max.
inline double transition_time(double delta, double rate_max, double accel_max) {
  const double d = std::abs(delta);
  if (!(d > 0.0)) return 0.0;
  return std::max(kTransitionPeakRate * d / rate_max, std::sqrt(kTransitionPeakAccel * d / accel_max));
}

/// psi difference b - a wrapped to (-pi, pi] [rad]: a bearing moves the short way round.
inline double bearing_step(double a, double b) {
  double d = std::remainder(b - a, 2.0 * kPi);
  if (d <= -kPi) d += 2.0 * kPi;
  return d;
}

/// The free width [m] across the line through `point` with heading `theta`:
/// how far one can go from `point` along each normal before meeting an
/// obstacle's surface (sphere tracing on the exact signed distances of
/// World::obstacles as declared, i.e. static obstacles), each side capped at
/// `cap`. 0 inside an obstacle. No allocation.
double free_width_across(const World& world, Vec2 point, double theta, double cap);

}  // namespace lcform
