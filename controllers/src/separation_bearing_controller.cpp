// Strategy shell "separation_bearing" (docs/equations.md sections 3-4):
// options, the call of the pure l-psi law and the report of its two constraints.
#include "lcform/controllers/separation_bearing_controller.hpp"

#include "lcform/controllers/formation_placement.hpp"
#include "lcform/controllers/singularity_params.hpp"

namespace lcform::controllers {

template <class T>
const ParamTable<typename SeparationBearingController_<T>::Options>& SeparationBearingController_<T>::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.tunable("l", &Options::l, "m", "distance set-point from the leader's centre to the follower's head",
              Range::positive(), kRoleDistanceSetpoint)
        .tunable_degrees("psi_deg", &Options::psi,
                         "bearing set-point psi = atan2(p_leader - head) - theta_leader + 180 deg; "
                         "180 = straight behind the leader",
                         Range::closed(-360.0, 360.0), kRoleBearingSetpoint)
        .tunable("k_l", &Options::k_l, "1/s", "decay rate of the distance error", Range::positive(),
                 kRoleDecayRate | kRoleDistanceGain)
        .tunable("k_psi", &Options::k_psi, "1/s", "decay rate of the bearing error", Range::positive(),
                 kRoleDecayRate | kRoleBearingGain);
    declare_singularity_params(t);
    return t;
  }();
  return table;
}

template <class T>
SeparationBearingController_<T>::SeparationBearingController_(Options options)
    : law_{options.l, options.psi, options.k_l, options.k_psi, singularity_guard(options)} {}

template <class T>
FormationOutput_<T> SeparationBearingController_<T>::command(const Pose_<T>& self,
                                                             std::span<const LeaderState_<T>> leaders,
                                                             std::span<ConstraintSample_<T>> constraints) {
  const T psi_setpoint = wrap_angle(law_.psi_d);
  if (leaders.empty()) {
    // Misuse by the caller; stand still rather than read past the span.
    if (constraints.size() > 0) constraints[0] = {T(0.0), law_.l_d};
    if (constraints.size() > 1) constraints[1] = {T(0.0), psi_setpoint};
    return {Twist_<T>{}, true};
  }
  const SeparationBearingResult_<T> r =
      separation_bearing_command(leaders[0].pose, leaders[0].applied, self, d_, law_);
  if (constraints.size() > 0) constraints[0] = {r.outputs.l, law_.l_d};
  if (constraints.size() > 1) constraints[1] = {r.outputs.psi, psi_setpoint};
  return {r.command, r.singular};
}

template <class T>
std::optional<Pose> SeparationBearingController_<T>::place_on_setpoints(std::span<const Pose> leaders, double theta,
                                                                       bool /*mirror*/) const {
  if (leaders.empty()) return std::nullopt;
  return place_separation_bearing(leaders[0], value_of(law_.l_d), value_of(law_.psi_d), theta, value_of(d_));
}

template class SeparationBearingController_<double>;
template class SeparationBearingController_<Jet>;

}  // namespace lcform::controllers
