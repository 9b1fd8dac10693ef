// The tuner's rollout: the simulator's two-phase step (core/src/simulator.cpp)
// written once, templated on the scalar, so that T = ceres::Jet gives the
// exact derivative of the cost with respect to the gains by automatic
// differentiation, and T = double reproduces lcform::Simulator bit for bit
// (tests/test_tuning_rollout.cpp). Phase 1: the leader's Kanayama law
// (equations.md 2) against the replayed reference, its limits
// (core/drive.hpp), then the followers' l-psi / l-l laws (equations.md 4) in
// graph order with their leaders' applied commands; phase 2: every robot
// integrates (rk4 or exact, core/unicycle.hpp).
//
// Switching and saturation: the rollout is piecewise smooth. Every branch
// (drive limits, the damped least squares of a singular formation step, the
// leader's reference mode, which is fixed by the precomputed reference) is
// decided on values, and a Jet carries the derivative of the branch taken;
// at a switch the cost is continuous but its derivative may jump. Limit
// violations and the clearance barrier are squared hinges (C1). The time to
// target is interpolated between the steps where the leader's distance to
// the target crosses the arrival radius, so it is continuous in the gains
// instead of a staircase of steps. The run has a fixed horizon (reference
// arrival + tail, tuning_spec.hpp) and does not stop at arrival, for the same
// reason. Nothing in the per-step loop allocates.
#pragma once

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "lcform/core/drive.hpp"
#include "lcform/core/unicycle.hpp"
#include "lcform/tuning/rollout_model.hpp"

namespace lcform::tuning {

inline double scalar_value(double x) { return x; }
template <class S, int N>
double scalar_value(const ceres::Jet<S, N>& x) { return x.a; }

/// The templated laws' gains and set-points of one rollout, in T.
template <class T>
struct RolloutGains {
  controllers::KanayamaGains_<T> tracking;
  std::vector<controllers::SeparationBearingLaw_<T>> bearing;     // per follower (l-psi followers use it)
  std::vector<controllers::SeparationSeparationLaw_<T>> distance; // per follower (l-l followers use it)
};

template <class T>
RolloutGains<T> gains_from_model(const RolloutModel& m) {
  RolloutGains<T> g;
  g.tracking = {T(m.tracking.k1), T(m.tracking.k2), T(m.tracking.k3)};
  for (const FollowerModel& f : m.followers) {
    const auto& b = f.bearing;
    const auto& d = f.distance;
    g.bearing.push_back({T(b.l_d), T(b.psi_d), T(b.k_l), T(b.k_psi), b.guard});
    g.distance.push_back({T(d.l_a_d), T(d.l_b_d), T(d.k_a), T(d.k_b), d.guard});
  }
  return g;
}

template <class T>
void set_gain(RolloutGains<T>& g, const RolloutModel& m, const GainTarget& target, const T& value) {
  if (target.follower < 0) {
    (target.gain == 0 ? g.tracking.k1 : target.gain == 1 ? g.tracking.k2 : g.tracking.k3) = value;
    return;
  }
  const auto f = static_cast<std::size_t>(target.follower);
  if (m.followers[f].kind == LawKind::separation_bearing)
    (target.gain == 0 ? g.bearing[f].k_l : g.bearing[f].k_psi) = value;
  else
    (target.gain == 0 ? g.distance[f].k_a : g.distance[f].k_b) = value;
}

/// Figures of one rollout besides its residuals (values only).
struct RolloutSummary {
  double min_clearance = std::numeric_limits<double>::infinity();  // footprint to obstacle surface [m]
  double peak_wheel_speed = 0.0;  // largest commanded wheel speed [m/s]
  double time_to_target = 0.0;    // interpolated, or extrapolated past the horizon [s]
  bool arrived = false;           // within the horizon
};

namespace detail {

template <class T>
T hinge(const T& x) { return x > 0.0 ? x : T(0.0); }

/// Signed distance from (px, py) to a convex obstacle's surface [m]: exact for
/// discs and convex polygons (negative inside).
template <class T>
T surface_distance_t(const ClearanceShape& s, const T& px, const T& py) {
  using std::sqrt;
  if (s.is_circle) {
    const T dx = px - s.center.x;
    const T dy = py - s.center.y;
    return sqrt(dx * dx + dy * dy) - s.radius;
  }
  bool inside = true;
  T deepest = T(-std::numeric_limits<double>::infinity());
  T nearest_sq = T(std::numeric_limits<double>::infinity());
  const std::size_t n = s.vertices.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = s.vertices[i];
    const Vec2 b = s.vertices[(i + 1) % n];
    const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
    const T rx = px - a.x, ry = py - a.y;
    const T outward = (rx * ey - ry * ex) / std::sqrt(len2);  // counter-clockwise: outward is to the right
    if (outward > 0.0) inside = false;
    if (outward > deepest) deepest = outward;
    T u = (rx * ex + ry * ey) / len2;
    if (u < 0.0) u = T(0.0);
    if (u > 1.0) u = T(1.0);
    const T qx = rx - u * ex, qy = ry - u * ey;
    const T d2 = qx * qx + qy * qy;
    if (d2 < nearest_sq) nearest_sq = d2;
  }
  return inside ? deepest : sqrt(nearest_sq);
}

}  // namespace detail

/// Writes the residuals of one run, term block by term block (ResidualLayout).
/// Shared by the templated rollout and the Simulator-driven evaluation.
template <class T>
class ResidualWriter {
 public:
  ResidualWriter(const RolloutModel& m, T* residuals) : m_(m), r_(residuals) {
    const double n = static_cast<double>(m.steps);
    for (const ResidualLayout::Block& b : m.layout.blocks) {
      const double w = m.weights.weight(b.term);
      const int t = static_cast<int>(b.term);
      scale_[t] = b.per_step > 0 ? std::sqrt(w / n) : std::sqrt(w);
      block_[t] = &b;
    }
  }
  bool wants(CostTerm t) const { return block_[static_cast<int>(t)] != nullptr; }
  void put(CostTerm t, std::int64_t k, int i, const T& e) {
    const ResidualLayout::Block& b = *block_[static_cast<int>(t)];
    r_[b.offset + k * b.per_step + i] = scale_[static_cast<int>(t)] * e;
  }
  void put_final(CostTerm t, const T& e) { r_[block_[static_cast<int>(t)]->offset] = scale_[static_cast<int>(t)] * e; }

  /// Every per-step term of step k but tracking and formation, from the poses
  /// at t_k and the commanded (before limits) and applied twists.
  void robot_terms(std::int64_t k, const Pose_<T>* pose, const Twist_<T>* command, const Twist_<T>* applied,
                   RolloutSummary* summary) {
    const std::size_t n = m_.robots.size();
    for (std::size_t i = 0; i < n; ++i) {
      const RobotModel& rb = m_.robots[i];
      const WheelSpeeds_<T> cw = to_wheels(command[i], rb.half_separation);
      using std::abs;
      const T fastest = std::max<T>(abs(cw.left), abs(cw.right));
      summary->peak_wheel_speed = std::max(summary->peak_wheel_speed, scalar_value(fastest));
      if (wants(CostTerm::effort)) {
        const WheelSpeeds_<T> aw = to_wheels(applied[i], rb.half_separation);
        put(CostTerm::effort, k, static_cast<int>(2 * i), aw.left);
        put(CostTerm::effort, k, static_cast<int>(2 * i + 1), aw.right);
      }
      if (wants(CostTerm::limit_violation)) {
        const auto& used = m_.layout.limit_used[i];
        int slot = limit_slot_[i];
        if (used[0]) put(CostTerm::limit_violation, k, slot++, detail::hinge(T(fastest - rb.limits.wheel_speed_max)));
        if (used[1]) put(CostTerm::limit_violation, k, slot++, detail::hinge(T(abs(command[i].v) - rb.limits.v_max)));
        if (used[2])
          put(CostTerm::limit_violation, k, slot++,
              rb.half_separation * detail::hinge(T(abs(command[i].omega) - rb.limits.omega_max)));
      }
      for (std::size_t o = 0; o < m_.obstacles.size(); ++o) {
        const T clearance = detail::surface_distance_t(m_.obstacles[o], pose[i].x, pose[i].y) - rb.radius;
        summary->min_clearance = std::min(summary->min_clearance, scalar_value(clearance));
        if (wants(CostTerm::clearance_barrier))
          put(CostTerm::clearance_barrier, k, static_cast<int>(i * m_.obstacles.size() + o),
              detail::hinge(T(m_.weights.safety_distance - clearance)));
      }
      if (wants(CostTerm::trajectory_fit)) {
        const Pose& target = m_.fit_target[static_cast<std::size_t>(k)][i];
        put(CostTerm::trajectory_fit, k, static_cast<int>(2 * i), pose[i].x - target.x);
        put(CostTerm::trajectory_fit, k, static_cast<int>(2 * i + 1), pose[i].y - target.y);
      }
    }
  }

  /// The leader's distance to the target at step k (k = 0..steps), for the
  /// interpolated time to target.
  void leader_distance(std::int64_t k, const Pose_<T>& leader) {
    if (!m_.target || crossed_) return;
    using std::sqrt;
    const T dx = leader.x - m_.target->x, dy = leader.y - m_.target->y;
    const T dist = sqrt(dx * dx + dy * dy);
    const double radius = m_.arrival_radius;
    if (dist <= radius) {
      crossed_ = true;
      // Linear interpolation of the crossing between t_{k-1} and t_k.
      t_star_ = k == 0 ? T(0.0) : T(m_.dt * static_cast<double>(k - 1) + m_.dt * (last_ - radius) / (last_ - dist));
    }
    last_ = dist;
  }

  void finish(RolloutSummary* summary) {
    if (m_.target && !crossed_) {
      // Past the horizon: the rest of the way at the reference's speed.
      t_star_ = T(m_.dt * static_cast<double>(m_.steps)) + (last_ - m_.arrival_radius) / m_.nominal_speed;
    }
    summary->arrived = crossed_;
    summary->time_to_target = scalar_value(t_star_);
    if (wants(CostTerm::time_to_target)) put_final(CostTerm::time_to_target, t_star_);
  }

  void init_limit_slots() {
    int slot = 0;
    limit_slot_.assign(m_.robots.size(), 0);
    for (std::size_t i = 0; i < m_.robots.size(); ++i) {
      limit_slot_[i] = slot;
      for (bool u : m_.layout.limit_used[i]) slot += u ? 1 : 0;
    }
  }

 private:
  const RolloutModel& m_;
  T* r_;
  double scale_[kNumCostTerms] = {};
  const ResidualLayout::Block* block_[kNumCostTerms] = {};
  std::vector<int> limit_slot_;
  bool crossed_ = false;
  T last_{};
  T t_star_{};
};

/// Runs the model over its horizon with the gains `g`, writing
/// m.layout.total residuals. `trajectory` (optional, T = double for tests)
/// receives every robot's pose at t_k, k = 0..steps, k-major.
template <class T>
RolloutSummary simulate_rollout(const RolloutModel& m, const RolloutGains<T>& g, T* residuals,
                                std::vector<Pose>* trajectory = nullptr) {
  const std::size_t n = m.robots.size();
  std::vector<Pose_<T>> pose(n);
  std::vector<Twist_<T>> command(n), applied(n), previous(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Pose& s = m.robots[i].start;
    pose[i] = {T(s.x), T(s.y), T(s.theta)};
    previous[i] = {T(0.0), T(0.0)};
  }
  ResidualWriter<T> out(m, residuals);
  out.init_limit_slots();
  RolloutSummary summary;
  for (std::int64_t k = 0; k <= m.steps; ++k) {
    if (trajectory != nullptr)
      for (std::size_t i = 0; i < n; ++i) trajectory->push_back({scalar_value(pose[i].x), scalar_value(pose[i].y), scalar_value(pose[i].theta)});
    out.leader_distance(k, pose[0]);
    if (k == m.steps) break;

    // Phase 1, the leader: Kanayama's law against the replayed reference, then its limits.
    const Reference& ref = m.reference.at[static_cast<std::size_t>(k)];
    const Pose_<T> ref_pose{T(ref.pose.x), T(ref.pose.y), T(ref.pose.theta)};
    const auto kc = controllers::kanayama_command(pose[0], ref_pose, T(ref.v), T(ref.omega), g.tracking);
    command[0] = kc.twist;
    applied[0] = apply_limits(kc.twist, previous[0], m.dt, m.robots[0].limits, m.robots[0].half_separation).applied;
    if (out.wants(CostTerm::tracking)) {
      out.put(CostTerm::tracking, k, 0, kc.error.e1);
      out.put(CostTerm::tracking, k, 1, kc.error.e2);
    }
    // Followers in graph order, each with its leaders' applied commands of this step.
    std::size_t c = 0;
    for (std::size_t fi = 0; fi < m.followers.size(); ++fi) {
      const FollowerModel& f = m.followers[fi];
      const auto j = static_cast<std::size_t>(f.robot);
      const auto a = static_cast<std::size_t>(f.leader_a);
      const T d = T(m.robots[j].head_offset);
      if (f.kind == LawKind::separation_bearing) {
        const auto& law = g.bearing[fi];
        const auto r = controllers::separation_bearing_command(pose[a], applied[a], pose[j], d, law);
        command[j] = r.command;
        if (out.wants(CostTerm::formation)) {
          out.put(CostTerm::formation, k, static_cast<int>(c), r.outputs.l - law.l_d);
          out.put(CostTerm::formation, k, static_cast<int>(c + 1),
                  m.constraints[c + 1].scale * wrap_angle(T(r.outputs.psi - wrap_angle(law.psi_d))));
        }
      } else {
        const auto b = static_cast<std::size_t>(f.leader_b);
        const auto& law = g.distance[fi];
        const auto r = controllers::separation_separation_command(pose[a], applied[a], pose[b], applied[b], pose[j], d, law);
        command[j] = r.command;
        if (out.wants(CostTerm::formation)) {
          out.put(CostTerm::formation, k, static_cast<int>(c), r.outputs_a.l - law.l_a_d);
          out.put(CostTerm::formation, k, static_cast<int>(c + 1), r.outputs_b.l - law.l_b_d);
        }
      }
      c += 2;
      const RobotModel& rb = m.robots[j];
      applied[j] = apply_limits(command[j], previous[j], m.dt, rb.limits, rb.half_separation).applied;
    }
    out.robot_terms(k, pose.data(), command.data(), applied.data(), &summary);

    // Phase 2: every robot integrates its applied command over dt.
    for (std::size_t i = 0; i < n; ++i) {
      pose[i] = integrate(m.integrator, pose[i], applied[i], m.dt);
      previous[i] = applied[i];
    }
  }
  out.finish(&summary);
  return summary;
}

}  // namespace lcform::tuning
