// Registers the controllers of this library by name.
#pragma once

#include "lcform/core/registry.hpp"

namespace lcform::controllers {

/// Adds "kanayama" to registry.trackers and "separation_bearing",
/// "separation_separation" to registry.formations.
void register_strategies(StrategyRegistry& registry);

}  // namespace lcform::controllers
