// Strategy shell "separation_bearing" (equations.md sections 3-4): options,
// the call of the pure l-psi law and the report of its two constraints.
#include "lcform/controllers/separation_bearing_controller.hpp"

#include "lcform/controllers/formation_placement.hpp"
#include "lcform/controllers/singularity_params.hpp"

namespace lcform::controllers {

const ParamTable<SeparationBearingController::Options>& SeparationBearingController::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.real("l", &Options::l, "m", "distance set-point from the leader's centre to the follower's head",
           Range::positive())
        .degrees("psi_deg", &Options::psi,
                 "bearing set-point psi = atan2(p_leader - head) - theta_leader + 180 deg; "
                 "180 = straight behind the leader",
                 Range::closed(-360.0, 360.0))
        .real("k_l", &Options::k_l, "1/s", "decay rate of the distance error", Range::positive())
        .real("k_psi", &Options::k_psi, "1/s", "decay rate of the bearing error", Range::positive());
    declare_singularity_params(t);
    return t;
  }();
  return table;
}

SeparationBearingController::SeparationBearingController(Options options)
    : law_{options.l, options.psi, options.k_l, options.k_psi, singularity_guard(options)} {}

ConstraintInfo SeparationBearingController::constraint(int index) const {
  return index == 1 ? ConstraintInfo{ConstraintKind::bearing, 0}
                    : ConstraintInfo{ConstraintKind::distance, 0};
}

void SeparationBearingController::setup(const FollowerGeometry& geometry) {
  d_ = geometry.head_offset;
}

FormationOutput SeparationBearingController::command(const Pose& self,
                                                     std::span<const LeaderState> leaders,
                                                     std::span<ConstraintSample> constraints) {
  const double psi_setpoint = wrap_angle(law_.psi_d);
  if (leaders.empty()) {
    // Misuse by the caller; stand still rather than read past the span.
    if (constraints.size() > 0) constraints[0] = {0.0, law_.l_d};
    if (constraints.size() > 1) constraints[1] = {0.0, psi_setpoint};
    return {Twist{}, true};
  }
  const SeparationBearingResult_<double> r =
      separation_bearing_command(leaders[0].pose, leaders[0].applied, self, d_, law_);
  if (constraints.size() > 0) constraints[0] = {r.outputs.l, law_.l_d};
  if (constraints.size() > 1) constraints[1] = {r.outputs.psi, psi_setpoint};
  return {r.command, r.singular};
}

std::optional<Pose> SeparationBearingController::place_on_setpoints(std::span<const Pose> leaders,
                                                                    double theta,
                                                                    bool /*mirror*/) const {
  if (leaders.empty()) return std::nullopt;
  return place_separation_bearing(leaders[0], law_.l_d, law_.psi_d, theta, d_);
}

}  // namespace lcform::controllers
