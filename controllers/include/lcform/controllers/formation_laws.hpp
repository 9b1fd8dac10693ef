// The followers' formation laws: separation-bearing (l-psi) to one leader and
// separation-separation (l-l) to two leaders, as pure templated functions.
// Seed eq. 7-11 (Desai, Ostrowski, Kumar 2001); docs/equations.md section 4.
//
// Each law asks z' = p for its outputs z, with p_i = k_i (z_d,i - z_i): every
// error then decays as e0 exp(-k t). That is a linear 2x2 system in the
// follower's (v, omega), solved here in closed form, never by dividing by
// cos(gamma) (which is no singularity of the law). Both systems are written
// in a normalised form with unknowns x = (v, d omega) [m/s, m/s] and rows
// without any 1/l, so that their determinant has no unit and does not scale
// with d or l: one threshold det_min fits every geometry.
// T = double or ceres::Jet: no state, allocation or exceptions; branches only
// on values.
#pragma once

#include <cmath>

#include "lcform/core/types.hpp"
#include "lcform/controllers/formation_geometry.hpp"
#include "lcform/controllers/small_solve.hpp"

namespace lcform::controllers {

/// When and how a law degrades (docs/equations.md section 4, "Singularities").
/// Below any threshold the step is solved by damped least squares on the
/// normalised system and the command is bounded; the result is flagged.
struct SingularityGuard {
  double l_min = 1e-3;       // [m] l below this: psi and gamma have no meaning
  double d_min = 1e-3;       // [m] head offset below this: omega = (d omega) / d blows up
  double det_min = 0.05;     // [-] |normalised det| below this: near-singular system
  double damping = 0.05;     // lambda [-] of the damped least squares on the normalised system
  double v_bound = 0.5;      // [m/s] bound on |v| of a singular step
  double omega_bound = 5.0;  // [rad/s] bound on |omega| of a singular step
};

/// Set-points and gains of the l-psi law. Templated on the scalar G (double
/// for the strategies, ceres::Jet for the tuner, which differentiates a run
/// with respect to them); the guard's thresholds stay double: they only
/// decide branches.
template <class G>
struct SeparationBearingLaw_ {
  G l_d = G(0.2);       // [m] distance set-point, leader centre to follower head
  G psi_d = G(kPi);     // [rad] bearing set-point; pi: head straight behind the leader
  G k_l = G(2.0);       // [1/s] decay rate of the distance error
  G k_psi = G(2.0);     // [1/s] decay rate of the bearing error
  SingularityGuard guard;
};
using SeparationBearingLaw = SeparationBearingLaw_<double>;

/// Set-points and gains of the l-l law; "a" and "b" are the follower's first
/// and second leader. Scalar G as for SeparationBearingLaw_.
template <class G>
struct SeparationSeparationLaw_ {
  G l_a_d = G(0.2);  // [m] distance set-point to leader a
  G l_b_d = G(0.2);  // [m] distance set-point to leader b
  G k_a = G(2.0);    // [1/s] decay rate of the error to leader a
  G k_b = G(2.0);    // [1/s] decay rate of the error to leader b
  SingularityGuard guard;
};
using SeparationSeparationLaw = SeparationSeparationLaw_<double>;

/// The follower's command of one step and what it was computed from.
template <class T>
struct FormationSolve_ {
  Twist_<T> command;        // (v [m/s], omega [rad/s])
  T normalised_det{};       // det of the normalised system [-]
  bool singular = false;    // solved by damped least squares and bounded
};

template <class T>
struct SeparationBearingResult_ : FormationSolve_<T> {
  PairOutputs_<T> outputs;  // measured l, psi, gamma to the leader
};

template <class T>
struct SeparationSeparationResult_ : FormationSolve_<T> {
  PairOutputs_<T> outputs_a;  // to leader a
  PairOutputs_<T> outputs_b;  // to leader b
};

/// Solves a normalised system A (v, d omega) = c. Regular: Cramer's rule, the
/// exact closed-form inverse. Singular (degenerate geometry flagged by the
/// caller, d < d_min, or |det A| < det_min): damped least squares, then
/// omega = (d omega) / max(d, d_min) and the bound of the guard.
template <class T>
FormationSolve_<T> solve_formation_system(const System2_<T>& system, const T& d,
                                          bool degenerate_geometry, const SingularityGuard& guard) {
  using std::abs;
  FormationSolve_<T> out;
  out.normalised_det = determinant(system);
  out.singular = degenerate_geometry || d < guard.d_min || abs(out.normalised_det) < guard.det_min;
  if (!out.singular) {
    const Vec2_<T> x = solve_cramer(system);
    out.command = Twist_<T>{x.x0, x.x1 / d};
    return out;
  }
  const Vec2_<T> x = solve_damped_least_squares(system, guard.damping);
  const T d_safe = d < guard.d_min ? T(guard.d_min) : d;
  out.command = bound_twist(Twist_<T>{x.x0, x.x1 / d_safe}, guard.v_bound, guard.omega_bound);
  return out;
}

/// Normalised l-psi system of follower j to leader i. The l row is
///   cos g v + sin g (d omega) = k_l (l_d - l) + v_i cos psi,
/// the psi row (the model's psi' row multiplied by l)
///   -sin g v + cos g (d omega) = l (k_psi wrap(psi_d - psi) + omega_i) - v_i sin psi.
/// A is a rotation: det = 1, and A^-1 = A^T, so Cramer's rule gives the
/// closed form v = cos g c0 - sin g c1, d omega = sin g c0 + cos g c1.
/// (In (v, omega) with the psi row unscaled the determinant is d / l.)
template <class T, class G>
System2_<T> separation_bearing_system(const PairOutputs_<T>& z, const Twist_<T>& leader,
                                      const SeparationBearingLaw_<G>& law) {
  using std::cos;
  using std::sin;
  const T cg = cos(z.gamma);
  const T sg = sin(z.gamma);
  const T psi_error = wrap_angle(T(law.psi_d - z.psi));
  System2_<T> s;
  s.a[0][0] = cg;
  s.a[0][1] = sg;
  s.a[1][0] = -sg;
  s.a[1][1] = cg;
  s.c[0] = law.k_l * (law.l_d - z.l) + leader.v * cos(z.psi);
  s.c[1] = z.l * (law.k_psi * psi_error + leader.omega) - leader.v * sin(z.psi);
  return s;
}

/// l-psi law of a follower (pose `follower`, head offset d [m]) to one leader
/// (pose, applied twist of this step). G: double, or T for gains as Jets.
template <class T, class G>
SeparationBearingResult_<T> separation_bearing_command(const Pose_<T>& leader,
                                                       const Twist_<T>& leader_twist,
                                                       const Pose_<T>& follower, const T& d,
                                                       const SeparationBearingLaw_<G>& law) {
  SeparationBearingResult_<T> out;
  out.outputs = pair_outputs(leader, follower, d);
  const System2_<T> system = separation_bearing_system(out.outputs, leader_twist, law);
  const bool degenerate = out.outputs.l < law.guard.l_min;
  static_cast<FormationSolve_<T>&>(out) = solve_formation_system(system, d, degenerate, law.guard);
  return out;
}

/// Normalised l-l system of follower k to leaders a and b: one l row per leader,
///   cos g_ak v + sin g_ak (d omega) = k_a (l_a_d - l_ak) + v_a cos psi_ak,
///   cos g_bk v + sin g_bk (d omega) = k_b (l_b_d - l_bk) + v_b cos psi_bk.
/// det = sin(g_bk - g_ak): zero when the head sees both leaders along one line.
/// (In (v, omega) the determinant is d sin(g_bk - g_ak).)
template <class T, class G>
System2_<T> separation_separation_system(const PairOutputs_<T>& za, const Twist_<T>& leader_a,
                                         const PairOutputs_<T>& zb, const Twist_<T>& leader_b,
                                         const SeparationSeparationLaw_<G>& law) {
  using std::cos;
  using std::sin;
  System2_<T> s;
  s.a[0][0] = cos(za.gamma);
  s.a[0][1] = sin(za.gamma);
  s.a[1][0] = cos(zb.gamma);
  s.a[1][1] = sin(zb.gamma);
  s.c[0] = law.k_a * (law.l_a_d - za.l) + leader_a.v * cos(za.psi);
  s.c[1] = law.k_b * (law.l_b_d - zb.l) + leader_b.v * cos(zb.psi);
  return s;
}

/// l-l law of a follower (pose, head offset d [m]) to leaders a and b (poses,
/// applied twists of this step). G: double, or T for gains as Jets.
template <class T, class G>
SeparationSeparationResult_<T> separation_separation_command(
    const Pose_<T>& leader_a, const Twist_<T>& twist_a, const Pose_<T>& leader_b,
    const Twist_<T>& twist_b, const Pose_<T>& follower, const T& d,
    const SeparationSeparationLaw_<G>& law) {
  SeparationSeparationResult_<T> out;
  out.outputs_a = pair_outputs(leader_a, follower, d);
  out.outputs_b = pair_outputs(leader_b, follower, d);
  const System2_<T> system =
      separation_separation_system(out.outputs_a, twist_a, out.outputs_b, twist_b, law);
  const bool degenerate = out.outputs_a.l < law.guard.l_min || out.outputs_b.l < law.guard.l_min;
  static_cast<FormationSolve_<T>&>(out) = solve_formation_system(system, d, degenerate, law.guard);
  return out;
}

}  // namespace lcform::controllers
