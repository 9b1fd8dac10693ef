// What makes a shared library an lcform plugin (docs/extending.md, "Plugins"):
// three exported C functions, which `lcform ... --plugin FILE` looks up by name.
//
//   const char* lcform_plugin_abi_tag();   the tag of lcform/core/abi.hpp it was built with
//   const char* lcform_plugin_version();   the plugin's own version, for provenance (optional)
//   void lcform_register_plugin(lcform::StrategyRegistry& registry);   adds its strategies
//
// The program checks the tag before it calls anything else, then calls the
// entry point once with an empty registry, and adds what it registered to
// its own, refusing a name that is already taken. LCFORM_PLUGIN writes all
// three:
//
//   #include "lcform/core/plugin.hpp"
//   LCFORM_PLUGIN("1.0.0") {
//     registry.references.add<MyGenerator>("my_generator", "what it does");
//   }
#pragma once

#include <string>

#include "lcform/core/abi.hpp"
#include "lcform/core/registry.hpp"

namespace lcform {

/// The exported names the program looks up.
inline constexpr const char* kPluginEntryPoint = "lcform_register_plugin";
inline constexpr const char* kPluginAbiTagFunction = "lcform_plugin_abi_tag";
inline constexpr const char* kPluginVersionFunction = "lcform_plugin_version";

using PluginEntryPoint = void (*)(StrategyRegistry&);
using PluginTextFunction = const char* (*)();

}  // namespace lcform

/// Exported with C linkage and default visibility (also under -fvisibility=hidden).
#define LCFORM_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

/// Declares this library an lcform plugin of version VERSION (a string
/// literal) and opens the body of its entry point, whose parameter is
/// `registry`. The tag is computed here, in the plugin's own code.
#define LCFORM_PLUGIN(VERSION)                                        \
  LCFORM_PLUGIN_EXPORT const char* lcform_plugin_abi_tag() {          \
    static const std::string tag = LCFORM_ABI_TAG;                    \
    return tag.c_str();                                               \
  }                                                                   \
  LCFORM_PLUGIN_EXPORT const char* lcform_plugin_version() { return VERSION; } \
  LCFORM_PLUGIN_EXPORT void lcform_register_plugin([[maybe_unused]] ::lcform::StrategyRegistry& registry)
