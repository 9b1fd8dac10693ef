// The singularity options shared by the formation strategies, declared once
// (docs/equations.md section 4, "Singularities"); see SingularityGuard in
// formation_laws.hpp for what each one does.
#pragma once

#include "lcform/core/params.hpp"
#include "lcform/controllers/formation_laws.hpp"

namespace lcform::controllers {

/// Declares l_min, d_min, det_min, damping, v_bound, omega_bound for any
/// Options struct that has members of those names.
template <class Options>
void declare_singularity_params(ParamTable<Options>& table) {
  // det_min must stay > 0: at det = 0 exactly Cramer's rule would divide by zero.
  const Range unit_interval_open_below{0.0, 1.0, true, false};
  table
      .real("l_min", &Options::l_min, "m",
            "distance below which psi and gamma are undefined; such a step is singular",
            Range::positive())
      .real("d_min", &Options::d_min, "m",
            "head offset below which omega = (d omega) / d is not formed; such a step is singular",
            Range::positive())
      .real("det_min", &Options::det_min, "",
            "normalised determinant (no unit, independent of d and l) below which a step is singular",
            unit_interval_open_below, kRoleSingularMargin)
      .real("damping", &Options::damping, "",
            "lambda of the damped least squares x = A^T (A A^T + lambda^2 I)^-1 c of a singular step",
            Range::positive())
      .real("v_bound", &Options::v_bound, "m/s", "bound on |v| of a singular step", Range::positive())
      .real("omega_bound", &Options::omega_bound, "rad/s", "bound on |omega| of a singular step",
            Range::positive());
}

template <class Options>
SingularityGuard singularity_guard(const Options& o) {
  return SingularityGuard{o.l_min, o.d_min, o.det_min, o.damping, o.v_bound, o.omega_bound};
}

}  // namespace lcform::controllers
