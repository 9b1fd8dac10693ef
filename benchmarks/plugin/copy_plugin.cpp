// A plugin for bench_plugin.cpp: the built-in Kanayama, l-psi and l-l
// strategies compiled a second time, into this library, and registered as
// kanayama_copy, separation_bearing_copy and separation_separation_copy.
// CMakeLists.txt compiles this file and the three shells' sources of
// controllers/src with `controllers` defined as `plugin_copy`, so the copies
// live in lcform::plugin_copy and share no symbol with the program's
// lcform::controllers: every instruction of a copy's step runs from this
// library.
#include "lcform/controllers/kanayama_controller.hpp"
#include "lcform/controllers/separation_bearing_controller.hpp"
#include "lcform/controllers/separation_separation_controller.hpp"
#include "lcform/core/plugin.hpp"

LCFORM_PLUGIN("bench") {
  registry.trackers.add_templated<lcform::controllers::KanayamaController_>("kanayama_copy", "kanayama, built into a plugin");
  registry.formations.add_templated<lcform::controllers::SeparationBearingController_>(
      "separation_bearing_copy", "separation_bearing, built into a plugin");
  registry.formations.add_templated<lcform::controllers::SeparationSeparationController_>(
      "separation_separation_copy", "separation_separation, built into a plugin");
}
