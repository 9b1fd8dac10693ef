// The unicycle model and its two integrators (docs/equations.md section 1, seed eq. 1).
// The command is held constant over a step (zero-order hold, as a real
// controller sends it); `integrate_exact` is the exact arc of that held
// command, `integrate_rk4` the classical fourth-order Runge-Kutta step.
#pragma once

#include <cmath>
#include <string_view>

#include "lcform/core/types.hpp"

namespace lcform {

enum class Integrator { rk4, exact };

/// q' = (v cos theta, v sin theta, omega).
template <class T>
Pose_<T> unicycle_rate(const Pose_<T>& q, const Twist_<T>& u) {
  using std::cos;
  using std::sin;
  return {u.v * cos(q.theta), u.v * sin(q.theta), u.omega};
}

/// One RK4 step of length dt [s] with u held constant.
template <class T>
Pose_<T> integrate_rk4(const Pose_<T>& q, const Twist_<T>& u, double dt) {
  auto shifted = [&](const Pose_<T>& k, double h) {
    return Pose_<T>{q.x + h * k.x, q.y + h * k.y, q.theta + h * k.theta};
  };
  const Pose_<T> k1 = unicycle_rate(q, u);
  const Pose_<T> k2 = unicycle_rate(shifted(k1, 0.5 * dt), u);
  const Pose_<T> k3 = unicycle_rate(shifted(k2, 0.5 * dt), u);
  const Pose_<T> k4 = unicycle_rate(shifted(k3, dt), u);
  const double w = dt / 6.0;
  return {q.x + w * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
          q.y + w * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y),
          wrap_angle(T(q.theta + w * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta)))};
}

/// sin(z)/z, with its Taylor series near 0 so that straight motion is exact.
template <class T>
T sinc(const T& z) {
  using std::abs;
  using std::sin;
  if (abs(z) < 1e-4) {
    const T z2 = z * z;
    return 1.0 - z2 / 6.0 + z2 * z2 / 120.0;
  }
  return sin(z) / z;
}

/// Exact zero-order-hold step: the robot follows an arc of curvature omega/v.
/// Written with the chord form (sinc of half the turn) so it is exact and
/// well conditioned for omega -> 0.
template <class T>
Pose_<T> integrate_exact(const Pose_<T>& q, const Twist_<T>& u, double dt) {
  using std::cos;
  using std::sin;
  const T half_turn = 0.5 * dt * u.omega;
  const T chord = dt * u.v * sinc(half_turn);
  const T mid = q.theta + half_turn;
  return {q.x + chord * cos(mid), q.y + chord * sin(mid), wrap_angle(T(q.theta + 2.0 * half_turn))};
}

template <class T>
Pose_<T> integrate(Integrator method, const Pose_<T>& q, const Twist_<T>& u, double dt) {
  return method == Integrator::rk4 ? integrate_rk4(q, u, dt) : integrate_exact(q, u, dt);
}

inline std::string_view to_string(Integrator method) {
  return method == Integrator::rk4 ? "rk4" : "exact";
}

}  // namespace lcform
