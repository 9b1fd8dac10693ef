// The registry of every strategy lcform ships, filled by each library's
// explicit registration call.
#pragma once

#include "lcform/core/registry.hpp"

namespace lcform::experiments {

/// Controllers, formation presets and reference generators, by name.
const StrategyRegistry& strategies();

}  // namespace lcform::experiments
