// Interface of the leader's tracking controller (the paper: Kanayama's law,
// equations.md section 2).
#pragma once

#include "lcform/core/reference_generator.hpp"
#include "lcform/core/types.hpp"

namespace lcform {

/// Tracking error in the robot's frame (seed eq. 2-3): e1 along, e2 across [m], e3 heading [rad].
struct TrackingError {
  double e1 = 0.0;
  double e2 = 0.0;
  double e3 = 0.0;
};

struct TrackingOutput {
  Twist command;
  TrackingError error;
};

class TrackingController {
 public:
  virtual ~TrackingController() = default;
  /// Command for a robot at `pose` to track `reference`. No allocation, no exceptions.
  virtual TrackingOutput command(const Pose& pose, const Reference& reference) = 0;
};

}  // namespace lcform
