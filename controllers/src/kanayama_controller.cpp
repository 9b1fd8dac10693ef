// Strategy shell "kanayama" (equations.md section 2): options and the call
// of the pure law kanayama_command.
#include "lcform/controllers/kanayama_controller.hpp"

namespace lcform::controllers {

const ParamTable<KanayamaController::Options>& KanayamaController::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.real("k1", &Options::k1, "1/s", "along-track gain: v = v_r cos e3 + k1 e1", Range::positive())
        .real("k2", &Options::k2, "1/m^2", "lateral gain: omega gets k2 v_r e2", Range::positive())
        .real("k3", &Options::k3, "1/m",
              "heading gain: omega gets k3 v_r sin e3; k3 = 2 sqrt(k2) is critical damping",
              Range::positive());
    return t;
  }();
  return table;
}

KanayamaController::KanayamaController(Options options)
    : options_(options), gains_{options.k1, options.k2, options.k3} {}

TrackingOutput KanayamaController::command(const Pose& pose, const Reference& reference) {
  const KanayamaCommand_<double> c =
      kanayama_command(pose, reference.pose, reference.v, reference.omega, gains_);
  TrackingOutput out;
  out.command = c.twist;
  out.error = TrackingError{c.error.e1, c.error.e2, c.error.e3};
  return out;
}

}  // namespace lcform::controllers
