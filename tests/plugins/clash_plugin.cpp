// A plugin for tests/test_plugins.cpp that registers a name lcform already
// has ("kanayama") beside a new one: neither may be loaded.
#include "lcform/controllers/kanayama_controller.hpp"
#include "lcform/core/plugin.hpp"

LCFORM_PLUGIN("0.1") {
  registry.trackers.add<lcform::controllers::KanayamaController>("kanayama", "a second kanayama");
  registry.trackers.add<lcform::controllers::KanayamaController>("kanayama_clash_new", "a new name");
}
