#include "metric_table.hpp"

namespace lcform::experiments::detail {

namespace {

std::optional<double> count(const std::optional<std::int64_t>& v) {
  return v ? std::optional<double>(static_cast<double>(*v)) : std::nullopt;
}

}  // namespace

const std::vector<MetricColumn>& metric_columns() {
  using E = EpisodeResult;
  static const std::vector<MetricColumn> columns = {
      {"time_to_target_s", "time to target", "s", true, false, 2, [](const E& e) { return e.time_to_target; }},
      {"path_length_m", "leader path length", "m", true, false, 3, [](const E& e) { return e.path_length; }},
      {"min_obstacle_clearance_m", "min obstacle clearance", "m", false, false, 3,
       [](const E& e) { return e.min_obstacle_clearance; }},
      {"min_robot_clearance_m", "min robot clearance", "m", false, false, 3,
       [](const E& e) { return e.min_robot_clearance; }},
      {"collision_steps", "collision frames", "", false, false, 0, [](const E& e) { return count(e.collision_steps); }},
      {"rms_formation_error_mm", "RMS formation error", "mm", false, false, 3,
       [](const E& e) { return e.rms_formation_error_mm; }},
      {"max_formation_error_mm", "max formation error", "mm", false, false, 3,
       [](const E& e) { return e.max_formation_error_mm; }},
      {"max_bearing_error_deg", "max bearing error", "deg", false, false, 3,
       [](const E& e) { return e.max_bearing_error_deg; }},
      {"rms_tracking_error_m", "RMS tracking error", "m", false, false, 4,
       [](const E& e) { return e.rms_tracking_error; }},
      {"max_curvature_per_m", "max curvature", "1/m", false, false, 2,
       [](const E& e) { return e.quality.max_curvature; }},
      {"mean_curvature_per_m", "mean curvature", "1/m", false, false, 3,
       [](const E& e) { return e.quality.mean_curvature; }},
      {"angle_over_length_rad_per_m", "angle over length", "rad/m", false, false, 3,
       [](const E& e) { return e.quality.angle_over_length; }},
      {"cusps", "cusps", "", false, false, 0, [](const E& e) { return e.quality.cusps; }},
      {"rms_accel_m_per_s2", "RMS dv/dt", "m/s^2", false, false, 3, [](const E& e) { return e.quality.rms_accel; }},
      {"rms_angular_accel_rad_per_s2", "RMS domega/dt", "rad/s^2", false, false, 3,
       [](const E& e) { return e.quality.rms_angular_accel; }},
      {"rms_jerk_m_per_s3", "RMS jerk", "m/s^3", false, false, 2, [](const E& e) { return e.quality.rms_jerk; }},
      {"danger_time_share", "time in danger zone", "share", false, false, 3,
       [](const E& e) { return e.quality.danger_time_share; }},
      // Timing (machine-dependent): the last columns before the hash.
      {"planning_time_s", "planning time", "s", false, true, 4, [](const E& e) { return e.planning_time; }},
      {"mean_step_time_s", "mean compute time per step", "s", false, true, 7, [](const E& e) { return e.mean_step_time; }},
      {"p99_step_time_s", "99th-percentile compute time per step", "s", false, true, 7,
       [](const E& e) { return e.p99_step_time; }},
      {"max_step_time_s", "max compute time per step", "s", false, true, 7, [](const E& e) { return e.max_step_time; }},
      {"wall_time_s", "wall time", "s", false, true, 4, [](const E& e) { return e.wall_time; }},
  };
  return columns;
}

}  // namespace lcform::experiments::detail
