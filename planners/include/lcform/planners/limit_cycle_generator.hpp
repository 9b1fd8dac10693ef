// The leader's reference of the paper: a virtual unicycle that heads for the
// target and goes round disturbing obstacles on their limit cycle (equations.md section 5; seed eq. 12-17).
//
// A thin shell over limit_cycle_field.hpp: it holds the options and the state
// (reference point, active obstacle, frozen direction s, released obstacles).
// The reference does not look at the leader's measured pose: it starts at the
// leader's start position and moves at `speed` along the normalised field.
//
// Rules, all evaluated at the reference point P (not at the leader):
// - disturbing: obstacle i (circle of its bounding_circle, cycle radius r_v_i)
//   whose r_v_i disc the segment P -> target enters, which is within the
//   sensing range (surface distance from P <= sensing_range; 0: unlimited)
//   and which is not in the released state below;
// - activation: with no active obstacle, the disturbing obstacle nearest to P
//   by SURFACE distance becomes active; s follows the direction rule (tie:
//   clockwise) and is frozen while it stays active;
// - switching: while one is active, a different disturbing obstacle that is
//   strictly nearer to P (surface distance) becomes active, with a new s;
// - release: the active obstacle is released when P is on the target's side,
//   (P - Q).(G - Q) > 0, and the field direction meets the direction P -> G:
//   |wrap(angle(G - P) - angle(f(P)))| < release_angle, or that signed angle
//   changed sign between two steps (both within +-90 deg; catches large steps
//   that would jump over the window), or -- only while P is inside the r_v
//   circle, after a start there -- when the straight path to the target moves
//   away from Q from P on, (G - P).(P - Q) >= 0 (so an inside start on the
//   target's side leaves at once instead of going a full lap). So it works
//   from outside and from inside the r_v circle. A released obstacle is not
//   re-activated while P stays on the target's side (the segment is tangent
//   to the circle at release and would re-trigger it); once P is back on the
//   far side it may be again;
// - arrival: a step that would reach the target is clamped to end exactly at
//   it; afterwards mode `arrived`, v = omega = 0.
#pragma once

#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/reference_generator.hpp"
#include "lcform/planners/limit_cycle_field.hpp"

namespace lcform::planners {

class LimitCycleGenerator final : public ReferenceGenerator {
 public:
  struct Options {
    double speed = 0.2;          // reference speed v_r [m/s]
    double r_v = 0.0;            // cycle radius [m]; 0: automatic, formation_radius + r_o + delta
    double delta = 0.1;          // safety distance of the automatic r_v [m]
    double sensing_range = 0.0;  // obstacles whose surface is farther from P are ignored [m]; 0: unlimited
    double release_angle = deg_to_rad(2.0);  // [rad]; written `release_angle_deg` in degrees
  };

  static const ParamTable<Options>& param_table();

  explicit LimitCycleGenerator(Options options);

  GeneratorSpecs specs() const override;
  SetupResult setup(const PlanningProblem& problem) override;
  Reference reference(double t, const Pose& leader) override;
  void advance(double t, double dt) override;
  void clear() override;

  /// The reference point P [m] and the frozen direction s of the active obstacle (for tests).
  Vec2 point() const { return point_; }
  double direction() const { return direction_; }
  /// Cycle radius used for obstacle i [m] (after setup).
  double cycle_radius(int obstacle) const { return circles_[static_cast<std::size_t>(obstacle)].r_v; }

 private:
  struct AvoidanceCircle {
    Vec2 center;       // Q [m]
    double r_v = 0.0;  // [m]
  };

  bool in_sensing_range(int i) const;
  bool disturbs(int i) const;
  double surface_distance_to(int i) const;
  int nearest_disturbing() const;
  bool release_due(int i);
  Vec2 radial_hint(int i) const;
  void activate(int i);
  void update_mode();
  void update_reference();

  Options options_;
  std::vector<Obstacle> obstacles_;       // copy of World::obstacles (for surface_distance)
  std::vector<AvoidanceCircle> circles_;  // per obstacle: bounding circle centre and r_v
  std::vector<char> released_;            // per obstacle: released, P still on the target's side
  Vec2 target_;
  Vec2 point_;                      // reference point P [m]
  double heading_ = 0.0;            // theta_r [rad]
  int active_ = -1;                 // index of the active obstacle, -1: none
  double direction_ = kClockwise;   // s of the active obstacle
  double last_misalignment_ = 0.0;  // signed angle target vs field at the last check [rad]
  bool have_last_misalignment_ = false;
  bool arrived_ = false;
  bool ready_ = false;  // setup succeeded
  Reference current_;
};

}  // namespace lcform::planners
