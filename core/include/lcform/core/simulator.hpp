// The fixed-step simulator with a two-phase step (as RVO2): in phase 1 every
// robot's command is computed from one snapshot of all states (the leader
// first, then followers in graph order, each limited right after its own law,
// each follower using its leaders' APPLIED commands of the same step); in
// phase 2 all robots integrate. Observers (recorder, metrics) read the frame
// between the phases, outside the step. Neither phase allocates, throws or
// does I/O. An optional SafetyProbe (the FCL safety monitor of
// lcform_collision) measures clearances after phase 1 so that the simulator
// can end a run on a collision without core knowing FCL.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "lcform/core/drive.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/status.hpp"

namespace lcform {

/// One robot's safety figures at a frame, filled by the SafetyProbe (all
/// infinite / -1 / false when no probe is attached or nothing is near).
struct SafetySample {
  double obstacle_clearance = std::numeric_limits<double>::infinity();  // signed, footprint to nearest obstacle [m]
  int obstacle = -1;          // index into World::obstacles of the nearest one
  double robot_clearance = std::numeric_limits<double>::infinity();     // signed, footprint to nearest footprint [m]
  int robot = -1;             // index of the nearest other robot
  bool in_collision = false;  // touching at this frame, or on the way from the previous frame
  bool swept_only = false;    // the contact was seen only by the continuous check (tunnelling)
};

struct RobotFrame {
  Pose pose;                  // at the frame's time
  Twist command;              // the law's output, before limits
  Twist applied;              // what the robot does over [t, t + dt): the limited command, after actuation faults
  WheelSpeeds wheels;         // of the applied command
  Twist limited;              // after the drive limits: what the robot sent (= applied without actuation faults)
  Pose sensed;                // the robot's pose as the laws saw it (= pose without sensing faults)
  unsigned fault_flags = 0;   // FaultFlags (faults.hpp) of what a fault did this step
  unsigned limit_flags = 0;   // LimitFlags that changed the command
  bool singular = false;      // the formation law used damped least squares
  SafetySample safety;        // filled by the safety probe, if any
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
class FaultModel;

/// Measures every robot's clearances at a frame (and the motion since the
/// previous frame) and says whether any robot is in collision. Called inside
/// the step, after phase 1: must not allocate, throw or do I/O.
class SafetyProbe {
 public:
  virtual ~SafetyProbe() = default;
  /// Fills frame.robots[i].safety for every robot; true if any is in collision.
  virtual bool measure(StepFrame& frame) = 0;
};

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

  /// Attaches a probe (not owned; nullptr detaches). Call before the run;
  /// the probe must outlive every later step.
  void set_safety_probe(SafetyProbe* probe) { probe_ = probe; }
  const SafetyProbe* safety_probe() const { return probe_; }

  /// Phase 1 at the current time, then conclude_step(): the full first half of a step.
  void compute_commands() {
    compute_controls();
    conclude_step();
  }
  /// Phase 1 proper: every robot's command (what a method costs per step).
  void compute_controls();
  /// After phase 1: the safety probe measures the frame, then the simulator
  /// decides whether the run ends at this time (status precedence: see simulator.cpp).
  void conclude_step();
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
  /// The faults in the loop (faults.hpp); nullptr when the scenario has none.
  const FaultModel* faults() const { return faults_.get(); }
  /// When the leader first came within the arrival radius [s], also when a
  /// collision earlier in the run makes the status `collision`.
  std::optional<double> time_to_target() const { return time_to_target_; }
  std::optional<double> first_collision_time() const { return first_collision_time_; }
  /// What would have ended the run without its collision (reached, timeout,
  /// stuck, completed), or running if the collision itself stopped it.
  RunStatus end_without_collision() const { return end_without_collision_; }
  /// Why the run is stuck or invalid, when that was decided during the run
  /// (a static string; empty otherwise; setup failures: setup_result().message).
  const char* end_reason() const { return end_reason_; }

 private:
  bool stuck_without_progress(double t);

  Scenario scenario_;
  double dt_ = 0.01;
  std::int64_t step_ = 0;
  std::int64_t max_steps_ = 0;
  RunStatus status_ = RunStatus::running;
  RunStatus end_without_collision_ = RunStatus::running;
  const char* end_reason_ = "";
  SetupResult setup_;
  SafetyProbe* probe_ = nullptr;
  std::optional<double> time_to_target_;
  std::optional<double> first_collision_time_;
  Reference last_reference_;
  // Stuck check: the leader's best distance to the target [m] and when it last improved [s].
  double best_target_distance_ = std::numeric_limits<double>::infinity();
  double best_target_time_ = 0.0;

  std::unique_ptr<FaultModel> faults_;  // only when scenario_.faults.any()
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
