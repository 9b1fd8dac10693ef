// The figures of one run (RunSummary) and the observer that accumulates them
// step by step (MetricsObserver), as Ceres' Solver::Summary with a
// BriefReport(). Formation and tracking metrics are taken after the
// scenario's settling time; clearances are exact for disc obstacles and disc
// footprints (the FCL safety monitor generalises them to other shapes).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/simulator.hpp"

namespace lcform {

struct ConstraintMetrics {
  ConstraintLabel label;
  double setpoint = 0.0;     // [m] or [rad]
  double rms_error = 0.0;    // after settling [m] or [rad]; psi errors are wrapped differences
  double max_error = 0.0;    // after settling, absolute
  double final_error = 0.0;  // signed, at the end
};

struct RobotMetrics {
  double path_length = 0.0;  // [m]
  double min_obstacle_clearance = std::numeric_limits<double>::infinity();  // footprint to obstacle surface [m]
  int min_obstacle = -1;                 // which obstacle
  double min_obstacle_time = 0.0;        // when [s]
  double min_robot_clearance = std::numeric_limits<double>::infinity();     // footprint to footprint [m]
  int min_robot = -1;
  double min_robot_time = 0.0;
  std::int64_t limited_steps = 0;        // steps where a drive limit changed the command
  std::int64_t singular_steps = 0;       // steps solved by damped least squares
};

struct TrackingMetrics {
  double rms_position_error = 0.0;        // sqrt(e1^2 + e2^2), RMS after settling [m]
  double max_position_error = 0.0;        // after settling [m]
  double rms_heading_error = 0.0;         // |e3| RMS after settling [rad]
  TrackingError final_error;
};

struct RunSummary {
  RunStatus status = RunStatus::running;
  std::string reason;                    // for invalid / no_path
  std::optional<double> time_to_target;  // [s]
  double end_time = 0.0;                 // [s]
  std::int64_t steps = 0;
  double settling_time = 0.0;            // [s]
  TrackingMetrics tracking;
  std::vector<RobotMetrics> robots;
  std::vector<ConstraintMetrics> constraints;
  std::int64_t singular_steps = 0;       // summed over robots
  std::int64_t limited_steps = 0;
  double planning_time = 0.0;            // [s]
  double wall_time = 0.0;                // [s] of the whole run loop
  double mean_step_time = 0.0;           // [s]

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
    double rms() const { return count > 0 ? std::sqrt(sum_sq / static_cast<double>(count)) : 0.0; }
  };
  double settling_time_ = 0.0;
  std::vector<RobotMetrics> robots_;
  std::vector<Pose> last_pose_;
  bool first_ = true;
  Accumulator position_, heading_;
  std::vector<Accumulator> constraint_acc_;
  std::vector<double> final_error_;
  std::vector<double> setpoint_;
  TrackingError final_tracking_;
};

}  // namespace lcform
