#include "lcform/experiments/strategies.hpp"

#include "lcform/controllers/formation_presets.hpp"
#include "lcform/controllers/register.hpp"
#include "lcform/planners/register.hpp"

namespace lcform::experiments {

const StrategyRegistry& strategies() {
  static const StrategyRegistry registry = [] {
    StrategyRegistry r;
    controllers::register_strategies(r);
    controllers::register_formation_presets(r);
    planners::register_strategies(r);
    return r;
  }();
  return registry;
}

}  // namespace lcform::experiments
