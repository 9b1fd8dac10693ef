// A plugin for tests/test_plugins.cpp with the right ABI tag but no entry point.
#include "lcform/core/plugin.hpp"

LCFORM_PLUGIN_EXPORT const char* lcform_plugin_abi_tag() {
  static const std::string tag = LCFORM_ABI_TAG;
  return tag.c_str();
}
