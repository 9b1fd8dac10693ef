// A robot's fixed description: footprint, head offset, wheels, limits and
// its safety filter.
#pragma once

#include <string>

#include "lcform/core/drive.hpp"
#include "lcform/core/strategy_config.hpp"
#include "lcform/core/types.hpp"

namespace lcform {

/// The safety margin [m]: a clearance between two robots' footprints below
/// which they are in danger of touching. Two robots that start closer than
/// this load with a warning (the start checks), and the compare suites'
/// danger zone (`safety_distance`, danger_time_share) defaults to it.
inline constexpr double kSafetyMargin = 0.05;

/// Footprints whose clearance is at most this [m] touch: the start checks
/// refuse them as overlapping. It absorbs the rounding of a placement on
/// set-points (a footprint exactly against another comes out some 1e-17 m
/// clear or in), far below any clearance a robot could keep.
inline constexpr double kTouchingClearance = 1e-9;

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
