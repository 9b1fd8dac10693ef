// Strategy shell "kanayama": the leader's tracking controller, holding the
// gains of Kanayama's law (docs/equations.md section 2, seed eq. 2-4).
//
// The law itself is the pure function kanayama_command in kanayama_law.hpp;
// this class only binds it to the TrackingController_<T> interface and
// declares its options once, with units and ranges, for scenario files and
// the tuner. Written on the scalar T: double for runs, Jet for the tuner,
// whose Jet instance carries the tuned gains' derivatives.
#pragma once

#include "lcform/core/params.hpp"
#include "lcform/core/tracking_controller.hpp"
#include "lcform/controllers/kanayama_law.hpp"

namespace lcform::controllers {

template <class T>
class KanayamaController_ final : public TrackingController_<T> {
 public:
  /// Defaults suit a reference speed near 0.2 m/s: the lateral error is then a
  /// second-order system with omega_n = v_r sqrt(k2) = 1 rad/s and
  /// zeta = k3 / (2 sqrt(k2)) = 1 (critical damping, no overshoot).
  struct Options {
    T k1 = T(2.0);   // [1/s]   along-track gain: e1 decays with a 0.5 s time constant
    T k2 = T(25.0);  // [1/m^2] lateral gain
    T k3 = T(10.0);  // [1/m]   heading gain, 2 sqrt(k2): critical damping
  };

  static const ParamTable<Options>& param_table();

  explicit KanayamaController_(Options options) : options_(options), gains_{options.k1, options.k2, options.k3} {}

  TrackingOutput_<T> command(const Pose_<T>& pose, const Reference_<T>& reference) override {
    const KanayamaCommand_<T> c = kanayama_command(pose, reference.pose, reference.v, reference.omega, gains_);
    return TrackingOutput_<T>{c.twist, TrackingError_<T>{c.error.e1, c.error.e2, c.error.e3}};
  }

  const Options& options() const { return options_; }

 private:
  Options options_;
  KanayamaGains_<T> gains_;
};
using KanayamaController = KanayamaController_<double>;

extern template class KanayamaController_<double>;
extern template class KanayamaController_<Jet>;

}  // namespace lcform::controllers
