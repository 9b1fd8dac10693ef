// Baseline reference for the leader: Khatib's artificial potential field
// (O. Khatib, "Real-time obstacle avoidance for manipulators and mobile robots", IJRR 1986).
//
// A virtual reference point P starts at the leader's start and moves at
// `speed` along the normalised negative gradient of
//   U(P) = U_att(P) + sum_i U_rep,i(P),
//   U_att = 1/2 k_att d^2                         for d = |P - G| <= d*,
//         = k_att (d* d - 1/2 d*^2)               beyond (conic: |grad| = k_att d*, so far targets do not swamp the repulsion),
//   U_rep,i = 1/2 k_rep (1/rho_i - 1/rho0)^2      for rho_i < rho0, else 0,
//   rho_i = max(surface_distance(obstacle_i, P) - formation_radius, rho_min),
// so the repulsion acts on the disc that covers the formation. Any shape
// works through surface_distance: its gradient is a central finite
// difference with step fd_step (1e-5 m; exact for lines and circles up to
// round-off, the mean of the one-sided gradients on a medial axis).
// Units: U in m^2, k_att dimensionless, k_rep in m^4, distances in m.
//
// Motion: the reference is a unicycle (so the tracker and the followers get a
// feasible motion even where the descent direction jumps, as at a minimum):
// with delta = wrap(angle(-grad U(P)) - theta_r),
//   omega_r = clamp(delta / dt, -max_turn_rate, max_turn_rate),
//   v_r = speed max(0, cos(delta)),
// and one step moves theta_r by omega_r dt and P by v_r dt along the mean
// heading of the step (midpoint rule). Where the field turns slowly this is
// P moving along -grad U / |grad U| at `speed`; where it reverses, the
// reference stops and turns in place. The last step that would reach the
// target is clamped to end on it (mode `arrived`, v = omega = 0).
//
// A map (World::map): its boxes do not repel one by one; the map repels as
// one obstacle, through its signed distance field (occupancy_map.hpp: within
// a cell of the exact distance to the blocked cells, bilinear between cell
// centres), in place of surface_distance; Reference::obstacle then names the
// map's first box.
//
// Local minima: the run ends as `stuck` (ReferenceMode::stuck, which the
// simulator turns into RunStatus::stuck) when |grad U| < min_gradient away
// from the target, or when P's net displacement over the last stuck_window
// seconds is below stuck_progress (at a minimum P jitters about one point).
// Mode `to_target` while no obstacle is within rho0, else `trajectory` with
// Reference::obstacle the obstacle of the largest repulsive gradient.
//
// Moving obstacles and other teams' robots (docs/equations.md section 13.2;
// GeneratorSpecs::observes_moving): at every step the field is evaluated on
// what the sensors give of them then. A moving obstacle's shape is moved by
// its sensed displacement (rho_i = surface_distance(obstacle_i, P - D_i)), and
// another team's robot repels as a disc of its footprint, with the same U_rep.
// Their velocities are not used: the field reacts to where they are, it
// does not predict where they will be.
#pragma once

#include <memory>
#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/occupancy_map.hpp"
#include "lcform/core/reference_generator.hpp"

namespace lcform::planners {

class PotentialFieldGenerator final : public ReferenceGenerator {
 public:
  struct Options {
    double speed = 0.2;            // reference speed v_r [m/s]
    double k_att = 1.0;            // attractive gain [-]
    double conic_distance = 1.0;   // d*: quadratic within, conic beyond [m]
    double k_rep = 0.05;           // repulsive gain [m^4]
    double rho0 = 0.5;             // influence distance of an obstacle beyond the formation disc [m]
    double rho_min = 1e-3;         // floor of rho, so the repulsion stays finite [m]
    double fd_step = 1e-5;         // finite-difference step of the distance gradient [m]
    double stuck_window = 4.0;     // window of the progress test [s]
    double stuck_progress = 0.1;   // least net displacement of P over the window [m]
    double min_gradient = 1e-6;    // |grad U| below this away from the target: stuck [m]
    double max_turn_rate = 1.0;    // largest |omega_r| [rad/s]
  };

  static const ParamTable<Options>& param_table();

  explicit PotentialFieldGenerator(Options options);

  GeneratorSpecs specs() const override;
  SetupResult setup(const PlanningProblem& problem) override;
  Reference reference(double t, const Pose& leader) override;
  void observe(double t, std::span<const MovingObstacle> moving) override;
  void advance(double t, double dt) override;
  void clear() override;

  /// Gradient of U at p [m] (for tests); `dominant` gets the obstacle of the
  /// largest repulsive gradient, -1 if none is within rho0.
  Vec2 gradient(Vec2 p, int* dominant = nullptr) const;
  /// The reference point P [m].
  Vec2 point() const { return point_; }
  bool stuck() const { return stuck_; }

 private:
  Vec2 descent_direction(Vec2 p, double* gradient_norm, int* dominant) const;
  void update_reference(double dt);

  double omega_ = 0.0;  // turn rate of the next step [rad/s]
  double v_ = 0.0;      // speed of the next step [m/s]

  Options options_;
  std::vector<Obstacle> obstacles_;  // copy of World::obstacles, without a map's boxes
  std::vector<Vec2> start_point_;    // per obstacle: its reference point at t = 0 [m]
  std::vector<Vec2> offset_;         // per obstacle: its sensed displacement since t = 0 [m] (zero: static)
  std::vector<char> moved_;          // per obstacle: whether observe() has moved it
  std::vector<Circle> others_;       // other teams' robots as observed (capacity max_moving, sized in setup)
  std::shared_ptr<const OccupancyMap> map_;  // World::map, shared
  int map_obstacle_ = -1;              // the map's first box, reported as the dominant obstacle
  double formation_radius_ = 0.0;    // [m]
  Vec2 target_;
  Vec2 point_;                  // P [m]
  double heading_ = 0.0;        // theta_r [rad]
  std::vector<Vec2> history_;   // ring buffer of P, one entry per step, window + 1 long
  long steps_ = 0;              // steps advanced
  long window_steps_ = 1;       // stuck_window / dt
  bool arrived_ = false;
  bool stuck_ = false;
  bool ready_ = false;
  double dt_ = 0.01;            // control period of the problem [s]
  Reference current_;
};

}  // namespace lcform::planners
