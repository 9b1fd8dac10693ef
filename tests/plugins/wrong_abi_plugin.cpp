// A plugin for tests/test_plugins.cpp that claims another ABI tag: the
// program must refuse it before it calls the entry point.
#include <stdexcept>

#include "lcform/core/plugin.hpp"

LCFORM_PLUGIN_EXPORT const char* lcform_plugin_abi_tag() {
  return "lcform 0.0.0; gcc 1.2.3; libstdc++ cxx11-abi 0; Jet size 99";
}

LCFORM_PLUGIN_EXPORT void lcform_register_plugin(lcform::StrategyRegistry&) {
  throw std::logic_error("the entry point of a plugin with a wrong ABI tag was called");
}
