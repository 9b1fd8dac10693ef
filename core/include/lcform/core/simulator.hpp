// The fixed-step simulator with a two-phase step (as RVO2): in phase 1 every
// robot's command is computed from one snapshot of all states (the leader
// first, then followers in graph order, each limited right after its own law,
// each follower using its leaders' APPLIED commands of the same step); in
// phase 2 all robots integrate. Observers (recorder, metrics, the tuner's
// residuals) read the frame between the phases, outside the step. Neither
// phase allocates, throws or does I/O. An optional SafetyProbe (the FCL safety
// monitor of lcform_collision) measures clearances after phase 1 so that the
// simulator can end a run on a collision without core knowing FCL.
//
// The simulator is written once on the scalar T: BasicSimulator<double>
// (Simulator) is what `lcform run`, `compare` and the tuner's values use;
// BasicSimulator<Jet> is the same step on dual numbers, with the tuned
// options of the strategies seeded as Jets (ScalarSeeds), which gives the
// tuner the exact derivative of a run with respect to the gains through the
// laws, the faults, the limits and the integrator. Reference generators run
// on values (their reference enters the Jet run as a constant; see
// GeneratorSpecs::uses_leader_pose for when that is exact).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "lcform/core/divergence.hpp"
#include "lcform/core/drive.hpp"
#include "lcform/core/fault_model.hpp"
#include "lcform/core/motion.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/core/safety_filter.hpp"
#include "lcform/core/scalar.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/status.hpp"

namespace lcform {

/// One robot's safety figures at a frame, filled by the SafetyProbe (all
/// infinite / -1 / false when no probe is attached or nothing is near).
struct SafetySample {
  double obstacle_clearance = std::numeric_limits<double>::infinity();  // signed, footprint to nearest obstacle [m]
  int obstacle = -1;          // index into World::obstacles of the nearest one
  double robot_clearance = std::numeric_limits<double>::infinity();     // signed, footprint to nearest footprint [m]
  int robot = -1;             // index of the nearest other robot
  bool in_collision = false;  // touching at this frame, or on the way from the previous frame
  bool swept_only = false;    // the contact was seen only by the continuous check (tunnelling)
};

template <class T>
struct RobotFrame_ {
  Pose_<T> pose;              // at the frame's time
  Twist_<T> command;          // the law's output, before the safety filter and the limits
  Twist_<T> filtered;         // after the safety filter (= command without one, or where it did not act)
  Twist_<T> applied;          // what the robot does over [t, t + dt): the limited command, after actuation faults
  WheelSpeeds_<T> wheels;     // of the applied command
  Twist_<T> limited;          // after the drive limits: what the robot sent (= applied without actuation faults)
  Pose_<T> sensed;            // the robot's pose as the laws saw it (= pose without sensing faults)
  unsigned fault_flags = 0;   // FaultFlags (fault_model.hpp) of what a fault did this step
  unsigned limit_flags = 0;   // LimitFlags that changed the command
  bool singular = false;      // the formation law used damped least squares
  unsigned filter_flags = 0;  // FilterFlags (safety_filter.hpp) of what the safety filter did
  /// The filter's smallest safety margin to a neighbour this step [m]
  /// (+infinity without a filter or neighbours).
  double filter_margin = std::numeric_limits<double>::infinity();
  SafetySample safety;        // filled by the safety probe, if any
};
using RobotFrame = RobotFrame_<double>;

template <class T>
struct LeaderFrame_ {
  Reference reference;        // as the generator computed it (on values)
  TrackingError_<T> error;
};
using LeaderFrame = LeaderFrame_<double>;

/// A moving obstacle at a frame (docs/equations.md section 13).
struct ObstacleFrame {
  int obstacle = -1;           // index into World::obstacles
  MotionState state;           // the truth: its reference point, velocity and heading
  ObstacleObservation seen;    // what the sensors give the generators and filters
};

/// What one step computed at time t; sized once, refilled every step.
template <class T>
struct StepFrame_ {
  std::int64_t step = 0;
  double t = 0.0;
  std::vector<RobotFrame_<T>> robots;
  std::vector<LeaderFrame_<T>> leaders;  // per team, in team order
  std::vector<ConstraintSample_<T>> constraints;  // every follower's constraints, in follower order
  std::vector<ObstacleFrame> obstacles;  // every moving obstacle, in World order
  /// The first team's leader (a single-formation scenario's only one).
  const LeaderFrame_<T>& leader() const { return leaders.front(); }
};
using StepFrame = StepFrame_<double>;

/// Which robots and kind a StepFrame::constraints entry refers to.
struct ConstraintLabel {
  int follower = -1;  // robot index
  int leader = -1;    // robot index
  ConstraintKind kind = ConstraintKind::distance;
};

/// A robot that dropped out (a fault's availability).
struct DropoutEvent {
  int robot = -1;
  double time = 0.0;  // [s] of the first step it was out
  Availability mode = Availability::stopped;
};

/// A follower that a formation schedule's change gave a new law and leaders
/// (README "Formation schedules"): it keeps its new constraints from `time` on,
/// starting from the values it measured then.
struct GraphChangeEvent {
  int team = 0;
  int change = 0;       // index into the team's schedule
  int follower = -1;    // robot index
  int from = -1;        // the robot it followed just before (its law's first leader, or its fallback's)
  int to = -1;          // its new law's first leader
  double time = 0.0;    // [s] the step the change fired at
};

/// A follower that lost a leader and what it does since.
struct FallbackEvent {
  int follower = -1;    // robot index
  int lost = -1;        // the leader that dropped out (the first one, if several)
  int leader = -1;      // the robot it keeps (l, psi) to now
  double time = 0.0;    // [s]
  double l = 0.0;       // set-point [m]: the start geometry (leader's centre to follower's head)
  double psi = 0.0;     // set-point [rad], wrapped
};

/// A team's leader dropped out and the next robot took over its reference
/// (README "Leader hand-over").
struct HandoverEvent {
  int team = 0;
  int from = -1;          // the leader that dropped out (robot index)
  int to = -1;            // the new leader: the first robot of the team after it, in robot order, still there
  double time = 0.0;      // [s]
  bool reference_moved = false;  // the generator restarted its reference at the new leader's pose (hand_over)
  double jump = 0.0;      // [m] from the previous step's reference to the one after the hand-over (so it includes up to speed x dt of the reference's own motion)
};

/// Where a tuned option lives in a scenario: which strategy instance.
struct StrategySlot {
  enum class Kind { tracking, follower_law, fault, filter };
  Kind kind = Kind::tracking;
  /// tracking: the team's index; follower_law: the follower's robot index;
  /// fault: its position in Scenario::faults; filter: the robot's index.
  int index = 0;
  friend bool operator<(const StrategySlot& a, const StrategySlot& b) {
    return a.kind != b.kind ? a.kind < b.kind : a.index < b.index;
  }
};
/// The tuned options of every strategy instance of a Jet run.
using ScalarSeeds = std::map<StrategySlot, JetSeeds>;

/// Per-step compute time of the method (phases 1 and 2, without the probe
/// and the observers), accumulated by run(): sums, the slowest step, and a
/// histogram in quarter octaves from 1 ns for percentiles.
struct StepTiming {
  static constexpr int kBins = 128;
  double sum = 0.0;      // [s]
  double max = 0.0;      // [s]
  std::int64_t count = 0;
  std::int64_t bins[kBins] = {};
  void add(double seconds);
  /// The q-quantile (0 < q <= 1) to within a quarter octave (the bin's upper edge) [s]; 0 when empty.
  double quantile(double q) const;
  double mean() const { return count > 0 ? sum / static_cast<double>(count) : 0.0; }
};

/// The radius of a disc about team `team`'s leader's start centre that
/// covers every footprint of the team at the start [m] (the r_r of seed eq.
/// 15 for the formation).
double formation_radius(const Scenario& scenario, std::size_t team = 0);
/// The generator's planning problem of team `team` of a scenario (the one
/// place it is built); its `world` is left to the caller, whose copy of the
/// obstacles and the team's target must outlive the generator (team_world).
PlanningProblem planning_problem(const Scenario& scenario, std::size_t team = 0);
/// The world a team's generator plans in: the scenario's obstacles and the team's target.
World team_world(const Scenario& scenario, std::size_t team);

/// Why a strategy of `scenario` cannot run on Jets (empty if every strategy
/// on the derivative path is written on the scalar template and the
/// reference does not depend on the leader's pose).
std::string jet_blocker(const Scenario& scenario, const StrategyRegistry& registry);

template <class T>
class BasicSimulator;

/// Measures every robot's clearances at a frame (and the motion since the
/// previous frame) and says whether any robot is in collision. Called inside
/// the step, after phase 1: must not allocate, throw or do I/O.
class SafetyProbe {
 public:
  virtual ~SafetyProbe() = default;
  /// Fills frame.robots[i].safety for every robot; true if any is in collision.
  virtual bool measure(StepFrame& frame) = 0;
};

template <class T>
class BasicStepObserver {
 public:
  virtual ~BasicStepObserver() = default;
  /// Called after phase 1 of every step, and for the final frame.
  virtual void on_step(const BasicSimulator<T>& simulator, const StepFrame_<T>& frame) = 0;
};
using StepObserver = BasicStepObserver<double>;

template <class T>
class BasicSimulator {
 public:
  /// Builds the strategies named by the scenario and sets up the reference
  /// generator; a failed setup leaves status() at no_path or invalid. For
  /// T = Jet, `seeds` gives the tuned options of each strategy instance, and
  /// every strategy on the derivative path must be templated (jet_blocker;
  /// else std::invalid_argument).
  BasicSimulator(const Scenario& scenario, const StrategyRegistry& registry, const ScalarSeeds& seeds = {});
  ~BasicSimulator();
  BasicSimulator(const BasicSimulator&) = delete;
  BasicSimulator& operator=(const BasicSimulator&) = delete;

  /// Attaches a probe (not owned; nullptr detaches). Call before the run;
  /// the probe must outlive every later step. T = double only.
  void set_safety_probe(SafetyProbe* probe) { probe_ = probe; }
  const SafetyProbe* safety_probe() const { return probe_; }

  /// Phase 1 at the current time, then conclude_step(): the full first half of a step.
  void compute_commands() {
    compute_controls();
    conclude_step();
  }
  /// Phase 1 proper: every robot's command (what a method costs per step).
  void compute_controls();
  /// After phase 1: the safety probe measures the frame, then the simulator
  /// decides whether the run ends at this time (status precedence: see simulator.cpp).
  void conclude_step();
  /// Phase 2: integrate every robot over dt with its applied command.
  void integrate();
  /// Between two steps (after integrate()): the generators that declare a
  /// replan_period replan on the world as it stands now when the time has
  /// reached their next multiple of it. Not real-time (it may allocate and
  /// plan), so it is not part of the step's timing; a loop written by hand
  /// calls it after integrate() (step() and run() do). Nothing to do for
  /// every other generator.
  void between_steps() {
    if (any_replanning_) replan_due();
  }
  /// Both phases (for benchmarks and simple loops), then between_steps().
  void step() {
    compute_commands();
    if (status_ == RunStatus::running) {
      integrate();
      between_steps();
    }
  }
  /// Runs to the end, calling the observers after every phase 1 (and for the
  /// final frame). The one loop every caller uses: `lcform run`, compare, the tuner.
  RunStatus run(std::span<BasicStepObserver<T>* const> observers);
  /// A wall-clock limit for run(): the first step whose phase 1 ends at or
  /// after `deadline` is the last, with status timeout and the reason
  /// "wall-clock limit" (whatever happened before it). The check reads the
  /// clock run() reads anyway, so it costs a comparison a step; it is
  /// cooperative: the run's own thread stops between steps (a long set-up,
  /// e.g. a planner's, is not interrupted). Default: none.
  void set_deadline(std::chrono::steady_clock::time_point deadline) { deadline_ = deadline; }
  /// Whether the wall-clock limit ended the run.
  bool stopped_by_deadline() const { return stopped_by_deadline_; }
  /// A stop request for run(), for a caller that must end a long run early
  /// (Ctrl-C in the Python module): `poll()` is called on the run's thread
  /// between steps, at most once per `interval` of wall time (it reads the
  /// clock run() reads anyway); when it returns true that step is the last,
  /// as with the deadline, with the reason "stopped". Default: none.
  void set_stop_poll(std::function<bool()> poll, std::chrono::steady_clock::duration interval) {
    stop_poll_ = std::move(poll);
    stop_interval_ = interval;
  }

  /// The run's status: `reached` only when every team reached its target;
  /// else the worst team's status in the order of worse_status().
  RunStatus status() const { return status_; }
  double time() const { return static_cast<double>(step_) * dt_; }
  std::int64_t step_index() const { return step_; }
  std::int64_t max_steps() const { return max_steps_; }
  const StepFrame_<T>& frame() const { return frame_; }
  const Scenario& scenario() const { return scenario_; }
  const StrategyRegistry& registry() const { return registry_; }
  /// The set-up of team `team`'s reference generator.
  const SetupResult& setup_result(std::size_t team = 0) const { return teams_[team].setup; }
  /// What team `team`'s generator calls `mode` (ReferenceGenerator::mode_name): the text of leader.csv's `mode`.
  std::string_view mode_name(std::size_t team, ReferenceMode mode) const { return teams_[team].reference->mode_name(mode); }
  /// Every constraint a law of the run can hold: the followers' laws at the
  /// start (their constraints first, in follower order), then the laws a
  /// formation schedule's change brings in. frame().constraints has one
  /// sample per label; only the active ones are measured at a step.
  const std::vector<ConstraintLabel>& constraint_labels() const { return labels_; }
  /// Whether constraint `c` is held at this step: a law of the start until a
  /// change replaces it, a scheduled law from its change on (always true
  /// without graph changes). An inactive constraint's sample is zero.
  bool constraint_active(std::size_t c) const { return constraint_active_[c] != 0; }
  /// The number of constraints held from the start (the first labels).
  std::size_t start_constraints() const { return start_constraints_; }
  std::span<const Pose_<T>> poses() const { return poses_; }
  /// The per-step compute time of run() (empty for other loops, and when
  /// set_step_timing(false)).
  const StepTiming& timing() const { return timing_; }
  /// Whether run() times its steps (default on). The tuner turns it off: it
  /// reports no step times, and four clock reads a step are about 3 % of a
  /// tuning run (perf). A deadline or a stop poll reads the clock anyway.
  void set_step_timing(bool on) { time_steps_ = on; }
  /// When the last team's leader first came within its arrival radius [s],
  /// once every team's has (a single team: its leader's arrival), also when
  /// a collision earlier in the run makes the status `collision`.
  std::optional<double> time_to_target() const;
  std::optional<double> first_collision_time() const { return first_collision_time_; }
  /// What would have ended the run without its collisions (the worst of the
  /// teams' reached, timeout, stuck, completed), or running if a collision
  /// itself stopped the run.
  RunStatus end_without_collision() const;
  /// Why the run is stuck or invalid (the worst team's reason), when that was
  /// decided during the run (a static string; empty otherwise; setup
  /// failures: setup_result().message).
  const char* end_reason() const;

  // Teams (TeamConfig; a single-formation scenario has one).
  std::size_t num_teams() const { return teams_.size(); }
  /// The team of robot `robot`.
  int team_of(std::size_t robot) const { return team_of_[robot]; }
  /// How team `team` ended (running while it goes on): as status() for a
  /// single team, with `collision` where one of its robots collided.
  RunStatus team_status(std::size_t team) const { return teams_[team].status; }
  std::optional<double> team_time_to_target(std::size_t team) const { return teams_[team].time_to_target; }
  RunStatus team_end_without_collision(std::size_t team) const { return teams_[team].end; }
  const char* team_end_reason(std::size_t team) const { return teams_[team].end_reason; }
  /// When a robot of team `team` first collided [s].
  std::optional<double> team_collision_time(std::size_t team) const { return teams_[team].first_collision; }

  // Safety filters (none by default).
  bool has_filters() const { return any_filter_; }
  bool has_filter(std::size_t robot) const { return filters_[robot] != nullptr; }
  // Moving obstacles: their indices in World::obstacles (frame().obstacles holds their states).
  const std::vector<int>& moving_obstacles() const { return moving_; }
  /// What left the physical envelope when the run ended as diverged (robot -1: nothing; divergence.hpp).
  const Divergence& divergence() const { return divergence_; }
  const DivergenceEnvelope& envelope() const { return envelope_; }

  // Faults in the loop.
  bool has_faults() const { return !faults_.empty(); }
  /// Whether robot i has dropped out (stopped or left).
  bool dropped(std::size_t robot) const { return availability_[robot] != Availability::active; }
  bool left(std::size_t robot) const { return availability_[robot] == Availability::left; }
  const std::vector<DropoutEvent>& dropout_events() const { return dropout_events_; }
  const std::vector<FallbackEvent>& fallback_events() const { return fallback_events_; }
  /// The follower's current fallback (index into fallback_events()), -1 if none.
  int active_fallback(std::size_t robot) const { return active_fallback_[robot]; }
  /// The fallback law's samples (l, psi, ...) of robot `robot` this step (its row: make_fallback_laws).
  const ConstraintSample_<T>* fallback_samples(std::size_t robot) const {
    return fallback_samples_.data() + fallback_samples_.size() / availability_.size() * robot;
  }
  /// The upper bound on fallback events of a run (for observers that size their storage).
  std::size_t max_fallback_events() const { return fallback_events_.capacity(); }

  /// Every leader hand-over, in time order.
  const std::vector<HandoverEvent>& handover_events() const { return handover_events_; }
  /// The robot that leads team `team` now (its first robot until a hand-over).
  int team_leader(std::size_t team) const { return teams_[team].leader; }

  // Formation schedules (TeamConfig::schedule; none: the step is the unscheduled one, bit for bit).
  /// Every change that fired, in the order it fired.
  const std::vector<FormationChangeEvent>& formation_changes() const { return change_events_; }
  /// Every follower a change gave a new law and leaders, in the order the changes fired.
  const std::vector<GraphChangeEvent>& graph_changes() const { return graph_events_; }
  /// Whether team `team`'s set-points are moving (a transition is under way).
  bool in_transition(std::size_t team) const { return !schedule_.empty() && schedule_[team].moving; }

 private:
  /// One team's run: its leader's generator and tracking law, its world
  /// (the obstacles and its target), what it perceives and how it ended.
  struct Team {
    int leader = 0;
    World world;
    std::unique_ptr<ReferenceGenerator> reference;
    bool observes = false;                  // the generator observes moving things, and there are any
    std::unique_ptr<TrackingController_<T>> tracking;
    SetupResult setup;
    std::vector<MovingObstacle> perceived;  // reserved: every moving obstacle and every other team's robot
    Reference last_reference;
    RunStatus status = RunStatus::running;  // final status once the run ended (collision counted)
    RunStatus end = RunStatus::running;     // what ended the team (without collisions)
    bool ended = false;
    const char* end_reason = "";
    std::optional<double> time_to_target;
    std::optional<double> first_collision;
    // Stuck check: the leader's best distance to the target [m] and when it last improved [s].
    double best_target_distance = std::numeric_limits<double>::infinity();
    double best_target_time = 0.0;
    // Replanning (GeneratorSpecs::replan_period; 0: never): the period [s] and how many replans so far.
    double replan_period = 0.0;
    int replans = 0;
  };

  /// A team's progress through its schedule.
  struct ScheduleState {
    std::size_t next = 0;        // the change watched (or moving) now
    bool moving = false;         // its transition is under way
    double t0 = 0.0;             // [s] when it fired
    double duration = 0.0;       // [s] of its transition
    ReferenceMode last_mode = ReferenceMode::to_target;  // the reference's mode at the step before
    int last_obstacle = -1;
    double start_width = 0.0;    // [m] the formation's width at the first step (on: clear)
    bool blocked = false;        // on: clear: the span was not clear at a step since the change is watched
  };
  void update_schedule(std::size_t team, double t);
  void change_graph(std::size_t team, std::size_t change, double t);
  bool change_fires(std::size_t team, const FormationChange& change, double t);
  double formation_width(std::size_t team) const;
  void make_schedule();

  bool stuck_without_progress(Team& team, double t);
  void conclude_team(Team& team, double t);
  void finish_run();
  void begin_faults();
  void update_availability(double t);
  void update_fallbacks(double t);
  void hand_over_leaders(double t);
  void update_obstacles(double t);
  void replan_due();
  void perceive(std::size_t team);
  LeaderState_<T> leader_state(std::size_t follower, std::size_t leader);
  FormationOutput_<T> follower_command(std::size_t j, const FormationOutput_<T>& own);
  Twist_<T> filter_command(std::size_t robot, const Twist_<T>& command, RobotFrame_<T>& rf);
  std::size_t gather_neighbours(std::size_t robot, const SafetyFilter_<T>& filter);
  void command_leader(std::size_t team, double t, bool faulty);
  void finish_command(std::size_t robot, const Twist_<T>& command, bool singular, bool faulty, const Pose_<T>& seen);
  void actuate(std::size_t robot, RobotFrame_<T>& rf);
  bool remove_left_robots(bool any_collision);
  void make_fallback_laws(const ScalarSeeds& seeds);
  void make_filters(const ScalarSeeds& seeds);
  const Pose_<T>& seen_pose(std::size_t robot) const { return faults_.empty() ? poses_[robot] : sensed_[robot]; }

  Scenario scenario_;
  const StrategyRegistry& registry_;
  double dt_ = 0.01;
  std::int64_t step_ = 0;
  std::int64_t max_steps_ = 0;
  RunStatus status_ = RunStatus::running;
  SafetyProbe* probe_ = nullptr;
  DivergenceEnvelope envelope_;
  Divergence divergence_;
  std::optional<double> first_collision_time_;
  StepTiming timing_;
  bool time_steps_ = true;
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
  bool stopped_by_deadline_ = false;
  std::function<bool()> stop_poll_;
  std::chrono::steady_clock::duration stop_interval_{};
  std::chrono::steady_clock::time_point next_stop_poll_{};
  bool any_replanning_ = false;  // some team's generator declares a replan_period

  std::vector<Team> teams_;
  std::vector<int> team_of_;                                    // per robot
  // Formation laws: one per follower (every team) in robot order, then those
  // of the schedules' new graphs (made at set-up: a change allocates nothing).
  std::vector<std::unique_ptr<FormationController_<T>>> laws_;
  std::vector<const FollowerConfig*> followers_;                // the same order: each law's entry
  std::vector<FormationSpecs> law_specs_;                       // the same order: what each law reads
  std::vector<int> constraint_offset_;                          // the same order: into frame_.constraints
  std::size_t num_followers_ = 0;                               // laws of the start: the first ones
  std::vector<std::size_t> active_law_;                         // per follower (robot order): the law it runs now
  std::vector<int> law_of_robot_;                               // per robot: index into laws_ of its law now, -1 for a leader
  std::vector<int> follower_of_robot_;                          // per robot: its index among the followers, -1 for a leader
  std::vector<char> constraint_active_;                         // per constraint label: held at this step
  std::size_t start_constraints_ = 0;                           // the labels of the start's laws: the first ones

  std::vector<Pose_<T>> poses_;
  std::vector<Twist_<T>> previous_applied_;
  std::vector<LeaderState_<T>> leader_buffer_;
  std::vector<ConstraintLabel> labels_;
  StepFrame_<T> frame_;

  // Moving obstacles (empty without any: the step is then the static one, bit for bit).
  std::vector<int> moving_;                   // indices into World::obstacles
  std::vector<Vec2> moving_origin_;           // per moving obstacle: its reference point where declared [m]
  std::vector<Vec2> moving_start_;            // per moving obstacle: its motion's position at t = 0 [m]
  std::vector<ObstacleObservation> moving_seen_;  // per moving obstacle, this step, as sensed
  std::vector<int> moving_index_;             // per obstacle (all): its index in moving_, -1 if static
  std::vector<Vec2> obstacle_offset_;         // per obstacle (all): sensed displacement this step [m]
  std::vector<Circle> obstacle_circle_;       // per obstacle (all): bounding circle where declared

  // Safety filters (none by default: the step is then the unfiltered one, bit for bit).
  bool any_filter_ = false;
  std::vector<std::unique_ptr<SafetyFilter_<T>>> filters_;  // per robot, nullptr: none
  std::vector<FilterNeighbour_<T>> neighbours_;             // scratch, sized for the largest max_neighbours
  std::vector<double> neighbour_distance_;                  // their surface distances [m]

  // Faults (empty without `faults:`: the step is then the fault-free one, bit for bit).
  std::vector<std::unique_ptr<FaultModel_<T>>> faults_;
  std::vector<Pose_<T>> sensed_;            // per robot, this step
  std::vector<Pose_<T>> last_frame_, previous_frame_;
  std::vector<std::int64_t> last_frame_step_, previous_frame_step_;
  std::vector<Twist_<T>> sent_;             // per robot, the limited command of this step
  std::vector<unsigned> fault_flags_;       // per robot, this step
  std::vector<Availability> availability_;  // per robot
  std::vector<DropoutEvent> dropout_events_;
  bool any_left_ = false;
  // Fallback laws (the registry's dropout_fallback), per (follower, earlier robot).
  std::vector<FallbackEvent> fallback_events_;
  std::vector<int> active_fallback_;                                  // per robot
  std::vector<std::unique_ptr<FormationController_<T>>> fallback_law_;  // [follower * n + leader]
  std::vector<ConstraintSample_<T>> fallback_samples_;                // a row per robot (make_fallback_laws)
  std::vector<double> fallback_l_, fallback_psi_;                     // set-points per (follower, leader)

  // Leader hand-overs (with dropouts only).
  std::vector<HandoverEvent> handover_events_;          // reserved: one per robot
  std::vector<char> leads_;                             // per robot: a former follower that leads its team now

  // Formation schedules (empty without any).
  std::vector<ScheduleState> schedule_;                 // per team
  std::vector<double> setpoint_;                        // per constraint label: its set-point now [m | rad]
  std::vector<double> transition_from_;                 // per constraint label: where its transition started
  std::vector<FormationChangeEvent> change_events_;     // reserved: every change of every team
  std::vector<std::vector<int>> change_laws_;           // per team and change: its new graph's first law in laws_, -1: none
  std::vector<GraphChangeEvent> graph_events_;          // reserved: every entry of every change's new graph
};

/// The worse of two final statuses, in the order (worst first) invalid,
/// no_path, collision, stuck, timeout, completed, reached (running last).
RunStatus worse_status(RunStatus a, RunStatus b);

using Simulator = BasicSimulator<double>;

extern template class BasicSimulator<double>;
extern template class BasicSimulator<Jet>;

}  // namespace lcform
