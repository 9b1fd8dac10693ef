// The seed's three formation topologies (its Fig. 3) as named presets.
#pragma once

#include "lcform/core/registry.hpp"

namespace lcform::controllers {

/// Adds SB12C_SB13C, SB12C_SB23C and SB12C_SB13SB23C to registry.formation_presets.
void register_formation_presets(StrategyRegistry& registry);

}  // namespace lcform::controllers
