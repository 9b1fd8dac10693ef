// A minimal hand-written control loop for the paper scenario
// (experiments/scenarios/paper.yaml): three robots, topology SB12C & SB13SB23C,
// one circular obstacle avoided by the limit-cycle reference.
//
// It does the same arithmetic as the framework's Simulator step, calling the
// same pure functions (limit_cycle_field.hpp, kanayama_law.hpp,
// formation_laws.hpp, drive.hpp, unicycle.hpp), but with no framework around
// it: no virtual calls, no registry, no frames, no observers, no status
// checks. It is the yardstick of the benchmark `BM_PaperStep_*`: the ratio of
// the framework's step to this loop is the overhead of the framework.
// tests/test_handwritten_loop.cpp checks that its poses are bit-identical to
// the framework's at every step of the paper run.
//
// Header-only (the test includes it by a relative path). Setup reads the
// options from a loaded Scenario once; step() allocates nothing.
#pragma once

#include <cmath>
#include <stdexcept>
#include <variant>

#include "lcform/controllers/formation_laws.hpp"
#include "lcform/controllers/kanayama_controller.hpp"
#include "lcform/controllers/kanayama_law.hpp"
#include "lcform/controllers/separation_bearing_controller.hpp"
#include "lcform/controllers/separation_separation_controller.hpp"
#include "lcform/controllers/singularity_params.hpp"
#include "lcform/core/drive.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/unicycle.hpp"
#include "lcform/planners/limit_cycle_field.hpp"
#include "lcform/planners/limit_cycle_generator.hpp"

namespace lcform::bench {

/// The limit-cycle reference of LimitCycleGenerator for ONE circular obstacle
/// with a fixed r_v and unlimited sensing range (the paper's case): the same
/// rules (activation, release, arrival), written out for one disc.
struct HandLimitCycle {
  Vec2 centre;          // Q, the obstacle's centre [m]
  double r_v = 1.0;     // [m]
  double speed = 0.2;   // [m/s]
  double release_angle = 0.0;
  Vec2 target;
  Vec2 point;           // P
  double heading = 0.0;
  bool active = false;
  bool released = false;
  double direction = planners::kClockwise;
  double last_misalignment = 0.0;
  bool have_last_misalignment = false;
  bool arrived = false;
  // The current reference.
  Pose ref_pose;
  double ref_v = 0.0;
  double ref_omega = 0.0;

  Vec2 along() const {
    return planners::unit_field_direction(point, centre, direction, r_v, target - centre);
  }

  bool release_due() {
    const double m = planners::misalignment_to_target(point, target, along());
    const bool crossed = have_last_misalignment && std::abs(last_misalignment) < 0.5 * kPi &&
                         std::abs(m) < 0.5 * kPi && ((last_misalignment < 0.0) != (m < 0.0));
    last_misalignment = m;
    have_last_misalignment = true;
    if (!planners::on_target_side(point, target, centre)) return false;
    if (std::abs(m) < release_angle || crossed) return true;
    const Vec2 from_center = point - centre;
    return dot(from_center, from_center) < r_v * r_v && dot(target - point, from_center) >= 0.0;
  }

  void update_mode() {
    if (released && !planners::on_target_side(point, target, centre)) released = false;
    if (!released && !active && planners::segment_enters_circle(point, target, centre, r_v)) {
      active = true;
      direction = planners::rotation_direction(point, target, centre);
      have_last_misalignment = false;
    }
    if (active && release_due()) {
      released = true;
      active = false;
    }
  }

  void update_reference() {
    if (arrived) {
      ref_v = 0.0;
      ref_omega = 0.0;
    } else if (active) {
      const Vec2 a = along();
      heading = std::atan2(a.y, a.x);
      ref_v = speed;
      ref_omega = speed * planners::limit_cycle_curvature(point.x - centre.x, point.y - centre.y, direction, r_v);
    } else {
      const Vec2 to_target = target - point;
      heading = std::atan2(to_target.y, to_target.x);
      ref_v = speed;
      ref_omega = 0.0;
    }
    ref_pose = {point.x, point.y, heading};
  }

  void start(const Pose& leader_start) {
    point = {leader_start.x, leader_start.y};
    heading = leader_start.theta;
    arrived = norm(target - point) == 0.0;
    if (!arrived) update_mode();
    update_reference();
  }

  void advance(double dt) {
    if (arrived) return;
    const double step = speed * dt;
    const Vec2 to_target = target - point;
    const double distance = norm(to_target);
    if (!active || distance <= step) {
      if (distance <= step) {
        point = target;
        arrived = true;
      } else {
        point = point + (step / distance) * to_target;
      }
    } else {
      point = planners::rk4_unit_field_step(point, centre, direction, r_v, step, target - centre);
    }
    if (!arrived) update_mode();
    update_reference();
  }
};

/// The paper's three robots: leader 0 (Kanayama), follower 1 (l-psi to 0),
/// follower 2 (l-l to 0 and 1).
struct HandwrittenPaperLoop {
  static constexpr int kRobots = 3;
  double dt = 0.01;
  HandLimitCycle reference;
  controllers::KanayamaGains gains;
  controllers::SeparationBearingLaw law1;
  controllers::SeparationSeparationLaw law2;
  double head_offset[kRobots] = {};
  double half_separation[kRobots] = {};
  DriveLimits limits[kRobots];
  Pose pose[kRobots];
  Twist applied[kRobots];
  Twist previous[kRobots];

  /// Reads the paper scenario's options; throws if the scenario is not of the paper's shape.
  explicit HandwrittenPaperLoop(const Scenario& s) {
    if (s.robots.size() != kRobots || s.teams[0].followers.size() != 2 || s.world.obstacles.size() != 1 ||
        !s.world.target || s.teams[0].reference.type != "limit_cycle" || s.teams[0].tracking.type != "kanayama" ||
        s.simulation.integrator != Integrator::rk4 || s.teams[0].followers[0].law.type != "separation_bearing" ||
        s.teams[0].followers[1].law.type != "separation_separation" || s.teams[0].followers[0].robot != 1 ||
        s.teams[0].followers[1].robot != 2 || s.teams[0].followers[0].leaders != std::vector<int>{0} ||
        s.teams[0].followers[1].leaders != std::vector<int>{0, 1})
      throw std::invalid_argument("HandwrittenPaperLoop: not the paper scenario's shape");
    const auto* circle = std::get_if<Circle>(&s.world.obstacles[0].shape);
    const auto lc = planners::LimitCycleGenerator::param_table().build(s.teams[0].reference.params);
    if (circle == nullptr || !(lc.r_v > 0.0) || lc.sensing_range > 0.0)
      throw std::invalid_argument("HandwrittenPaperLoop: needs one circle, a fixed r_v and unlimited sensing");
    dt = s.simulation.dt;
    const auto k = controllers::KanayamaController::param_table().build(s.teams[0].tracking.params);
    gains = {k.k1, k.k2, k.k3};
    const auto b = controllers::SeparationBearingController::param_table().build(s.teams[0].followers[0].law.params);
    law1 = {b.l, b.psi, b.k_l, b.k_psi, controllers::singularity_guard(b)};
    const auto c = controllers::SeparationSeparationController::param_table().build(s.teams[0].followers[1].law.params);
    law2 = {c.l_a, c.l_b, c.k_a, c.k_b, controllers::singularity_guard(c)};
    for (int i = 0; i < kRobots; ++i) {
      const RobotSpec& r = s.robots[static_cast<std::size_t>(i)];
      head_offset[i] = r.head_offset;
      half_separation[i] = r.half_wheel_separation();
      limits[i] = r.limits;
      pose[i] = r.initial_pose;
    }
    reference.centre = circle->center;
    reference.r_v = lc.r_v;
    reference.speed = lc.speed;
    reference.release_angle = lc.release_angle;
    reference.target = *s.world.target;
    reference.start(pose[0]);
  }

  /// Phase 1: every robot's applied command (leader, then followers in graph order).
  void compute_commands() {
    const auto lead = controllers::kanayama_command(pose[0], reference.ref_pose, reference.ref_v, reference.ref_omega, gains);
    applied[0] = apply_limits(lead.twist, previous[0], dt, limits[0], half_separation[0]).applied;
    const auto f1 = controllers::separation_bearing_command(pose[0], applied[0], pose[1], head_offset[1], law1);
    applied[1] = apply_limits(f1.command, previous[1], dt, limits[1], half_separation[1]).applied;
    const auto f2 = controllers::separation_separation_command(pose[0], applied[0], pose[1], applied[1], pose[2],
                                                               head_offset[2], law2);
    applied[2] = apply_limits(f2.command, previous[2], dt, limits[2], half_separation[2]).applied;
  }

  /// Phase 2: integrate every robot, then move the reference.
  void integrate() {
    for (int i = 0; i < kRobots; ++i) {
      pose[i] = integrate_rk4(pose[i], applied[i], dt);
      previous[i] = applied[i];
    }
    reference.advance(dt);
  }

  void step() {
    compute_commands();
    integrate();
  }
};

}  // namespace lcform::bench
