// The registry of every strategy lcform ships, filled by each library's
// explicit registration call, and of every plugin loaded (plugins.hpp).
#pragma once

#include "lcform/core/registry.hpp"

namespace lcform::experiments {

/// Controllers, formation presets and reference generators, by name: the
/// built-in ones and those of every plugin loaded so far (load_plugin).
const StrategyRegistry& strategies();

}  // namespace lcform::experiments
