// The leader's reference of the paper: a virtual unicycle that heads for the
// target and goes round disturbing obstacles on their limit cycle (docs/equations.md section 5; seed eq. 12-17).
//
// A thin shell over limit_cycle_field.hpp: it holds the options and the state
// (reference point, active obstacle, frozen direction s, released obstacles).
// The reference does not look at the leader's measured pose: it starts at the
// leader's start position and moves at `speed` along the normalised field.
//
// Obstacles are seen through their covering discs (covering_discs.hpp): a
// circle is its own disc, a box or polygon a chain of discs along its long
// axis (so a long thin wall is not one huge circle). Each disc k of obstacle
// i has its own cycle radius r_v_k = formation_radius + r_k + delta (or the
// option r_v). The rules below act on discs ("disc" where the paper says
// obstacle); the direction rule uses the OBSTACLE's centre (its
// bounding_circle centre), so every disc of one obstacle is passed on the same side.
//
// Rules, all evaluated at the reference point P (not at the leader):
// - disturbing: disc k whose r_v_k disc the segment P -> target enters, whose
//   obstacle is within the sensing range (its true surface distance from P
//   <= sensing_range; 0: unlimited) and which is not in the released state below;
// - activation: with no active disc, the disturbing disc nearest to P by
//   SURFACE distance of the disc (|P - Q_k| - r_k) becomes active; s follows
//   the direction rule (tie: clockwise) and is frozen while that obstacle stays active;
// - switching: while one is active, a different disturbing disc that is
//   strictly nearer to P (disc surface distance) becomes active; a new s only
//   if it belongs to another obstacle (along one wall s stays, so the
//   reference runs along the chain instead of turning back);
// - release: the active disc is released when P is on the target's side,
//   (P - Q).(G - Q) > 0, and the field direction meets the direction P -> G:
//   |wrap(angle(G - P) - angle(f(P)))| < release_angle, or that signed angle
//   changed sign between two steps (both within +-90 deg; catches large steps
//   that would jump over the window), or -- only while P is inside the r_v
//   circle, after a start there -- when the straight path to the target moves
//   away from Q from P on, (G - P).(P - Q) >= 0 (so an inside start on the
//   target's side leaves at once instead of going a full lap). So it works
//   from outside and from inside the r_v circle. A released disc is not
//   re-activated while P stays on the target's side (the segment is tangent
//   to the circle at release and would re-trigger it); once P is back on the
//   far side it may be again;
// - arrival: a step that would reach the target is clamped to end exactly at
//   it; afterwards mode `arrived`, v = omega = 0.
//
// Option `cluster` (beyond the paper; docs/cluster_limit_cycle.md and
// cluster_cycles.hpp): obstacles whose avoidance circles overlap, and the
// covering discs of one concave polygon, become one cluster with one
// enclosing cycle (centre C, radius R covering every member's r_v circle) and
// one frozen direction, by the direction rule about C. The rules above then
// act on the clusters' cycles instead of their members' discs ("obstacle"
// reads "cluster": the sensing range takes the nearest member's surface,
// Reference::obstacle names the cluster's lowest-index member). Off (the
// default), every obstacle is its own group and the generator is the paper's.
//
// Option `moving_obstacles` (beyond the paper; docs/equations.md section 15):
// the generator observes the moving obstacles and the other teams' robots
// (their sensed positions and velocities, observe()). The cycle of a moving
// obstacle is defined in its frame: its discs sit where it is sensed, every
// rule about it takes the target as that frame sees it
// (target_in_obstacle_frame: g - w |g - P| / speed), and on its cycle the
// reference moves with the field's velocity plus the obstacle's,
// p' = speed f_hat + w. Another team's robots are discs of their footprint;
// the robots of one team share one frozen direction (as the discs of one
// obstacle). With every sensed velocity zero it is the paper's generator bit
// for bit. Off (the default), moving obstacles are planned as they are at t = 0.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/reference_generator.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/planners/covering_discs.hpp"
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
    double cover_aspect = 1.0;   // slice length / width of the covering discs of boxes and polygons
    int cover_max_discs = 16;    // at most this many covering discs per obstacle
    bool cluster = false;        // merge overlapping avoidance circles into one enclosing cycle per cluster
    double cluster_max_radius = 3.0;  // no enclosing cycle larger than this [m]; 0: no bound
    bool moving_obstacles = false;    // cycles in the moving obstacles' (and other teams' robots') frames
    // Not a scenario key: from this many covering discs on, the obstacle
    // search goes through a uniform grid (below, a plain scan). The result is
    // the same either way; tests compare the two.
    std::size_t grid_min_discs = 32;
  };

  static const ParamTable<Options>& param_table();

  explicit LimitCycleGenerator(Options options);

  /// Start check (registry.hpp: check_start), seed eq. 15: each obstacle's
  /// r_v circle (SetupResult::avoidance_radius) against the obstacle: one that
  /// lies within it leads the formation into it (refused); one that leaves
  /// less room than the formation's radius r_r beside it is a warning.
  static void check_start(const Options& options, const StartCheckContext& context,
                          std::vector<StrategyProblem>* problems);

  GeneratorSpecs specs() const override;
  SetupResult setup(const PlanningProblem& problem) override;
  void observe(double t, std::span<const MovingObstacle> moving) override;
  Reference reference(double t, const Pose& leader) override;
  void advance(double t, double dt) override;
  /// The reference point moves to the new leader's position and follows the field from there.
  bool hand_over(double t, const Pose& from) override;
  void clear() override;
  /// leader.csv calls ReferenceMode::avoiding `limit_cycle` (following an obstacle's cycle).
  std::string_view mode_name(ReferenceMode mode) const override;

  /// The reference point P [m] and the frozen direction s of the active obstacle (for tests).
  Vec2 point() const { return point_; }
  double direction() const { return direction_; }
  /// Largest cycle radius among the discs of obstacle i, or its cluster's
  /// enclosing cycle radius [m] (after setup); also what
  /// SetupResult::avoidance_radius reports per obstacle.
  double cycle_radius(int obstacle) const;

  struct AvoidanceCircle {
    Vec2 center;          // Q_k, centre of the covering disc (of a cluster: C) [m]
    double radius = 0.0;  // r_k, radius of the covering disc (of a cluster: covers its members' discs) [m]
    double r_v = 0.0;     // cycle radius [m]
    int obstacle = -1;    // index into World::obstacles (of a cluster: its lowest-index member)
    int group = -1;       // the obstacle's group (cluster), which shares one frozen direction
    // moving_obstacles only (else the defaults: a disc that stands still where it is declared):
    int slot = -1;        // its entry in the observed motions (a moving obstacle or a robot), -1: static
    int robot = -1;       // another team's robot (its index), -1: an obstacle's disc
    Vec2 declared_center; // the disc's centre where it is declared (t = 0) [m]
  };
  /// Every cycle (covering disc, or cluster) after setup.
  const std::vector<AvoidanceCircle>& discs() const { return circles_; }
  /// The members of every group (one obstacle each unless `cluster` merged some), after setup.
  const std::vector<std::vector<int>>& groups() const { return group_members_; }

 private:
  bool in_sensing_range(int i) const;
  bool disturbs(int i) const;
  double surface_distance_to(int i) const;
  int nearest_disturbing() const;
  int nearest_disturbing_in_grid() const;
  void build_grid();
  bool release_due(int i);
  Vec2 radial_hint(int i) const;
  void activate(int i);
  void update_mode();
  void update_reference();
  // moving_obstacles: the observed velocity of disc i (0 for a static disc), the
  // target its rules see, the centre its direction rule uses.
  Vec2 velocity_of(int i) const;
  Vec2 target_for(int i) const;
  Vec2 rule_centre(int i) const;
  int add_robot_circle(const MovingObstacle& m);

  Options options_;
  std::vector<Obstacle> obstacles_;       // copy of World::obstacles (for surface_distance)
  std::vector<Vec2> group_centres_;       // per group: the direction rule's centre (obstacle's bounding circle, or C)
  std::vector<std::vector<int>> group_members_;  // per group: its obstacles
  std::vector<double> obstacle_cycle_radius_;    // per obstacle: what cycle_radius reports
  std::vector<AvoidanceCircle> circles_;  // per cycle: centre, radius, r_v, obstacle, group
  std::vector<char> released_;            // per disc: released, P still on the target's side
  std::vector<int> released_list_;        // the discs whose flag is set (capacity: every disc)

  // Obstacle search with many discs: a uniform grid over the discs' centres,
  // built in setup (below Options::grid_min_discs discs a plain scan serves). The search
  // walks sample points along the segment P -> target, nearest first, and
  // visits the cells within max r_v + cell / 2 of each: every disc whose r_v
  // disc the segment enters is seen, and the walk stops once no disc farther
  // along can be nearer than the best found. Same result as the plain scan.
  struct DiscGrid {
    Vec2 origin;             // lower-left corner [m]
    double cell = 0.0;       // side of a cell [m]; 0: no grid
    int nx = 0, ny = 0;
    std::vector<int> first;  // per cell, into items; nx * ny + 1 entries
    std::vector<int> items;  // disc indices, ascending within a cell
  };
  DiscGrid grid_;
  double max_r_v_ = 0.0;                       // largest cycle radius of any disc [m]
  double max_disc_radius_ = 0.0;               // largest covering-disc radius [m]
  mutable std::vector<std::uint32_t> seen_;    // per disc: the search that last tested it
  mutable std::uint32_t search_ = 0;
  Vec2 target_;
  Vec2 point_;                      // reference point P [m]
  double heading_ = 0.0;            // theta_r [rad]
  int active_ = -1;                 // index of the active disc in circles_, -1: none
  double direction_ = kClockwise;   // s of the active obstacle
  double last_misalignment_ = 0.0;  // signed angle target vs field at the last check [rad]
  bool have_last_misalignment_ = false;
  bool arrived_ = false;
  bool ready_ = false;  // setup succeeded
  Reference current_;

  // moving_obstacles: what observe() last gave of each moving thing. Sized in
  // setup for PlanningProblem::max_moving, so observe() never allocates.
  struct Motion {
    Vec2 offset;           // sensed displacement from where it is declared [m] (a robot: its sensed centre)
    Vec2 velocity;         // sensed velocity [m/s]
    bool present = false;  // seen at the last observation
  };
  std::vector<Motion> motions_;        // per slot: the moving obstacles' first, then robots as first seen
  std::vector<int> obstacle_slot_;     // per obstacle: its slot, -1 if it stands still
  std::vector<int> moving_circles_;    // the discs that move, ascending
  std::vector<int> robot_circles_;     // the robots' discs, in the order first seen (ascending robot index)
  std::vector<std::pair<int, int>> team_groups_;  // (team, group) of the robots' groups
  std::size_t robot_capacity_ = 0;     // how many robot discs observe() may add
  double formation_radius_ = 0.0;      // r_r of the automatic r_v [m]
  bool expects_observe_ = false;       // the mode rules run in observe(), with the world as sensed
};

}  // namespace lcform::planners
