// The plugin's one entry point: what `lcform ... --plugin libexternal_strategy.so`
// adds to the program's registry (lcform/core/plugin.hpp).
#include "lcform/core/plugin.hpp"

#include "saturated_bearing.hpp"
#include "vortex_field.hpp"

LCFORM_PLUGIN("1.0.0") {
  registry.references.add<external::VortexFieldGenerator>(
      "vortex_field", "vortex field round each obstacle towards the target (external example)");
  registry.formations.add_templated<external::SaturatedBearingController_>(
      "saturated_bearing", "l-psi law with saturated error feedback, k s tanh(e / s) (external example)");
}
