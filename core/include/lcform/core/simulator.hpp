// The fixed-step simulator with a two-phase step (as RVO2): in phase 1 every
// robot's command is computed from one snapshot of all states (the leader
// first, then followers in graph order, each limited right after its own law,
// each follower using its leaders' APPLIED commands of the same step); in
// phase 2 all robots integrate. Observers (recorder, metrics) read the frame
// between the phases, outside the step. Neither phase allocates, throws or
// does I/O.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "lcform/core/drive.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/status.hpp"

namespace lcform {

struct RobotFrame {
  Pose pose;                  // at the frame's time
  Twist command;              // the law's output, before limits
  Twist applied;              // after limits; held over [t, t + dt)
  WheelSpeeds wheels;         // of the applied command
  unsigned limit_flags = 0;   // LimitFlags that changed the command
  bool singular = false;      // the formation law used damped least squares
};

struct LeaderFrame {
  Reference reference;
  TrackingError error;
};

/// What one step computed at time t; sized once, refilled every step.
struct StepFrame {
  std::int64_t step = 0;
  double t = 0.0;
  std::vector<RobotFrame> robots;
  LeaderFrame leader;
  std::vector<ConstraintSample> constraints;  // every follower's constraints, in follower order
};

/// Which robots and kind a StepFrame::constraints entry refers to.
struct ConstraintLabel {
  int follower = -1;  // robot index
  int leader = -1;    // robot index
  ConstraintKind kind = ConstraintKind::distance;
};

class Simulator;

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// Called after phase 1 of every step, and for the final frame.
  virtual void on_step(const Simulator& simulator, const StepFrame& frame) = 0;
};

class Simulator {
 public:
  /// Builds the strategies named by the scenario and sets up the reference
  /// generator; a failed setup leaves status() at no_path or invalid.
  Simulator(const Scenario& scenario, const StrategyRegistry& registry);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Phase 1 at the current time; also decides whether the run ends here.
  void compute_commands();
  /// Phase 2: integrate every robot over dt with its applied command.
  void integrate();
  /// Both phases (for benchmarks and simple loops).
  void step() {
    compute_commands();
    if (status_ == RunStatus::running) integrate();
  }
  /// Runs to the end, calling the observers after every phase 1.
  RunStatus run(std::span<StepObserver* const> observers);

  RunStatus status() const { return status_; }
  double time() const { return static_cast<double>(step_) * dt_; }
  std::int64_t step_index() const { return step_; }
  std::int64_t max_steps() const { return max_steps_; }
  const StepFrame& frame() const { return frame_; }
  const Scenario& scenario() const { return scenario_; }
  const SetupResult& setup_result() const { return setup_; }
  const std::vector<ConstraintLabel>& constraint_labels() const { return labels_; }
  std::span<const Pose> poses() const { return poses_; }

 private:
  Scenario scenario_;
  double dt_ = 0.01;
  std::int64_t step_ = 0;
  std::int64_t max_steps_ = 0;
  RunStatus status_ = RunStatus::running;
  SetupResult setup_;

  std::unique_ptr<ReferenceGenerator> reference_;
  std::unique_ptr<TrackingController> tracking_;
  std::vector<std::unique_ptr<FormationController>> laws_;  // one per follower, in robot order
  std::vector<int> constraint_offset_;                      // per follower, into frame_.constraints

  std::vector<Pose> poses_;
  std::vector<Twist> previous_applied_;
  std::vector<LeaderState> leader_buffer_;
  std::vector<ConstraintLabel> labels_;
  StepFrame frame_;
};

}  // namespace lcform
