// Formation law "saturated_bearing": the follower keeps a distance l and a
// bearing psi to one leader, as lcform's separation_bearing (the l-psi law of
// the seed paper, eq. 7-11; lcform's docs/equations.md section 4), but the
// error feedback saturates: it asks
//
//   l'   = k_l   s_l   tanh((l_d - l) / s_l)
//   psi' = k_psi s_psi tanh(wrap(psi_d - psi) / s_psi)
//
// instead of l' = k_l (l_d - l), psi' = k_psi wrap(psi_d - psi). Near the
// set-points (|error| << s) each error still decays as exp(-k t); a large
// error (a follower started off its place, pushed, or left behind in a tight
// turn) is closed at the bounded rate k s [m/s, rad/s] instead of one
// proportional to it, which keeps the wheels within their limits.
//
// Two parts, as every law of lcform:
// - the law, a pure function templated on the scalar (double for runs,
//   ceres::Jet for the tuner's exact derivatives): saturated_bearing_command;
// - the strategy shell, a class template on the same scalar with its Options
//   and their param_table(), which binds the law to the
//   lcform::FormationController_<T> interface.
// It reuses lcform's installed building blocks: the measured outputs
// (pair_outputs), the 2x2 system and its guarded solution
// (solve_formation_system), the set-point placement and the singularity
// options (lcform/controllers/*.hpp).
#pragma once

#include <cmath>
#include <optional>
#include <span>

#include "lcform/controllers/formation_laws.hpp"
#include "lcform/controllers/formation_placement.hpp"
#include "lcform/controllers/singularity_params.hpp"
#include "lcform/core/formation_controller.hpp"
#include "lcform/core/params.hpp"

namespace external {

/// Set-points, gains and saturation widths. G: the gains' scalar (double, or
/// a Jet when the tuner differentiates with respect to them).
template <class G>
struct SaturatedBearingLaw_ {
  G l_d = G(0.2);          // [m] distance set-point, leader centre to follower head
  G psi_d = G(lcform::kPi);  // [rad] bearing set-point
  G k_l = G(2.0);          // [1/s] decay rate of a small distance error
  G k_psi = G(2.0);        // [1/s] decay rate of a small bearing error
  double s_l = 0.05;       // [m] distance error at which the feedback starts to saturate
  double s_psi = 0.35;     // [rad] bearing error at which the feedback starts to saturate
  lcform::controllers::SingularityGuard guard;
};

/// The law: the command of a follower (pose `follower`, head offset d [m]) to
/// its leader (pose, applied twist of this step). The l-psi system of
/// separation_bearing_system with the saturated rates above; solved in closed
/// form (the system's matrix is a rotation, det = 1) unless the geometry is
/// degenerate. No state, no allocation; branches only on values.
template <class T, class G>
lcform::controllers::SeparationBearingResult_<T> saturated_bearing_command(
    const lcform::Pose_<T>& leader, const lcform::Twist_<T>& leader_twist, const lcform::Pose_<T>& follower,
    const T& d, const SaturatedBearingLaw_<G>& law) {
  using std::cos;
  using std::sin;
  using std::tanh;  // ceres::tanh for Jets, found by argument-dependent lookup
  namespace c = lcform::controllers;
  c::SeparationBearingResult_<T> out;
  out.outputs = c::pair_outputs(leader, follower, d);
  const c::PairOutputs_<T>& z = out.outputs;  // measured l [m], psi [rad], gamma [rad]
  const T l_rate = law.k_l * law.s_l * tanh((law.l_d - z.l) / law.s_l);                                // [m/s]
  const T psi_rate = law.k_psi * law.s_psi * tanh(lcform::wrap_angle(T(law.psi_d - z.psi)) / law.s_psi);  // [rad/s]
  const T cg = cos(z.gamma), sg = sin(z.gamma);
  c::System2_<T> system;
  system.a[0][0] = cg;
  system.a[0][1] = sg;
  system.a[1][0] = -sg;
  system.a[1][1] = cg;
  system.c[0] = l_rate + leader_twist.v * cos(z.psi);
  system.c[1] = z.l * (psi_rate + leader_twist.omega) - leader_twist.v * sin(z.psi);
  const bool degenerate = z.l < law.guard.l_min;
  static_cast<c::FormationSolve_<T>&>(out) = c::solve_formation_system(system, d, degenerate, law.guard);
  return out;
}

/// The strategy shell, on the scalar T (registered with add_templated, so that
/// both SaturatedBearingController_<double> and <Jet> exist).
template <class T>
class SaturatedBearingController_ final : public lcform::FormationController_<T> {
 public:
  struct Options {
    T l = T(0.2);            // [m] distance set-point
    T psi = T(lcform::kPi);  // [rad] bearing set-point (file key psi_deg, degrees)
    T k_l = T(2.0);          // [1/s]
    T k_psi = T(2.0);        // [1/s]
    double l_saturation = 0.05;  // [m]
    double psi_saturation = 0.35;  // [rad] (file key psi_saturation_deg, degrees; 0.35 rad ~ 20 deg)
    // Singularity handling, as lcform's own laws (declare_singularity_params).
    double l_min = 1e-3, d_min = 1e-3, det_min = 0.05, damping = 0.05, v_bound = 0.5, omega_bound = 5.0;
  };

  /// Every option, declared once: its file key, unit, description, range and
  /// role (what lcform's checks and the dropout fallback need to know).
  static const lcform::ParamTable<Options>& param_table() {
    using lcform::Range;
    static const lcform::ParamTable<Options> table = [] {
      lcform::ParamTable<Options> t;
      t.tunable("l", &Options::l, "m", "distance set-point from the leader's centre to the follower's head",
                Range::positive(), lcform::kRoleDistanceSetpoint)
          .tunable_degrees("psi_deg", &Options::psi, "bearing set-point (180 = straight behind the leader)",
                           Range::closed(-360.0, 360.0), lcform::kRoleBearingSetpoint)
          .tunable("k_l", &Options::k_l, "1/s", "decay rate of a small distance error", Range::positive(),
                   lcform::kRoleDecayRate | lcform::kRoleDistanceGain)
          .tunable("k_psi", &Options::k_psi, "1/s", "decay rate of a small bearing error", Range::positive(),
                   lcform::kRoleDecayRate | lcform::kRoleBearingGain)
          .real("l_saturation", &Options::l_saturation, "m",
                "distance error beyond which it is closed at the bounded rate k_l l_saturation", Range::positive())
          .degrees("psi_saturation_deg", &Options::psi_saturation,
                   "bearing error beyond which it is closed at the bounded rate k_psi psi_saturation",
                   Range{0.0, 180.0, true, false});
      lcform::controllers::declare_singularity_params(t);
      return t;
    }();
    return table;
  }

  explicit SaturatedBearingController_(Options o)
      : law_{o.l, o.psi, o.k_l, o.k_psi, o.l_saturation, o.psi_saturation,
             lcform::controllers::singularity_guard(o)} {}

  int num_leaders() const override { return 1; }
  int num_constraints() const override { return 2; }
  /// 0: the distance to leader slot 0, 1: the bearing to it.
  lcform::ConstraintInfo constraint(int index) const override {
    return index == 1 ? lcform::ConstraintInfo{lcform::ConstraintKind::bearing, 0}
                      : lcform::ConstraintInfo{lcform::ConstraintKind::distance, 0};
  }
  void setup(const lcform::FollowerGeometry& geometry) override { d_ = T(geometry.head_offset); }

  lcform::FormationOutput_<T> command(const lcform::Pose_<T>& self, std::span<const lcform::LeaderState_<T>> leaders,
                                      std::span<lcform::ConstraintSample_<T>> constraints) override {
    const T psi_setpoint = lcform::wrap_angle(law_.psi_d);
    if (leaders.empty() || constraints.size() < 2) return {lcform::Twist_<T>{}, true};  // misuse: stand still
    const auto r = saturated_bearing_command(leaders[0].pose, leaders[0].applied, self, d_, law_);
    constraints[0] = {r.outputs.l, law_.l_d};
    constraints[1] = {r.outputs.psi, psi_setpoint};
    return {r.command, r.singular};
  }

  /// The set-points' geometry is the l-psi law's: one solution, `mirror` ignored.
  std::optional<lcform::Pose> place_on_setpoints(std::span<const lcform::Pose> leaders, double theta,
                                                 bool /*mirror*/) const override {
    if (leaders.empty()) return std::nullopt;
    return lcform::controllers::place_separation_bearing(leaders[0], lcform::value_of(law_.l_d),
                                                         lcform::value_of(law_.psi_d), theta, lcform::value_of(d_));
  }

 private:
  SaturatedBearingLaw_<T> law_;
  T d_ = T(lcform::FollowerGeometry{}.head_offset);  // [m], until setup gives the robot's own
};

}  // namespace external
