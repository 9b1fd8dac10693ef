// The tuner's cost of one scenario as residuals of a simulated run
// (docs/equations.md section 10): a CostObserver watches the frames of the
// simulator's own run (BasicSimulator<T>::run) and writes one block of
// residuals per cost term, on T = double for values and T = Jet for exact
// derivatives. Nothing here re-implements the step: the observer reads what
// the run computed (poses, commands before and after the limits, the
// leader's tracking error, every formation constraint).
//
// Switching and saturation: the run is piecewise smooth. Every branch (the
// drive limits, the damped least squares of a singular formation step, the
// faults' dead band and clamp, a frame that is or is not delivered) is
// decided on values, and a Jet carries the derivative of the branch taken; at
// a switch the cost is continuous but its derivative may jump. The
// reference runs on values (exact for generators that ignore the leader's
// pose, GeneratorSpecs::uses_leader_pose). Random draws are common random
// numbers: the same scenario seed gives the same noise at every evaluation,
// so the cost is a deterministic function of the gains, and the noise is a
// constant of the derivative. Limit violations and the clearance barrier are
// squared hinges (C1). The time to target is interpolated between the steps
// where the leader's distance to the target crosses the arrival radius, so it
// is continuous in the gains. The run has a fixed horizon and does not stop
// at arrival. Nothing in on_step allocates.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "lcform/core/shape_distance.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/tuning/tuning_spec.hpp"

namespace lcform::tuning {

/// Where each cost term's residuals lie. Term-major: block t holds its
/// per-step residuals step after step (`per_step` of them per step).
struct ResidualLayout {
  struct Block {
    CostTerm term = CostTerm::tracking;
    int offset = 0;
    int per_step = 0;  // 0 for the single time-to-target residual
    int count = 0;
  };
  std::vector<Block> blocks;
  int total = 0;
  // Which limits get a residual, per robot: wheel, v, omega (finite limits only).
  std::vector<std::array<bool, 3>> limit_used;
};

/// What the observer needs of one scenario, fixed before the optimisation.
struct CostModel {
  double dt = 0.01;
  std::int64_t steps = 0;  // the horizon: residuals at k = 0..steps-1, the final state at k = steps
  CostWeights weights;
  /// The factor of each term's residuals: sqrt(w / (N scale) * member weight) for
  /// per-step terms (N = steps), sqrt(w / scale * member weight) for the time to target.
  std::array<double, kNumCostTerms> factor{};
  ResidualLayout layout;
  std::vector<double> bearing_scale;  // per constraint: a bearing error [rad] counts as the arc at the pair's l_d [m]
  std::vector<ObstacleOutline> obstacles;
  std::optional<Vec2> target;
  double arrival_radius = 0.05;
  double nominal_speed = 0.2;  // [m/s] of the reference: extrapolates a time to target past the horizon
  std::vector<std::vector<Pose>> fit_target;  // [k][robot]: poses the trajectory-fit term pulls towards
};

/// The residual layout of a scenario for the weights (terms with weight 0,
/// or with nothing to measure, get no block).
ResidualLayout make_layout(const Scenario& scenario, const CostWeights& weights, std::size_t constraints,
                           std::int64_t steps);

/// Figures of one evaluation besides its residuals (values only).
struct RunFigures {
  double min_clearance = std::numeric_limits<double>::infinity();  // footprint to obstacle surface [m]
  double peak_wheel_speed = 0.0;  // largest commanded wheel speed [m/s]
  double time_to_target = 0.0;    // interpolated, or extrapolated past the horizon [s]
  bool arrived = false;           // within the horizon
};

template <class T>
class CostObserver final : public BasicStepObserver<T> {
 public:
  CostObserver(const CostModel& model, const Scenario& scenario, T* residuals)
      : m_(model), robots_(scenario.robots), r_(residuals) {
    for (const ResidualLayout::Block& b : m_.layout.blocks) block_[static_cast<int>(b.term)] = &b;
    int slot = 0;
    limit_slot_.assign(m_.layout.limit_used.size(), 0);
    for (std::size_t i = 0; i < m_.layout.limit_used.size(); ++i) {
      limit_slot_[i] = slot;
      for (bool u : m_.layout.limit_used[i]) slot += u ? 1 : 0;
    }
  }

  void on_step(const BasicSimulator<T>& simulator, const StepFrame_<T>& frame) override {
    const std::int64_t k = frame.step;
    if (k > m_.steps) return;
    leader_distance(k, frame.robots[0].pose);
    if (k == m_.steps) {
      finish();
      return;
    }
    if (wants(CostTerm::tracking)) {
      put(CostTerm::tracking, k, 0, frame.leader().error.e1);
      put(CostTerm::tracking, k, 1, frame.leader().error.e2);
    }
    if (wants(CostTerm::formation)) {
      for (std::size_t c = 0; c < frame.constraints.size(); ++c) {
        // A constraint a formation schedule's change has replaced, or not brought in yet, costs nothing.
        if (!simulator.constraint_active(c)) {
          put(CostTerm::formation, k, static_cast<int>(c), T(0.0));
          continue;
        }
        const ConstraintSample_<T>& s = frame.constraints[c];
        const double scale = m_.bearing_scale[c];
        put(CostTerm::formation, k, static_cast<int>(c),
            scale > 0.0 ? T(scale * wrap_angle(T(s.value - s.setpoint))) : T(s.value - s.setpoint));
      }
    }
    robot_terms(k, frame);
  }

  const RunFigures& figures() const { return figures_; }

 private:
  bool wants(CostTerm t) const { return block_[static_cast<int>(t)] != nullptr; }
  void put(CostTerm t, std::int64_t k, int i, const T& e) {
    const ResidualLayout::Block& b = *block_[static_cast<int>(t)];
    r_[b.offset + k * b.per_step + i] = m_.factor[static_cast<std::size_t>(t)] * e;
  }
  static T hinge(const T& x) { return x > 0.0 ? x : T(0.0); }

  void robot_terms(std::int64_t k, const StepFrame_<T>& frame) {
    using std::abs;
    for (std::size_t i = 0; i < frame.robots.size(); ++i) {
      const RobotFrame_<T>& rf = frame.robots[i];
      const RobotSpec& rb = robots_[i];
      const double r = rb.half_wheel_separation();
      const WheelSpeeds_<T> cw = to_wheels(rf.command, r);
      const T fastest = abs(cw.left) > abs(cw.right) ? T(abs(cw.left)) : T(abs(cw.right));
      figures_.peak_wheel_speed = std::max(figures_.peak_wheel_speed, value_of(fastest));
      if (wants(CostTerm::effort)) {
        const WheelSpeeds_<T> aw = to_wheels(rf.applied, r);
        put(CostTerm::effort, k, static_cast<int>(2 * i), aw.left);
        put(CostTerm::effort, k, static_cast<int>(2 * i + 1), aw.right);
      }
      if (wants(CostTerm::limit_violation)) {
        const auto& used = m_.layout.limit_used[i];
        int slot = limit_slot_[i];
        if (used[0]) put(CostTerm::limit_violation, k, slot++, hinge(T(fastest - rb.limits.wheel_speed_max)));
        if (used[1]) put(CostTerm::limit_violation, k, slot++, hinge(T(abs(rf.command.v) - rb.limits.v_max)));
        if (used[2])
          put(CostTerm::limit_violation, k, slot++, r * hinge(T(abs(rf.command.omega) - rb.limits.omega_max)));
      }
      for (std::size_t o = 0; o < m_.obstacles.size(); ++o) {
        const T clearance = outline_distance(m_.obstacles[o], rf.pose.x, rf.pose.y) - rb.radius;
        figures_.min_clearance = std::min(figures_.min_clearance, value_of(clearance));
        if (wants(CostTerm::clearance_barrier))
          put(CostTerm::clearance_barrier, k, static_cast<int>(i * m_.obstacles.size() + o),
              hinge(T(m_.weights.safety_distance - clearance)));
      }
      if (wants(CostTerm::trajectory_fit)) {
        const Pose& target = m_.fit_target[static_cast<std::size_t>(k)][i];
        put(CostTerm::trajectory_fit, k, static_cast<int>(2 * i), T(rf.pose.x - target.x));
        put(CostTerm::trajectory_fit, k, static_cast<int>(2 * i + 1), T(rf.pose.y - target.y));
      }
    }
  }

  /// The leader's distance to the target at step k, for the interpolated time to target.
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

  void finish() {
    if (m_.target && !crossed_) {
      // Past the horizon: the rest of the way at the reference's speed.
      t_star_ = T(m_.dt * static_cast<double>(m_.steps)) + (last_ - m_.arrival_radius) / m_.nominal_speed;
    }
    figures_.arrived = crossed_;
    figures_.time_to_target = value_of(t_star_);
    if (wants(CostTerm::time_to_target)) {
      const ResidualLayout::Block& b = *block_[static_cast<int>(CostTerm::time_to_target)];
      r_[b.offset] = m_.factor[static_cast<std::size_t>(CostTerm::time_to_target)] * t_star_;
    }
  }

  const CostModel& m_;
  const std::vector<RobotSpec>& robots_;
  T* r_;
  const ResidualLayout::Block* block_[kNumCostTerms] = {};
  std::vector<int> limit_slot_;
  RunFigures figures_;
  bool crossed_ = false;
  T last_{};
  T t_star_{};
};

}  // namespace lcform::tuning
