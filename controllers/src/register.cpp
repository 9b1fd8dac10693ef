#include "lcform/controllers/register.hpp"

namespace lcform::controllers {

void register_strategies(StrategyRegistry& /*registry*/) {}

}  // namespace lcform::controllers
