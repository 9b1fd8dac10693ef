// Interface of the leader's tracking controller (the paper: Kanayama's law,
// docs/equations.md section 2), on the scalar T: double for runs, Jet for the
// tuner's derivatives. A strategy written on the scalar template implements
// TrackingController_<T> for both (registry.hpp: add_templated); a double-only
// strategy implements TrackingController and is differentiated numerically.
#pragma once

#include "lcform/core/reference_generator.hpp"
#include "lcform/core/scalar.hpp"
#include "lcform/core/types.hpp"

namespace lcform {

/// Tracking error in the robot's frame (seed eq. 2-3): e1 along, e2 across [m], e3 heading [rad].
template <class T>
struct TrackingError_ {
  T e1{};
  T e2{};
  T e3{};
};
using TrackingError = TrackingError_<double>;

template <class T>
struct TrackingOutput_ {
  Twist_<T> command;
  TrackingError_<T> error;
};
using TrackingOutput = TrackingOutput_<double>;

template <class T>
class TrackingController_ {
 public:
  virtual ~TrackingController_() = default;
  /// Command for a robot at `pose` to track `reference`. No allocation, no exceptions.
  virtual TrackingOutput_<T> command(const Pose_<T>& pose, const Reference_<T>& reference) = 0;
};
using TrackingController = TrackingController_<double>;

}  // namespace lcform
