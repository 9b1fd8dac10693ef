// The figures of one run (RunSummary) and the observer that accumulates them
// step by step (MetricsObserver), as Ceres' Solver::Summary with a
// BriefReport(). Formation and tracking metrics are taken after the
// scenario's settling time. Clearances and collisions are aggregated from the
// per-step SafetySample that the safety probe (lcform_collision's FCL
// monitor) writes into each frame, so every method is measured the same way;
// without a probe they stay infinite and `safety.measured` is false.
//
// A figure that was not measured is absent, never 0: errors "after the
// settling time" of a run that ended before it, or of a constraint that
// left the metrics before it, are std::nullopt (null in summary.json, empty
// in CSV, "n/a" in text).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/fault_model.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/core/string_stability.hpp"

namespace lcform {

struct ConstraintMetrics {
  ConstraintLabel label;
  double setpoint = 0.0;     // [m] or [rad]
  std::optional<double> rms_error;    // after settling [m] or [rad]; psi errors are wrapped differences
  std::optional<double> max_error;    // after settling, absolute
  std::optional<double> final_error;  // signed, at the last frame (absent: no frame)
  /// When the constraint left the metrics: its follower dropped out or fell
  /// back after losing a leader, or a formation schedule's change gave it a
  /// new law (rms and max cover the time before).
  std::optional<double> ended;
  /// When a formation schedule's change brought the constraint in (absent: held from the start).
  std::optional<double> started;
};

/// A follower that lost a leader (a dropout) and the fallback law's figures since.
struct FallbackMetrics {
  FallbackEvent event;
  std::optional<double> rms_l_error;    // [m] from the fallback time (and after settling)
  std::optional<double> max_l_error;
  std::optional<double> rms_psi_error;  // [rad]
  std::optional<double> max_psi_error;
};

/// What the faults did (all zero / empty without faults).
struct FaultMetrics {
  bool active = false;                     // the scenario has faults
  std::vector<std::int64_t> fault_steps;   // per robot: frames in which any fault acted on it
  std::vector<DropoutEvent> dropouts;
  std::vector<FallbackMetrics> fallbacks;
  std::string fallback_law;                // the registry's dropout fallback law (the one the fallbacks ran)
};

struct RobotMetrics {
  double path_length = 0.0;  // [m]
  // Safety, from the probe: signed clearances (negative: overlap).
  double min_obstacle_clearance = std::numeric_limits<double>::infinity();  // footprint to obstacle surface [m]
  int min_obstacle = -1;                 // which obstacle
  double min_obstacle_time = 0.0;        // when [s]
  double min_robot_clearance = std::numeric_limits<double>::infinity();     // footprint to footprint [m]
  int min_robot = -1;
  double min_robot_time = 0.0;
  std::int64_t collision_steps = 0;        // frames in collision (at the frame or on the way to it)
  std::int64_t swept_collision_steps = 0;  // of those, contacts only the continuous check saw
  std::optional<double> first_collision_time;  // [s]
  std::int64_t limited_steps = 0;        // steps where a drive limit changed the command
  std::int64_t singular_steps = 0;       // steps solved by damped least squares
  // The robot's safety filter (all zero / infinite without one).
  std::int64_t filter_steps = 0;             // steps where it changed the command
  std::int64_t filter_infeasible_steps = 0;  // of those, steps where it used its fallback
  double min_filter_margin = std::numeric_limits<double>::infinity();  // its smallest safety margin [m]
};

/// Run-level safety figures: the minima over all robots, and collisions.
struct SafetyMetrics {
  bool measured = false;  // a safety probe was attached to the run
  double min_obstacle_clearance = std::numeric_limits<double>::infinity();  // [m]
  int min_obstacle_robot = -1;           // which robot
  int min_obstacle = -1;                 // which obstacle
  double min_obstacle_time = 0.0;        // [s]
  double min_robot_clearance = std::numeric_limits<double>::infinity();     // [m]
  int min_robot_pair[2] = {-1, -1};      // which two robots
  double min_robot_time = 0.0;           // [s]
  std::int64_t collision_steps = 0;        // frames in which any robot was in collision
  std::int64_t swept_collision_steps = 0;  // frames with a contact only the continuous check saw
  std::optional<double> first_collision_time;  // [s]
  int first_collision_robot = -1;
};

struct TrackingMetrics {
  std::optional<double> rms_position_error;  // sqrt(e1^2 + e2^2), RMS after settling [m]
  std::optional<double> max_position_error;  // after settling [m]
  std::optional<double> rms_heading_error;   // |e3| RMS after settling [rad]
  std::optional<TrackingError> final_error;  // at the last frame (absent: no frame)
  std::int64_t settled_samples = 0;          // frames at or after the settling time
};

/// How one team (formation) did: a single-formation scenario has one.
struct TeamSummary {
  std::string name;
  RunStatus status = RunStatus::running;   // its own outcome (collision if one of its robots collided)
  RunStatus end_without_collision = RunStatus::running;
  std::string reason;
  std::optional<double> time_to_target;    // [s] its leader's first arrival
  std::optional<double> first_collision_time;  // [s] of one of its robots
  double leader_path_length = 0.0;         // [m]
  TrackingMetrics tracking;                // its leader's, after settling
};

struct RunSummary {
  RunStatus status = RunStatus::running;
  std::string reason;                    // for invalid / no_path / stuck / collision
  std::optional<double> time_to_target;  // [s]
  double end_time = 0.0;                 // [s]
  std::int64_t steps = 0;
  double settling_time = 0.0;            // [s]
  TrackingMetrics tracking;              // the first team's leader (a single formation's only one)
  std::vector<TeamSummary> teams;        // every team, in Scenario::teams order
  std::vector<RobotMetrics> robots;
  std::vector<ConstraintMetrics> constraints;
  std::int64_t singular_steps = 0;       // summed over robots
  std::int64_t limited_steps = 0;
  std::int64_t filter_steps = 0;             // summed over robots: safety filter changed a command
  std::int64_t filter_infeasible_steps = 0;  // of those, with its fallback
  double planning_time = 0.0;            // [s]
  SafetyMetrics safety;
  /// What would have ended the run without its collision (status collision only).
  RunStatus end_without_collision = RunStatus::running;
  double wall_time = 0.0;                // [s] of the whole run loop, observers included
  double mean_step_time = 0.0;           // [s] phase 1 + phase 2 per step (the method's own cost)
  double max_step_time = 0.0;            // [s] the slowest step
  FaultMetrics faults;
  /// Per team: peaks and ratios along a chain-like graph (string_stability.hpp).
  std::vector<StringStabilityTeam> string_stability;

  /// A few lines for the terminal.
  std::string brief_report(const Scenario& scenario) const;
};

class MetricsObserver : public StepObserver {
 public:
  explicit MetricsObserver(const Simulator& simulator);
  void on_step(const Simulator& simulator, const StepFrame& frame) override;
  /// The figures so far; call after the run.
  RunSummary summary(const Simulator& simulator) const;

 private:
  struct Accumulator {
    double sum_sq = 0.0;
    double max_abs = 0.0;
    std::int64_t count = 0;
    void add(double e) {
      sum_sq += e * e;
      if (std::abs(e) > max_abs) max_abs = std::abs(e);
      ++count;
    }
    std::optional<double> rms() const {
      if (count == 0) return std::nullopt;
      return std::sqrt(sum_sq / static_cast<double>(count));
    }
    std::optional<double> max() const {
      if (count == 0) return std::nullopt;
      return max_abs;
    }
  };
  double settling_time_ = 0.0;
  std::vector<RobotMetrics> robots_;
  std::vector<Pose> last_pose_;
  bool first_ = true;
  std::vector<Accumulator> position_, heading_;  // per team
  std::vector<std::optional<TrackingError>> final_tracking_;  // per team (absent: no frame)
  std::vector<Accumulator> constraint_acc_;
  std::vector<std::optional<double>> final_error_;
  std::vector<double> setpoint_;
  SafetyMetrics safety_;
  std::vector<std::optional<double>> constraint_ended_;
  std::vector<std::optional<double>> constraint_started_;
  std::vector<std::int64_t> fault_steps_;
  std::vector<Accumulator> fallback_l_, fallback_psi_;  // per fallback event
  StringStabilityAccumulator string_stability_;
};

}  // namespace lcform
