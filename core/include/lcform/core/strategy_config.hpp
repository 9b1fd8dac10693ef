// A strategy chosen by its registered `type:` name, with its parameter values.
#pragma once

#include <string>

#include "lcform/core/params.hpp"

namespace lcform {

struct StrategyConfig {
  std::string type;    // empty: none (an optional strategy that is not used)
  ParamValues params;  // complete: every declared parameter, defaults filled in
};

}  // namespace lcform
