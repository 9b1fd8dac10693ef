// The trajectory hash of a run (summary.json's provenance.trajectory_hash,
// results.csv's trajectory_hash): FNV-1a 64 over the IEEE-754 bit patterns,
// as little-endian bytes, of every recorded robot row in order (step by step,
// robots in order): t, x, y, theta (the true pose) and v, omega (the applied
// command). Equal hashes mean bit-identical trajectories; timing plays no part.
// The rows are the Recorder's: every simulation.record_every-th step and the
// final frame, so the observer below and a recorded run give the same hash.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include "lcform/core/simulator.hpp"

namespace lcform {

class TrajectoryHash {
 public:
  void add(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    for (int b = 0; b < 8; ++b, bits >>= 8) {
      h_ ^= bits & 0xFFu;
      h_ *= 1099511628211ull;
    }
  }
  void add_row(double t, const Pose& pose, const Twist& applied) {
    add(t);
    add(pose.x);
    add(pose.y);
    add(pose.theta);
    add(applied.v);
    add(applied.omega);
  }
  /// 16 hex digits.
  std::string hex() const;

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

/// Hashes a run as it goes (the Recorder's rows), without recording it.
class TrajectoryHasher : public StepObserver {
 public:
  explicit TrajectoryHasher(const Simulator& simulator) : every_(simulator.scenario().simulation.record_every) {}
  void on_step(const Simulator& simulator, const StepFrame& frame) override {
    const bool last = simulator.status() != RunStatus::running;
    if (frame.step % every_ != 0 && !last) return;
    for (const RobotFrame& rf : frame.robots) hash_.add_row(frame.t, rf.pose, rf.applied);
  }
  std::string hex() const { return hash_.hex(); }

 private:
  int every_ = 1;
  TrajectoryHash hash_;
};

}  // namespace lcform
