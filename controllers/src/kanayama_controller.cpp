// Strategy shell "kanayama" (docs/equations.md section 2): its declared options.
#include "lcform/controllers/kanayama_controller.hpp"

namespace lcform::controllers {

template <class T>
const ParamTable<typename KanayamaController_<T>::Options>& KanayamaController_<T>::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.tunable("k1", &Options::k1, "1/s", "along-track gain: v = v_r cos e3 + k1 e1", Range::positive(), kRoleDecayRate)
        .tunable("k2", &Options::k2, "1/m^2", "lateral gain: omega gets k2 v_r e2", Range::positive())
        .tunable("k3", &Options::k3, "1/m", "heading gain: omega gets k3 v_r sin e3; k3 = 2 sqrt(k2) is critical damping",
                 Range::positive());
    return t;
  }();
  return table;
}

template class KanayamaController_<double>;
template class KanayamaController_<Jet>;

}  // namespace lcform::controllers
