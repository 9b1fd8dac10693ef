// Strategy shell "separation_separation" (equations.md sections 3-4): options,
// the call of the pure l-l law and the report of its two constraints.
#include "lcform/controllers/separation_separation_controller.hpp"

#include "lcform/controllers/formation_placement.hpp"
#include "lcform/controllers/singularity_params.hpp"

namespace lcform::controllers {

const ParamTable<SeparationSeparationController::Options>&
SeparationSeparationController::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.real("l_a", &Options::l_a, "m",
           "distance set-point from the first leader's centre to the follower's head",
           Range::positive())
        .real("l_b", &Options::l_b, "m",
              "distance set-point from the second leader's centre to the follower's head",
              Range::positive())
        .real("k_a", &Options::k_a, "1/s", "decay rate of the distance error to the first leader",
              Range::positive())
        .real("k_b", &Options::k_b, "1/s", "decay rate of the distance error to the second leader",
              Range::positive());
    declare_singularity_params(t);
    return t;
  }();
  return table;
}

SeparationSeparationController::SeparationSeparationController(Options options)
    : law_{options.l_a, options.l_b, options.k_a, options.k_b, singularity_guard(options)} {}

ConstraintInfo SeparationSeparationController::constraint(int index) const {
  return ConstraintInfo{ConstraintKind::distance, index == 1 ? 1 : 0};
}

void SeparationSeparationController::setup(const FollowerGeometry& geometry) {
  d_ = geometry.head_offset;
}

FormationOutput SeparationSeparationController::command(const Pose& self,
                                                        std::span<const LeaderState> leaders,
                                                        std::span<ConstraintSample> constraints) {
  if (leaders.size() < 2) {
    // Misuse by the caller; stand still rather than read past the span.
    if (constraints.size() > 0) constraints[0] = {0.0, law_.l_a_d};
    if (constraints.size() > 1) constraints[1] = {0.0, law_.l_b_d};
    return {Twist{}, true};
  }
  const SeparationSeparationResult_<double> r = separation_separation_command(
      leaders[0].pose, leaders[0].applied, leaders[1].pose, leaders[1].applied, self, d_, law_);
  if (constraints.size() > 0) constraints[0] = {r.outputs_a.l, law_.l_a_d};
  if (constraints.size() > 1) constraints[1] = {r.outputs_b.l, law_.l_b_d};
  return {r.command, r.singular};
}

std::optional<Pose> SeparationSeparationController::place_on_setpoints(
    std::span<const Pose> leaders, double theta, bool mirror) const {
  if (leaders.size() < 2) return std::nullopt;
  return place_separation_separation({leaders[0].x, leaders[0].y}, {leaders[1].x, leaders[1].y},
                                     law_.l_a_d, law_.l_b_d, theta, d_, mirror);
}

}  // namespace lcform::controllers
