// Path-quality figures of one run, computed after the run from its recorded
// frames (the step itself is untouched; nothing here runs inside it). With
// record_every = n the differences are taken over the recorded frames, n
// steps apart. Definitions (also in experiments/suites/README.md):
//   moving frame      |v| > kMovingSpeed (the leader's applied v)
//   max_curvature     max |omega| / |v| over moving frames [1/m]: the exact
//                     curvature of the arc the held command drives
//   mean_curvature    sum |omega| / sum |v| over the moving frames before the
//                     last, i.e. the arc-length mean of |curvature| [1/m]
//   angle_over_length sum |wrap(theta_{k+1} - theta_k)| / sum |p_{k+1} - p_k|
//                     over every frame (Bench-MR's AOL; it also counts turning
//                     on the spot, which mean_curvature leaves out) [rad/m]
//   cusps             sign changes of v between consecutive moving frames
//                     (a reversal of the direction of travel)
//   rms_accel         RMS of (v_{k+1} - v_k) / dt_k [m/s^2]
//   rms_angular_accel RMS of (omega_{k+1} - omega_k) / dt_k [rad/s^2]
//   rms_jerk          RMS of the second difference of v over dt^2 [m/s^3]
//   danger_time_share frames in which any robot's footprint is closer than
//                     safety_distance to an obstacle or another robot (the
//                     safety probe's clearances), over all frames [0, 1]
#include <cmath>

#include "lcform/experiments/compare.hpp"

namespace lcform::experiments {

PathQuality path_quality(const Recorder& recorder, double safety_distance) {
  PathQuality q;
  const auto& rows = recorder.robots();  // ChunkedRows: indexable like a vector
  if (rows.empty()) return q;
  std::size_t robots = 0;  // rows per frame
  while (robots < rows.size() && rows[robots].t == rows[0].t) ++robots;
  const std::size_t frames = rows.size() / robots;
  auto leader = [&](std::size_t k) -> const RobotRow& { return rows[k * robots]; };

  // Danger zone: any robot, any frame.
  std::size_t danger = 0;
  for (std::size_t k = 0; k < frames; ++k) {
    for (std::size_t i = 0; i < robots; ++i) {
      const SafetySample& s = rows[k * robots + i].frame.safety;
      if (s.obstacle_clearance < safety_distance || s.robot_clearance < safety_distance) {
        ++danger;
        break;
      }
    }
  }
  q.danger_time_share = static_cast<double>(danger) / static_cast<double>(frames);

  // Curvature and cusps over moving frames.
  double max_kappa = -1.0, sum_abs_omega = 0.0, sum_abs_v = 0.0;
  int cusps = 0, last_sign = 0;
  for (std::size_t k = 0; k < frames; ++k) {
    const Twist& u = leader(k).frame.applied;
    if (!(std::abs(u.v) > kMovingSpeed)) continue;
    max_kappa = std::max(max_kappa, std::abs(u.omega) / std::abs(u.v));
    if (k + 1 < frames) {
      sum_abs_omega += std::abs(u.omega);
      sum_abs_v += std::abs(u.v);
    }
    const int sign = u.v > 0.0 ? 1 : -1;
    if (last_sign != 0 && sign != last_sign) ++cusps;
    last_sign = sign;
  }
  if (max_kappa >= 0.0) {
    q.max_curvature = max_kappa;
    q.cusps = cusps;
  } else {
    q.cusps = 0;
  }
  if (sum_abs_v > 0.0) q.mean_curvature = sum_abs_omega / sum_abs_v;

  // Angle over length and the command's rates, from consecutive frames.
  double turned = 0.0, length = 0.0, sum_a2 = 0.0, sum_alpha2 = 0.0, sum_j2 = 0.0;
  std::size_t jerks = 0;
  for (std::size_t k = 0; k + 1 < frames; ++k) {
    const RobotRow& a = leader(k);
    const RobotRow& b = leader(k + 1);
    const double dt = b.t - a.t;
    turned += std::abs(wrap_angle(b.frame.pose.theta - a.frame.pose.theta));
    length += std::hypot(b.frame.pose.x - a.frame.pose.x, b.frame.pose.y - a.frame.pose.y);
    const double accel = (b.frame.applied.v - a.frame.applied.v) / dt;
    const double alpha = (b.frame.applied.omega - a.frame.applied.omega) / dt;
    sum_a2 += accel * accel;
    sum_alpha2 += alpha * alpha;
    if (k >= 1) {
      const RobotRow& p = leader(k - 1);
      const double dt0 = a.t - p.t;
      // Second difference on a possibly uneven grid (the last frame may come early).
      const double jerk = 2.0 * ((b.frame.applied.v - a.frame.applied.v) / dt - (a.frame.applied.v - p.frame.applied.v) / dt0) /
                          (dt + dt0);
      sum_j2 += jerk * jerk;
      ++jerks;
    }
  }
  if (length > 0.0) q.angle_over_length = turned / length;
  if (frames >= 2) {
    q.rms_accel = std::sqrt(sum_a2 / static_cast<double>(frames - 1));
    q.rms_angular_accel = std::sqrt(sum_alpha2 / static_cast<double>(frames - 1));
  }
  if (jerks > 0) q.rms_jerk = std::sqrt(sum_j2 / static_cast<double>(jerks));
  return q;
}

}  // namespace lcform::experiments
