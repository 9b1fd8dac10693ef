// Differential drive: wheel speeds and the limits of a real robot
// (docs/equations.md section 1: v_right = v + r omega, v_left = v - r omega,
// with wheel separation 2r).
//
// Limits are applied in a fixed order, each step, right after the robot's law:
//  1. magnitude limits on |v| and |omega|: one common factor scales both,
//     so the commanded curvature omega/v is kept;
//  2. acceleration limits on |dv/dt| and |domega/dt| against the previous
//     applied command (each clamped on its own: a rate limit has no
//     curvature to keep);
//  3. wheel-speed limit: if a wheel exceeds it, both wheels are scaled by one
//     factor, which again keeps the curvature. This is the hard physical limit
//     and comes last.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "lcform/core/types.hpp"

namespace lcform {

/// Limits of one robot. Infinity disables a limit.
struct DriveLimits {
  double v_max = std::numeric_limits<double>::infinity();              // [m/s]
  double omega_max = std::numeric_limits<double>::infinity();          // [rad/s]
  double accel_max = std::numeric_limits<double>::infinity();          // [m/s^2]
  double angular_accel_max = std::numeric_limits<double>::infinity();  // [rad/s^2]
  double wheel_speed_max = std::numeric_limits<double>::infinity();    // [m/s]
};

template <class T>
struct WheelSpeeds_ {
  T left{};
  T right{};
};
using WheelSpeeds = WheelSpeeds_<double>;

/// half_separation is the seed's r (half the distance between the wheels) [m].
template <class T>
WheelSpeeds_<T> to_wheels(const Twist_<T>& u, double half_separation) {
  return {u.v - half_separation * u.omega, u.v + half_separation * u.omega};
}

template <class T>
Twist_<T> from_wheels(const WheelSpeeds_<T>& w, double half_separation) {
  return {0.5 * (w.right + w.left), (w.right - w.left) / (2.0 * half_separation)};
}

/// Which limits changed the command in one step (bit flags).
enum LimitFlags : unsigned {
  kLimitNone = 0u,
  kLimitSpeed = 1u << 0,
  kLimitAccel = 1u << 1,
  kLimitWheel = 1u << 2,
};

template <class T>
struct LimitedTwist_ {
  Twist_<T> applied;
  unsigned flags = kLimitNone;
};

namespace detail {
template <class T>
T abs_value(const T& a) {
  using std::abs;
  return abs(a);
}
}  // namespace detail

/// Applies the limits to a commanded twist. `previous` is the applied twist of
/// the step before, dt [s] the control period. No allocation, no exceptions.
template <class T>
LimitedTwist_<T> apply_limits(const Twist_<T>& command, const Twist_<T>& previous, double dt,
                              const DriveLimits& limits, double half_separation) {
  using detail::abs_value;
  LimitedTwist_<T> out{command, kLimitNone};
  Twist_<T>& u = out.applied;

  // 1. Magnitude limits, one factor for both.
  T scale = T(1.0);
  if (abs_value(u.v) > limits.v_max) scale = std::min<T>(scale, T(limits.v_max) / abs_value(u.v));
  if (abs_value(u.omega) > limits.omega_max)
    scale = std::min<T>(scale, T(limits.omega_max) / abs_value(u.omega));
  if (scale < 1.0) {
    u.v *= scale;
    u.omega *= scale;
    out.flags |= kLimitSpeed;
  }

  // 2. Acceleration limits against the previous applied command.
  const double dv_max = limits.accel_max * dt;
  const double dw_max = limits.angular_accel_max * dt;
  if (u.v - previous.v > dv_max) { u.v = previous.v + dv_max; out.flags |= kLimitAccel; }
  if (previous.v - u.v > dv_max) { u.v = previous.v - dv_max; out.flags |= kLimitAccel; }
  if (u.omega - previous.omega > dw_max) { u.omega = previous.omega + dw_max; out.flags |= kLimitAccel; }
  if (previous.omega - u.omega > dw_max) { u.omega = previous.omega - dw_max; out.flags |= kLimitAccel; }

  // 3. Wheel-speed limit: scale both wheels by one factor.
  const WheelSpeeds_<T> w = to_wheels(u, half_separation);
  const T fastest = std::max<T>(abs_value(w.left), abs_value(w.right));
  if (fastest > limits.wheel_speed_max) {
    const T f = T(limits.wheel_speed_max) / fastest;
    u.v *= f;
    u.omega *= f;
    out.flags |= kLimitWheel;
  }
  return out;
}

}  // namespace lcform
