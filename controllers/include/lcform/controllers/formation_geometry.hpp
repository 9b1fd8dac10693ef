// Formation outputs of a leader-follower pair and their kinematic model.
// Seed eq. 5-9 (Desai, Ostrowski, Kumar 2001); docs/equations.md sections 3 and 4.
//
// Pure templated functions (T = double or ceres::Jet): no state, no
// allocation, no exceptions, branches only on values. The distance l runs
// from the LEADER's centre to the FOLLOWER's head point, a distance d ahead
// of the follower's centre along the follower's own heading.
#pragma once

#include <cmath>

#include "lcform/core/types.hpp"

namespace lcform::controllers {

/// Outputs of follower j with respect to leader i.
template <class T>
struct PairOutputs_ {
  T l{};      // l_ij = |p_i - h_j| [m]
  T psi{};    // psi_ij, the bearing of the leader seen from the head, in (-pi, pi] [rad]
  T gamma{};  // gamma_ij = theta_i - theta_j + psi_ij [rad] (not wrapped: only sin, cos use it)
};

/// l_ij, psi_ij, gamma_ij (docs/equations.md section 3). psi = wrap(atan2(r.y, r.x)
/// - theta_i + pi) with r = p_i - h_j: pi means the follower's head is straight
/// behind the leader. At l = 0, atan2(0, 0) = 0 keeps psi finite, though it has
/// no meaning there (the laws treat that case as singular).
template <class T>
PairOutputs_<T> pair_outputs(const Pose_<T>& leader, const Pose_<T>& follower, const T& d) {
  using std::atan2;
  using std::sqrt;
  T hx;
  T hy;
  head_point(follower, d, &hx, &hy);
  const T rx = leader.x - hx;
  const T ry = leader.y - hy;
  PairOutputs_<T> z;
  // l has no derivative at l = 0 (a Jet's derivative is NaN there while its
  // value stays 0): one more reason the laws treat l < l_min as singular.
  z.l = sqrt(rx * rx + ry * ry);
  z.psi = wrap_angle(T(atan2(ry, rx) - leader.theta + kPi));
  z.gamma = leader.theta - follower.theta + z.psi;
  return z;
}

/// The two model rows of one pair as z' = G u_j + F u_i (docs/equations.md
/// section 4), z = (l, psi), u = (v [m/s], omega [rad/s]).
/// Row 0 (l' [m/s]), row 1 (psi' [rad/s]); column 0 multiplies v, column 1 omega.
template <class T>
struct PairModel_ {
  T g[2][2]{};  // follower's input coefficients
  T f[2][2]{};  // leader's input coefficients
};

/// Coefficients of
///   l'   = v_j cos g - v_i cos psi + d omega_j sin g
///   psi' = (v_i sin psi - v_j sin g + d omega_j cos g) / l - omega_i
/// Divides by l: call only with l > 0 (the model has no psi' at l = 0).
template <class T>
PairModel_<T> pair_model(const PairOutputs_<T>& z, const T& d) {
  using std::cos;
  using std::sin;
  const T cg = cos(z.gamma);
  const T sg = sin(z.gamma);
  const T cp = cos(z.psi);
  const T sp = sin(z.psi);
  PairModel_<T> m;
  m.g[0][0] = cg;
  m.g[0][1] = d * sg;
  m.g[1][0] = -sg / z.l;
  m.g[1][1] = d * cg / z.l;
  m.f[0][0] = -cp;
  m.f[0][1] = T(0.0);
  m.f[1][0] = sp / z.l;
  m.f[1][1] = T(-1.0);
  return m;
}

/// Time derivatives of the outputs of one pair.
template <class T>
struct PairRates_ {
  T l_dot{};    // [m/s]
  T psi_dot{};  // [rad/s]
};

/// z' = G u_j + F u_i for one pair: the l-psi model, and each row of the l-l
/// model (whose rows are the l' rows of two pairs).
template <class T>
PairRates_<T> pair_rates(const PairOutputs_<T>& z, const Twist_<T>& leader, const Twist_<T>& follower,
                         const T& d) {
  const PairModel_<T> m = pair_model(z, d);
  PairRates_<T> r;
  r.l_dot = m.g[0][0] * follower.v + m.g[0][1] * follower.omega + m.f[0][0] * leader.v +
            m.f[0][1] * leader.omega;
  r.psi_dot = m.g[1][0] * follower.v + m.g[1][1] * follower.omega + m.f[1][0] * leader.v +
              m.f[1][1] * leader.omega;
  return r;
}

/// l' alone (row 0 of the pair model). It has no division by l, so the l-l
/// rows can be evaluated at any geometry.
template <class T>
T distance_rate(const PairOutputs_<T>& z, const Twist_<T>& leader, const Twist_<T>& follower,
                const T& d) {
  using std::cos;
  using std::sin;
  return follower.v * cos(z.gamma) - leader.v * cos(z.psi) + d * follower.omega * sin(z.gamma);
}

}  // namespace lcform::controllers
