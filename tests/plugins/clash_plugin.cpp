// A plugin for tests/test_plugins.cpp that registers a name lcform already
// has ("kanayama") beside a new one, and names another dropout fallback:
// nothing of it may be loaded.
#include "lcform/controllers/kanayama_controller.hpp"
#include "lcform/core/plugin.hpp"

LCFORM_PLUGIN("0.1") {
  registry.trackers.add_templated<lcform::controllers::KanayamaController_>("kanayama", "a second kanayama");
  registry.trackers.add_templated<lcform::controllers::KanayamaController_>("kanayama_clash_new", "a new name");
  registry.dropout_fallback = "kanayama_clash_new";
}
