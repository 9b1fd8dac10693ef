#include "lcform/experiments/strategies.hpp"

#include "lcform/controllers/formation_presets.hpp"
#include "lcform/controllers/register.hpp"
#include "lcform/planners/register.hpp"
#include "strategies_internal.hpp"

namespace lcform::experiments {

StrategyRegistry& detail::mutable_strategies() {
  static StrategyRegistry registry = [] {
    StrategyRegistry r;
    controllers::register_strategies(r);
    controllers::register_formation_presets(r);
    planners::register_strategies(r);
    return r;
  }();
  return registry;
}

const StrategyRegistry& strategies() { return detail::mutable_strategies(); }

}  // namespace lcform::experiments
