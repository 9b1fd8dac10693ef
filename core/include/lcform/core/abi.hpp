// The ABI tag: what a plugin and the program that loads it must share for the
// plugin's C++ objects to be usable by the program (docs/extending.md,
// "Plugins"). A plugin is C++ code compiled against lcform's headers: it
// fills lcform's std::map-based registry, its strategies are lcform classes
// with vtables, and the tuner instantiates its templated laws on a
// ceres::Jet of a fixed size. So the two must agree on
//   - lcform's version (the headers' layouts; the SONAMEs name the same version),
//   - the compiler and its version (name mangling, vtable and exception ABI),
//   - the C++ standard library and its ABI (std::string, std::map, std::function),
//   - the size of the Jet the tuner uses.
// LCFORM_ABI_TAG expands to the tag of the binary that compiles it: the
// compiler pieces are macros, evaluated where the macro is used, so a plugin
// reports its own compiler, not the program's.
#pragma once

#include <string>

#include "lcform/core/scalar.hpp"
#include "lcform/core/version.hpp"

namespace lcform {

/// The number of partial derivatives a Jet carries (scalar.hpp): a plugin's
/// templated strategies are instantiated on ceres::Jet<double, kJetSize>.
inline constexpr int kAbiJetSize = kJetSize;

}  // namespace lcform

#define LCFORM_ABI_STRINGIFY_(x) #x
#define LCFORM_ABI_STRINGIFY(x) LCFORM_ABI_STRINGIFY_(x)

// clang defines __GNUC__ too: test it first.
#if defined(__clang__)
#define LCFORM_ABI_COMPILER                                                                  \
  "clang " LCFORM_ABI_STRINGIFY(__clang_major__) "." LCFORM_ABI_STRINGIFY(__clang_minor__) "." \
      LCFORM_ABI_STRINGIFY(__clang_patchlevel__)
#elif defined(__GNUC__)
#define LCFORM_ABI_COMPILER \
  "gcc " LCFORM_ABI_STRINGIFY(__GNUC__) "." LCFORM_ABI_STRINGIFY(__GNUC_MINOR__) "." LCFORM_ABI_STRINGIFY(__GNUC_PATCHLEVEL__)
#else
#define LCFORM_ABI_COMPILER "unknown compiler"
#endif

// <string> has defined the standard library's own macros.
#if defined(_LIBCPP_VERSION)
#define LCFORM_ABI_STDLIB "libc++ abi " LCFORM_ABI_STRINGIFY(_LIBCPP_ABI_VERSION)
#elif defined(__GLIBCXX__)
#define LCFORM_ABI_STDLIB "libstdc++ cxx11-abi " LCFORM_ABI_STRINGIFY(_GLIBCXX_USE_CXX11_ABI)
#else
#define LCFORM_ABI_STDLIB "unknown standard library"
#endif

/// The ABI tag of the binary that expands this, as a std::string, e.g.
/// "lcform 0.1.0; gcc 12.2.0; libstdc++ cxx11-abi 1; Jet size 8".
#define LCFORM_ABI_TAG                                                                              \
  (std::string("lcform " LCFORM_VERSION_STRING "; " LCFORM_ABI_COMPILER "; " LCFORM_ABI_STDLIB "; Jet size ") + \
   std::to_string(::lcform::kAbiJetSize))
