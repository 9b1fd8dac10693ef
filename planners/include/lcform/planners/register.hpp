// Registers the reference generators of this library by name.
#pragma once

#include "lcform/core/registry.hpp"

namespace lcform::planners {

/// Adds "limit_cycle", "line", "circle", "figure_eight" and "waypoints" to registry.references.
void register_strategies(StrategyRegistry& registry);

}  // namespace lcform::planners
