// Strategy shell "kanayama": the leader's tracking controller, holding the
// gains of Kanayama's law (equations.md section 2, seed eq. 2-4).
//
// The law itself is the pure function kanayama_command in kanayama_law.hpp;
// this class only binds it to the TrackingController interface and declares
// its options once, with units and ranges, for scenario files and the tuner.
#pragma once

#include "lcform/core/params.hpp"
#include "lcform/core/tracking_controller.hpp"
#include "lcform/controllers/kanayama_law.hpp"

namespace lcform::controllers {

class KanayamaController final : public TrackingController {
 public:
  /// Defaults suit a reference speed near 0.2 m/s: the lateral error is then a
  /// second-order system with omega_n = v_r sqrt(k2) = 1 rad/s and
  /// zeta = k3 / (2 sqrt(k2)) = 1 (critical damping, no overshoot).
  struct Options {
    double k1 = 2.0;   // [1/s]   along-track gain: e1 decays with a 0.5 s time constant
    double k2 = 25.0;  // [1/m^2] lateral gain
    double k3 = 10.0;  // [1/m]   heading gain, 2 sqrt(k2): critical damping
  };

  static const ParamTable<Options>& param_table();

  explicit KanayamaController(Options options);

  TrackingOutput command(const Pose& pose, const Reference& reference) override;

  const Options& options() const { return options_; }

 private:
  Options options_;
  KanayamaGains gains_;
};

}  // namespace lcform::controllers
