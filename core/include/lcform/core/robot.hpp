// A robot's fixed description: footprint, head offset, wheels, limits and
// its safety filter.
#pragma once

#include <string>

#include "lcform/core/drive.hpp"
#include "lcform/core/strategy_config.hpp"
#include "lcform/core/types.hpp"

namespace lcform {

struct RobotSpec {
  std::string name;
  Pose initial_pose;               // [m, m, rad]
  double radius = 0.05;            // footprint disc radius [m]
  double head_offset = 0.05;       // d: centre to head point [m] (docs/equations.md 1)
  double wheel_separation = 0.1;   // 2r: distance between the wheels [m]
  DriveLimits limits;
  /// The robot's safety filter (safety_filter.hpp) between its law and its
  /// limits; `type` empty: none.
  StrategyConfig safety_filter;

  double half_wheel_separation() const { return 0.5 * wheel_separation; }
};

}  // namespace lcform
