// Registers the controllers of this library by name.
#pragma once

#include "lcform/core/registry.hpp"

namespace lcform::controllers {

/// Adds "kanayama" to registry.trackers, "separation_bearing" and
/// "separation_separation" to registry.formations (the first is the dropout
/// fallback), and the built-in faults (faults.hpp) to registry.faults.
void register_strategies(StrategyRegistry& registry);

}  // namespace lcform::controllers
