// Records a run in memory, outside the step: rows are appended to buffers
// reserved for the whole run when the recorder is made, so recording does
// not allocate while the run goes on. Writers (CSV) live in experiments.
#pragma once

#include <cstdint>
#include <vector>

#include "lcform/core/simulator.hpp"

namespace lcform {

struct RobotRow {
  double t = 0.0;
  int robot = 0;
  RobotFrame frame;
};

struct LeaderRow {
  double t = 0.0;
  LeaderFrame frame;
};

struct ConstraintRow {
  double t = 0.0;
  int constraint = 0;  // index into Simulator::constraint_labels()
  ConstraintSample sample;
};

class Recorder : public StepObserver {
 public:
  /// Reserves room for every recorded step of `simulator`'s run.
  explicit Recorder(const Simulator& simulator);
  void on_step(const Simulator& simulator, const StepFrame& frame) override;

  const std::vector<RobotRow>& robots() const { return robots_; }
  const std::vector<LeaderRow>& leader() const { return leader_; }
  const std::vector<ConstraintRow>& constraints() const { return constraints_; }
  std::int64_t recorded_steps() const { return static_cast<std::int64_t>(leader_.size()); }

 private:
  int every_ = 1;
  std::vector<RobotRow> robots_;
  std::vector<LeaderRow> leader_;
  std::vector<ConstraintRow> constraints_;
};

}  // namespace lcform
