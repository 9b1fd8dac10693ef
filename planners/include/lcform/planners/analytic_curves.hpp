// Closed-form unicycle motions for tracking tests without obstacles: a line, a
// circle and a figure eight (Gerono lemniscate), each with pose, v_r and omega_r as functions of time.
//
// No paper equation: these are the "feasible unicycle references" that
// docs/equations.md section 2 asks of the leader's reference (x_r' = v_r cos theta_r,
// y_r' = v_r sin theta_r, theta_r' = omega_r hold exactly). Each starts at
// the given start pose at t = 0. Pure functions, templated on the scalar.
// Units: metres, seconds, radians.
#pragma once

#include <cmath>

#include "lcform/core/types.hpp"

namespace lcform::planners {

/// A point of a unicycle motion: pose [m, m, rad], speed v [m/s], turn rate omega [rad/s].
template <class T>
struct CurveSample {
  Pose_<T> pose;
  T v{};
  T omega{};
};

/// Straight line from `start` along `heading` [rad] at `speed` [m/s]; t [s].
template <class T>
CurveSample<T> line_sample(const Pose_<T>& start, const T& heading, const T& speed, const T& t) {
  using std::cos;
  using std::sin;
  CurveSample<T> out;
  out.pose = {start.x + speed * t * cos(heading), start.y + speed * t * sin(heading), heading};
  out.v = speed;
  out.omega = T(0.0);
  return out;
}

/// Circle of `radius` [m] tangent to the start heading at the start, run at
/// `speed` [m/s], clockwise (centre on the start's right) or counter-clockwise
/// (centre on its left). omega = -+speed / radius.
template <class T>
CurveSample<T> circle_sample(const Pose_<T>& start, const T& radius, bool clockwise, const T& speed,
                             const T& t) {
  using std::cos;
  using std::sin;
  const double sigma = clockwise ? -1.0 : 1.0;  // sign of the turn: +1 left
  // Centre c = p0 + sigma R (-sin theta0, cos theta0); p(t) = c + sigma R (sin theta, -cos theta).
  const T cx = start.x - sigma * radius * sin(start.theta);
  const T cy = start.y + sigma * radius * cos(start.theta);
  const T omega = sigma * speed / radius;
  const T theta = start.theta + omega * t;
  CurveSample<T> out;
  out.pose = {cx + sigma * radius * sin(theta), cy - sigma * radius * cos(theta), wrap_angle(theta)};
  out.v = speed;
  out.omega = omega;
  return out;
}

/// Figure eight (Gerono lemniscate) c(t) = (a sin(w t), b sin(2 w t)), w = 2 pi / period,
/// in a frame that puts c(0) at the start position and c'(0) along the start heading.
/// Its speed |c'| = w sqrt(a^2 cos^2(w t) + 4 b^2 cos^2(2 w t)) never vanishes for a, b > 0
/// (cos(w t) = 0 gives cos(2 w t) = -1), so theta_r and omega_r are defined everywhere.
/// half_width a [m], half_height b [m], period [s].
template <class T>
CurveSample<T> figure_eight_sample(const Pose_<T>& start, const T& half_width, const T& half_height,
                                   const T& period, const T& t) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T w = 2.0 * kPi / period;
  const T a = half_width;
  const T b = half_height;
  const T x = a * sin(w * t);
  const T y = b * sin(2.0 * w * t);
  const T dx = a * w * cos(w * t);
  const T dy = 2.0 * b * w * cos(2.0 * w * t);
  const T ddx = -a * w * w * sin(w * t);
  const T ddy = -4.0 * b * w * w * sin(2.0 * w * t);
  // Rotate the curve's frame so that its initial heading atan2(2b, a) becomes the start heading.
  const T alpha = start.theta - atan2(2.0 * b, a);
  const T ca = cos(alpha);
  const T sa = sin(alpha);
  const T speed2 = dx * dx + dy * dy;
  CurveSample<T> out;
  out.pose = {start.x + ca * x - sa * y, start.y + sa * x + ca * y, wrap_angle(T(atan2(dy, dx) + alpha))};
  out.v = sqrt(speed2);
  out.omega = (dx * ddy - dy * ddx) / speed2;  // d/dt atan2(dy, dx)
  return out;
}

}  // namespace lcform::planners
