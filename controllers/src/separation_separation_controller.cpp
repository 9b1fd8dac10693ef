// Strategy shell "separation_separation" (docs/equations.md sections 3-4):
// options, the call of the pure l-l law and the report of its two constraints.
#include "lcform/controllers/separation_separation_controller.hpp"

#include "lcform/controllers/formation_placement.hpp"
#include "lcform/controllers/singularity_params.hpp"

namespace lcform::controllers {

template <class T>
const ParamTable<typename SeparationSeparationController_<T>::Options>&
SeparationSeparationController_<T>::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.tunable("l_a", &Options::l_a, "m", "distance set-point from the first leader's centre to the follower's head",
              Range::positive(), kRoleDistanceSetpoint)
        .tunable("l_b", &Options::l_b, "m", "distance set-point from the second leader's centre to the follower's head",
                 Range::positive(), kRoleDistanceSetpoint)
        .tunable("k_a", &Options::k_a, "1/s", "decay rate of the distance error to the first leader", Range::positive(),
                 kRoleDecayRate | kRoleDistanceGain)
        .tunable("k_b", &Options::k_b, "1/s", "decay rate of the distance error to the second leader",
                 Range::positive(), kRoleDecayRate | kRoleDistanceGain);
    declare_singularity_params(t);
    return t;
  }();
  return table;
}

template <class T>
SeparationSeparationController_<T>::SeparationSeparationController_(Options options)
    : law_{options.l_a, options.l_b, options.k_a, options.k_b, singularity_guard(options)} {}

template <class T>
FormationOutput_<T> SeparationSeparationController_<T>::command(const Pose_<T>& self,
                                                                std::span<const LeaderState_<T>> leaders,
                                                                std::span<ConstraintSample_<T>> constraints) {
  if (leaders.size() < 2) {
    // Misuse by the caller; stand still rather than read past the span.
    if (constraints.size() > 0) constraints[0] = {T(0.0), law_.l_a_d};
    if (constraints.size() > 1) constraints[1] = {T(0.0), law_.l_b_d};
    return {Twist_<T>{}, true};
  }
  const SeparationSeparationResult_<T> r = separation_separation_command(
      leaders[0].pose, leaders[0].applied, leaders[1].pose, leaders[1].applied, self, d_, law_);
  if (constraints.size() > 0) constraints[0] = {r.outputs_a.l, law_.l_a_d};
  if (constraints.size() > 1) constraints[1] = {r.outputs_b.l, law_.l_b_d};
  return {r.command, r.singular};
}

template <class T>
std::optional<Pose> SeparationSeparationController_<T>::place_on_setpoints(std::span<const Pose> leaders, double theta,
                                                                          bool mirror) const {
  if (leaders.size() < 2) return std::nullopt;
  return place_separation_separation({leaders[0].x, leaders[0].y}, {leaders[1].x, leaders[1].y}, value_of(law_.l_a_d),
                                     value_of(law_.l_b_d), theta, value_of(d_), mirror);
}

template class SeparationSeparationController_<double>;
template class SeparationSeparationController_<Jet>;

}  // namespace lcform::controllers
