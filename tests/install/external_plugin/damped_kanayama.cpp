// A tracking controller from outside lcform: Kanayama's law with the heading
// gain given by a damping ratio, k3 = 2 zeta sqrt(k2) (zeta = 1: critical
// damping of the lateral error, the paper's k3 = 10 for k2 = 25).
#include <cmath>

#include "lcform/controllers/kanayama_law.hpp"
#include "lcform/core/params.hpp"
#include "lcform/core/plugin.hpp"
#include "lcform/core/tracking_controller.hpp"

namespace {

class DampedKanayama final : public lcform::TrackingController {
 public:
  struct Options {
    double k1 = 2.0;    // [1/s]   along-track gain
    double k2 = 25.0;   // [1/m^2] lateral gain
    double zeta = 1.0;  // [-]     damping ratio of the lateral error
  };

  static const lcform::ParamTable<Options>& param_table() {
    static const lcform::ParamTable<Options> table = [] {
      lcform::ParamTable<Options> t;
      t.real("k1", &Options::k1, "1/s", "along-track gain", lcform::Range::positive())
          .real("k2", &Options::k2, "1/m^2", "lateral gain", lcform::Range::positive())
          .real("zeta", &Options::zeta, "", "damping ratio: k3 = 2 zeta sqrt(k2)", lcform::Range::positive());
      return t;
    }();
    return table;
  }

  explicit DampedKanayama(Options o) : gains_{o.k1, o.k2, 2.0 * o.zeta * std::sqrt(o.k2)} {}

  lcform::TrackingOutput command(const lcform::Pose& pose, const lcform::Reference& reference) override {
    const auto c = lcform::controllers::kanayama_command(pose, reference.pose, reference.v, reference.omega, gains_);
    return {c.twist, lcform::TrackingError{c.error.e1, c.error.e2, c.error.e3}};
  }

 private:
  lcform::controllers::KanayamaGains gains_;
};

}  // namespace

LCFORM_PLUGIN("2.0.0") {
  registry.trackers.add<DampedKanayama>("damped_kanayama", "Kanayama's law with k3 from a damping ratio (external plugin)");
}
