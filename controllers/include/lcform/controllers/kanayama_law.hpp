// Kanayama's tracking law for a unicycle, as a pure templated function.
// Seed eq. 2-4 (Kanayama et al. 1990); docs/equations.md section 2.
//
// Everything here is a free function of its arguments: no state, no
// allocation, no exceptions. The scalar T may be double or ceres::Jet, so the
// functions use unqualified sin/cos (ADL) and branch only on values.
#pragma once

#include <cmath>

#include "lcform/core/types.hpp"

namespace lcform::controllers {

/// Gains of the law. Their units follow from v = v_r cos e3 + k1 e1 and
/// omega = omega_r + k2 v_r e2 + k3 v_r sin e3 with e1, e2 in metres.
/// Templated on the scalar G so that the tuner (lcform_tuning) can
/// differentiate a run with respect to the gains (G = ceres::Jet); the
/// strategies use G = double.
template <class G>
struct KanayamaGains_ {
  G k1 = G(2.0);   // [1/s]   along-track error -> speed
  G k2 = G(25.0);  // [1/m^2] lateral error -> turn rate (per unit v_r)
  G k3 = G(10.0);  // [1/m]   heading error -> turn rate (per unit v_r)
};
using KanayamaGains = KanayamaGains_<double>;

/// Tracking error in the robot's frame: e1 along its heading [m], e2 to its
/// left [m], e3 = wrap(theta_r - theta) in (-pi, pi] [rad].
template <class T>
struct KanayamaError_ {
  T e1{};
  T e2{};
  T e3{};
};

template <class T>
struct KanayamaCommand_ {
  Twist_<T> twist;          // commanded (v [m/s], omega [rad/s])
  KanayamaError_<T> error;  // the error the command was computed from
};

/// The reference pose expressed in the robot's frame (seed eq. 2-3).
template <class T>
KanayamaError_<T> kanayama_error(const Pose_<T>& pose, const Pose_<T>& ref_pose) {
  using std::cos;
  using std::sin;
  const T dx = ref_pose.x - pose.x;
  const T dy = ref_pose.y - pose.y;
  const T c = cos(pose.theta);
  const T s = sin(pose.theta);
  KanayamaError_<T> e;
  e.e1 = c * dx + s * dy;
  e.e2 = -s * dx + c * dy;
  // Wrapped so that a reference at theta + 2 pi is no error at all.
  e.e3 = wrap_angle(T(ref_pose.theta - pose.theta));
  return e;
}

/// Kanayama's law (seed eq. 4): v = v_r cos e3 + k1 e1,
/// omega = omega_r + k2 v_r e2 + k3 v_r sin e3.
/// v_r [m/s] and omega_r [rad/s] are the reference's own velocities.
/// The gains' scalar G is double or the state's T (gains as Jets need Jet states).
template <class T, class G>
KanayamaCommand_<T> kanayama_command(const Pose_<T>& pose, const Pose_<T>& ref_pose, const T& v_r,
                                     const T& omega_r, const KanayamaGains_<G>& gains) {
  using std::cos;
  using std::sin;
  KanayamaCommand_<T> out;
  out.error = kanayama_error(pose, ref_pose);
  const KanayamaError_<T>& e = out.error;
  out.twist.v = v_r * cos(e.e3) + gains.k1 * e.e1;
  out.twist.omega = omega_r + gains.k2 * v_r * e.e2 + gains.k3 * v_r * sin(e.e3);
  return out;
}

/// Kanayama's Lyapunov function V = (e1^2 + e2^2)/2 + (1 - cos e3)/k2 [m^2].
/// Along a feasible reference, V' = -k1 e1^2 - (v_r k3 / k2) sin^2 e3 <= 0
/// (docs/equations.md section 2), so V never grows while v_r > 0.
template <class T>
T kanayama_lyapunov(const KanayamaError_<T>& e, double k2) {
  using std::cos;
  return 0.5 * (e.e1 * e.e1 + e.e2 * e.e2) + (1.0 - cos(e.e3)) / k2;
}

/// The time derivative of V that the law guarantees in continuous time [m^2/s].
template <class T, class G>
T kanayama_lyapunov_rate(const KanayamaError_<T>& e, const T& v_r, const KanayamaGains_<G>& gains) {
  using std::sin;
  const T s = sin(e.e3);
  return -gains.k1 * e.e1 * e.e1 - (v_r * gains.k3 / gains.k2) * s * s;
}

}  // namespace lcform::controllers
