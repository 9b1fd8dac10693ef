// One follower of a formation graph, as a scenario gives it (`formation.followers`,
// or a formation schedule's new graph).
#pragma once

#include <vector>

#include "lcform/core/strategy_config.hpp"

namespace lcform {

/// One follower of a formation graph: robot index, its leaders (indices of
/// robots of its team that come before it) and the law that keeps its constraints.
struct FollowerConfig {
  int robot = -1;
  std::vector<int> leaders;
  StrategyConfig law;
};

}  // namespace lcform
