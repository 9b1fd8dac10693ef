// Look-ups on a scenario's teams (scenario.hpp).
#include "lcform/core/scenario.hpp"

namespace lcform {

int Scenario::team_of(int robot) const {
  for (std::size_t k = 0; k < teams.size(); ++k)
    if (teams[k].contains(robot)) return static_cast<int>(k);
  return -1;
}

const FollowerConfig* Scenario::follower_of(int robot) const {
  const int k = team_of(robot);
  if (k < 0) return nullptr;
  for (const FollowerConfig& f : teams[static_cast<std::size_t>(k)].followers)
    if (f.robot == robot) return &f;
  return nullptr;
}

}  // namespace lcform
