// Reference generator "vortex_field": a vector-field avoidance method (a
// vortex field round each obstacle, in the spirit of De Luca & Oriolo,
// "Local incremental planning for nonholonomic mobile robots", ICRA 1994),
// written outside lcform as a plugin.
//
// A virtual reference point P starts at the leader's start and moves at
// `speed` along the unit vector field
//
//   u(P) = normalise( g(P) + sum_i w_i(P) (s_i t_i(P) + n_i(P)) )
//
//   g      unit vector from P towards the target
//   rho_i  clearance of obstacle i: surface_distance(obstacle_i, P) - formation_radius [m]
//   n_i    outward unit normal of obstacle i at P (central differences of the surface distance, step 1e-5 m)
//   t_i    n_i turned by +90 deg; s_i = +1 or -1 is the sense of circulation, chosen when P enters the
//          obstacle's influence (rho_i < rho0) as the one whose tangent points more towards the target, and
//          kept until P leaves it (so P goes round the short way and never reverses halfway)
//   w_i    = k_vortex max(0, 1 - rho_i / rho0)   [-]: 0 at the edge of the influence, k_vortex at contact
//
// Where the target lies straight behind an obstacle (g = -n_i) P circulates at
// the clearance where w_i = 1, rho = rho0 (1 - 1 / k_vortex); it leaves the
// obstacle once the target is no longer behind it.
// Motion (as lcform's potential_field): the reference is a unicycle, with
// delta = wrap(angle(u) - theta_r), omega_r = clamp(delta / dt, +-max_turn_rate),
// v_r = speed max(0, cos delta); one step moves P along the step's mean heading.
// The step that would reach the target ends on it (mode `arrived`). A run
// whose P moved less than stuck_progress over stuck_window seconds ends as
// `stuck` (a vortex field has no minima in front of one convex obstacle, but
// can have them between several).
// The reference never looks at the leader's measured pose (specs()
// uses_leader_pose = false), so the tuner differentiates the formation and
// tracking gains exactly in scenarios that use it.
#pragma once

#include <cstdint>
#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/reference_generator.hpp"

namespace external {

class VortexFieldGenerator final : public lcform::ReferenceGenerator {
 public:
  struct Options {
    double speed = 0.2;           // [m/s] reference speed
    double k_vortex = 2.0;        // [-] weight of the field round an obstacle at contact (> 1 keeps P off it)
    double rho0 = 0.6;            // [m] influence: clearance beyond which an obstacle does not act
    double max_turn_rate = 1.0;   // [rad/s] largest |omega_r|
    double stuck_window = 10.0;   // [s] window of the progress test
    double stuck_progress = 0.1;  // [m] least net displacement of P over the window
  };

  static const lcform::ParamTable<Options>& param_table();

  explicit VortexFieldGenerator(Options options) : options_(options) {}

  lcform::GeneratorSpecs specs() const override;
  lcform::SetupResult setup(const lcform::PlanningProblem& problem) override;
  lcform::Reference reference(double t, const lcform::Pose& leader) override;
  void advance(double t, double dt) override;
  void clear() override;

  /// The field's direction at p (a unit vector) with the circulation senses
  /// chosen so far; `dominant` gets the obstacle of the largest weight (-1: none acts).
  lcform::Vec2 direction(lcform::Vec2 p, int* dominant) const;

 private:
  void choose_senses(lcform::Vec2 p);
  void update_reference(double dt);

  Options options_;
  std::vector<lcform::Obstacle> obstacles_;  // copy of World::obstacles (a map's boxes included)
  std::vector<std::int8_t> sense_;           // per obstacle: +1, -1, or 0 while P is outside its influence
  double formation_radius_ = 0.0;            // [m]
  lcform::Vec2 target_;
  lcform::Vec2 point_;                       // P [m]
  double heading_ = 0.0;                     // theta_r [rad]
  std::vector<lcform::Vec2> history_;        // ring buffer of P, one entry per step, window + 1 long
  long steps_ = 0;
  long window_steps_ = 1;
  double v_ = 0.0, omega_ = 0.0;             // of the next step [m/s, rad/s]
  bool ready_ = false, arrived_ = false, stuck_ = false;
  lcform::Reference current_;
};

}  // namespace external
