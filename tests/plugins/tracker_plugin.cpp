// A plugin for tests/test_plugins.cpp: Kanayama's law under another name, so
// that a run through the plugin must equal the built-in run bit for bit.
#include "lcform/controllers/kanayama_controller.hpp"
#include "lcform/core/plugin.hpp"

LCFORM_PLUGIN("1.2.3") {
  registry.trackers.add_templated<lcform::controllers::KanayamaController_>(
      "kanayama_plugin", "Kanayama's tracking law, registered by a test plugin");
}
