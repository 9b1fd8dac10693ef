// Interface of a reference generator for the leader (a planner, in OMPL's
// words): the limit-cycle field of the paper, analytic curves for tests, and
// later the potential field and the tracker of an OMPL path.
//
// Life cycle (as OMPL's base::Planner): `setup` once before the run, which
// may plan under a budget and can fail; then each step `reference(t, leader)`
// gives the reference at time t (cheap: no allocation, no I/O, no
// exceptions), and `advance(dt)` moves the generator's internal state to
// t + dt after all robots have computed their commands; `clear` forgets
// everything so that `setup` can be called again. A generator that declares
// a replan period (GeneratorSpecs::replan_period) also gets `replan` between
// steps, at every multiple of that period: outside the real-time step, so it
// may allocate and plan (the simulator's between_steps()).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lcform/core/scalar.hpp"
#include "lcform/core/types.hpp"
#include "lcform/core/world.hpp"

namespace lcform {

/// What the reference is doing; written to leader.csv as text (the
/// generator's ReferenceGenerator::mode_name). The states are generic: any
/// generator may set any of them; the formation schedule's triggers `on:
/// cycle_enter` / `on: cycle_leave` watch `avoiding` (docs/equations.md 17).
enum class ReferenceMode : std::uint8_t {
  to_target,    // heading straight for the target
  avoiding,     // going round an obstacle to avoid it (Reference::obstacle: which one)
  arrived,      // reference at the target, holding still
  trajectory,   // an analytic curve or a planned path
  stuck,        // the generator knows it cannot make progress
};

/// Every mode, in enum order.
inline constexpr ReferenceMode kReferenceModes[] = {ReferenceMode::to_target, ReferenceMode::avoiding,
                                                    ReferenceMode::arrived, ReferenceMode::trajectory,
                                                    ReferenceMode::stuck};

/// The generic name of a mode (what a generator that does not name its own writes).
std::string_view to_string(ReferenceMode mode);

/// The leader's reference at one time. Generators compute it on double
/// (Reference); the tracking law of a Jet run receives it as Reference_<Jet>
/// with zero derivatives (lift_reference), which is exact for generators
/// whose reference does not depend on the leader's pose (GeneratorSpecs).
template <class T>
struct Reference_ {
  Pose_<T> pose;        // reference pose [m, m, rad]
  T v{};                // reference speed v_r [m/s]
  T omega{};            // reference turn rate omega_r [rad/s]
  ReferenceMode mode = ReferenceMode::trajectory;
  int obstacle = -1;    // index of the active obstacle in World::obstacles, -1 if none
};
using Reference = Reference_<double>;

template <class T>
Reference_<T> lift_reference(const Reference& r) {
  return Reference_<T>{Pose_<T>{T(r.pose.x), T(r.pose.y), T(r.pose.theta)}, T(r.v), T(r.omega), r.mode, r.obstacle};
}

/// What a generator perceives of one moving thing at a step, as the sensing
/// model gives it (docs/equations.md section 13.2): a moving obstacle, or a
/// robot of another team. Positions and velocities are the sensed ones
/// (the sensing faults applied); a robot's velocity is its applied command
/// of the step before, along its sensed heading.
struct MovingObstacle {
  Vec2 position;        // reference point [m]: an obstacle's bounding-circle centre, a robot's centre
  Vec2 velocity;        // [m/s]
  double radius = 0.0;  // of a covering disc [m]: the obstacle's bounding circle, the robot's footprint
  int obstacle = -1;    // index into World::obstacles, -1 for a robot
  int robot = -1;       // robot index, -1 for an obstacle
  int team = -1;        // the robot's team, -1 for an obstacle
};

/// What a generator needs to know before the run.
struct PlanningProblem {
  /// The obstacles (a moving one as it is at t = 0, with its motion) and the
  /// team's target. A generator that does not observe (GeneratorSpecs::
  /// observes_moving) plans on the world at t = 0.
  const World* world = nullptr;
  Pose leader_start;
  /// Radius of a disc about the leader's centre that covers every robot's
  /// footprint at the start [m] (the r_r of seed eq. 15 for the formation).
  double formation_radius = 0.0;
  double dt = 0.01;          // control period [s]
  std::uint64_t seed = 0;    // for generators that sample
  /// How many moving things observe() may pass at most (moving obstacles and
  /// other teams' robots), so that a generator sizes its storage in setup.
  std::size_t max_moving = 0;
};

/// Capabilities, declared as OMPL's PlannerSpecs.
struct GeneratorSpecs {
  bool reactive = false;     // decides each step from the current state
  bool plans_ahead = false;  // computes a path in setup
  bool can_fail = false;     // setup may report no_path
  bool needs_target = false; // the scenario must give world.target
  /// The reference depends on the leader's measured pose (a closed loop
  /// through the generator). The tuner then cannot take the reference as a
  /// constant of the gains and differentiates such a scenario numerically.
  /// Conservative default: true; a generator that ignores `leader` says false.
  bool uses_leader_pose = true;
  /// The generator reacts to moving obstacles and other teams' robots:
  /// observe() is called at every step where there are any. Else it plans
  /// on the world as it is at t = 0.
  bool observes_moving = false;
  /// Replanning period [s]; 0: never. Otherwise the simulator calls replan()
  /// between steps, once the time reaches k * replan_period (k = 1, 2, ...),
  /// with the world as it stands then.
  double replan_period = 0.0;
};

/// The world as it stands at a replan (what replan() plans on). Built by the
/// simulator between steps; it lives only for the call.
struct ReplanProblem {
  /// The team's obstacles at time t (moving ones where they are then, no
  /// motion) plus every robot of the other teams as a circle obstacle of its
  /// footprint at its true pose; the team's target.
  const World* world = nullptr;
  double t = 0.0;           // the time the replanned reference starts at [s]
  Pose leader;              // the leader's true pose at t
  double formation_radius = 0.0;  // as in PlanningProblem [m]
  std::uint64_t seed = 0;   // the scenario's seed (PlanningProblem::seed)
  int index = 1;            // k: the k-th replan of the run (1, 2, ...), for the seed of its sampling
};

/// A circle the generator keeps the reference outside of (the limit cycle's
/// cycle about one covering disc of an obstacle, radius r_v).
struct AvoidanceCircle {
  Vec2 center;               // [m]
  double radius = 0.0;       // the covering disc's own radius [m]
  double path_radius = 0.0;  // the radius of the circle the reference keeps to [m]
  int obstacle = -1;         // index into World::obstacles
};

struct SetupResult {
  bool ok = true;
  std::string message;        // why not, when !ok
  double planning_time = 0.0; // [s]
  /// Per obstacle of World::obstacles, the radius of the circle the generator
  /// keeps the reference outside of (the limit cycle's r_v) [m]; empty if the
  /// generator has no such notion. Used for figures and reports.
  std::vector<double> avoidance_radius;
  /// Every circle the generator really avoids (the limit cycle: one per
  /// covering disc), for figures; empty if it has no such notion.
  std::vector<AvoidanceCircle> avoidance_circles;
};

class ReferenceGenerator {
 public:
  virtual ~ReferenceGenerator() = default;
  virtual GeneratorSpecs specs() const = 0;
  virtual SetupResult setup(const PlanningProblem& problem) = 0;
  /// What it perceives of the moving obstacles and the other teams' robots
  /// at time t [s], before reference(t, ...) (generators that declare
  /// observes_moving; at most PlanningProblem::max_moving items). No
  /// allocation, no I/O, no exceptions.
  virtual void observe(double /*t*/, std::span<const MovingObstacle> /*moving*/) {}
  /// Reference at time t [s]; `leader` is the leader's pose at t.
  virtual Reference reference(double t, const Pose& leader) = 0;
  /// Moves internal state from t to t + dt, after every robot's command of the step.
  virtual void advance(double t, double dt) = 0;
  /// Leader hand-over (README "Leader hand-over"): the team's new leader, at
  /// `from`, takes over the reference at time t [s]. A generator that can
  /// moves its reference to `from` and goes on from there (the reference then
  /// starts at the new leader's pose: no jump for its tracking law) and
  /// returns true; false: the reference goes on as it was. Called inside the
  /// step: no allocation, no I/O, no exceptions.
  virtual bool hand_over(double /*t*/, const Pose& /*from*/) { return false; }
  /// Plans again on the world as it stands at problem.t (generators that
  /// declare a replan_period). Called between steps, never inside one: it
  /// may allocate and take its time. The reference from t on must continue
  /// the one before without a jump; a failed replan keeps the reference as it was.
  virtual void replan(const ReplanProblem& /*problem*/) {}
  virtual void clear() = 0;
  /// The text leader.csv (and the Python module) writes for `mode`: a
  /// generator may call its own states by its own names (a static string);
  /// by default the generic ones of to_string.
  virtual std::string_view mode_name(ReferenceMode mode) const { return to_string(mode); }
};

}  // namespace lcform
