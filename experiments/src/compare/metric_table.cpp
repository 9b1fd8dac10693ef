#include "metric_table.hpp"

namespace lcform::experiments::detail {

namespace {

std::optional<double> count(const std::optional<std::int64_t>& v) {
  return v ? std::optional<double>(static_cast<double>(*v)) : std::nullopt;
}

std::optional<std::int64_t> to_count(std::optional<double> v) {
  return v ? std::optional<std::int64_t>(static_cast<std::int64_t>(*v)) : std::nullopt;
}

}  // namespace

const std::vector<MetricColumn>& metric_columns() {
  using E = EpisodeResult;
  static const std::vector<MetricColumn> columns = {
      {"time_to_target_s", "time to target", "s", true, false, 2, [](const E& e) { return e.time_to_target; },
       [](E& e, std::optional<double> v) { e.time_to_target = v; }},
      {"path_length_m", "leader path length", "m", true, false, 3, [](const E& e) { return e.path_length; },
       [](E& e, std::optional<double> v) { e.path_length = v; }},
      {"min_obstacle_clearance_m", "min obstacle clearance", "m", false, false, 3,
       [](const E& e) { return e.min_obstacle_clearance; },
       [](E& e, std::optional<double> v) { e.min_obstacle_clearance = v; }},
      {"min_robot_clearance_m", "min robot clearance", "m", false, false, 3,
       [](const E& e) { return e.min_robot_clearance; },
       [](E& e, std::optional<double> v) { e.min_robot_clearance = v; }},
      {"collision_steps", "collision frames", "", false, false, 0, [](const E& e) { return count(e.collision_steps); },
       [](E& e, std::optional<double> v) { e.collision_steps = to_count(v); }},
      {"rms_formation_error_mm", "RMS formation error", "mm", false, false, 3,
       [](const E& e) { return e.rms_formation_error_mm; },
       [](E& e, std::optional<double> v) { e.rms_formation_error_mm = v; }},
      {"max_formation_error_mm", "max formation error", "mm", false, false, 3,
       [](const E& e) { return e.max_formation_error_mm; },
       [](E& e, std::optional<double> v) { e.max_formation_error_mm = v; }},
      {"max_bearing_error_deg", "max bearing error", "deg", false, false, 3,
       [](const E& e) { return e.max_bearing_error_deg; },
       [](E& e, std::optional<double> v) { e.max_bearing_error_deg = v; }},
      {"rms_tracking_error_m", "RMS tracking error", "m", false, false, 4,
       [](const E& e) { return e.rms_tracking_error; },
       [](E& e, std::optional<double> v) { e.rms_tracking_error = v; }},
      {"max_curvature_per_m", "max curvature", "1/m", false, false, 2,
       [](const E& e) { return e.quality.max_curvature; },
       [](E& e, std::optional<double> v) { e.quality.max_curvature = v; }},
      {"mean_curvature_per_m", "mean curvature", "1/m", false, false, 3,
       [](const E& e) { return e.quality.mean_curvature; },
       [](E& e, std::optional<double> v) { e.quality.mean_curvature = v; }},
      {"angle_over_length_rad_per_m", "angle over length", "rad/m", false, false, 3,
       [](const E& e) { return e.quality.angle_over_length; },
       [](E& e, std::optional<double> v) { e.quality.angle_over_length = v; }},
      {"cusps", "cusps", "", false, false, 0, [](const E& e) { return e.quality.cusps; },
       [](E& e, std::optional<double> v) { e.quality.cusps = v; }},
      {"rms_accel_m_per_s2", "RMS dv/dt", "m/s^2", false, false, 3, [](const E& e) { return e.quality.rms_accel; },
       [](E& e, std::optional<double> v) { e.quality.rms_accel = v; }},
      {"rms_angular_accel_rad_per_s2", "RMS domega/dt", "rad/s^2", false, false, 3,
       [](const E& e) { return e.quality.rms_angular_accel; },
       [](E& e, std::optional<double> v) { e.quality.rms_angular_accel = v; }},
      {"rms_jerk_m_per_s3", "RMS jerk", "m/s^3", false, false, 2, [](const E& e) { return e.quality.rms_jerk; },
       [](E& e, std::optional<double> v) { e.quality.rms_jerk = v; }},
      {"danger_time_share", "time in danger zone", "share", false, false, 3,
       [](const E& e) { return e.quality.danger_time_share; },
       [](E& e, std::optional<double> v) { e.quality.danger_time_share = v; }},
      // Timing (machine-dependent): the last columns before the hash.
      {"planning_time_s", "planning time", "s", false, true, 4, [](const E& e) { return e.planning_time; },
       [](E& e, std::optional<double> v) { e.planning_time = v; }},
      {"mean_step_time_s", "mean compute time per step", "s", false, true, 7, [](const E& e) { return e.mean_step_time; },
       [](E& e, std::optional<double> v) { e.mean_step_time = v; }},
      {"p99_step_time_s", "99th-percentile compute time per step", "s", false, true, 7,
       [](const E& e) { return e.p99_step_time; },
       [](E& e, std::optional<double> v) { e.p99_step_time = v; }},
      {"max_step_time_s", "max compute time per step", "s", false, true, 7, [](const E& e) { return e.max_step_time; },
       [](E& e, std::optional<double> v) { e.max_step_time = v; }},
      {"wall_time_s", "wall time", "s", false, true, 4, [](const E& e) { return e.wall_time; },
       [](E& e, std::optional<double> v) { e.wall_time = v; }},
  };
  return columns;
}

}  // namespace lcform::experiments::detail
