#include "lcform/planners/register.hpp"

namespace lcform::planners {

void register_strategies(StrategyRegistry& /*registry*/) {}

}  // namespace lcform::planners
