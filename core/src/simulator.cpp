#include "lcform/core/simulator.hpp"

#include <algorithm>
#include <cmath>

#include "lcform/core/faults.hpp"

namespace lcform {

Simulator::Simulator(const Scenario& scenario, const StrategyRegistry& registry)
    : scenario_(scenario), dt_(scenario.simulation.dt) {
  max_steps_ = static_cast<std::int64_t>(std::llround(scenario_.simulation.duration / dt_));
  const std::size_t n = scenario_.robots.size();
  poses_.resize(n);
  previous_applied_.assign(n, Twist{});
  frame_.robots.resize(n);
  for (std::size_t i = 0; i < n; ++i) poses_[i] = scenario_.robots[i].initial_pose;

  reference_ = registry.references.find(scenario_.reference.type)->create(scenario_.reference.params);
  tracking_ = registry.trackers.find(scenario_.tracking.type)->create(scenario_.tracking.params);
  std::size_t max_leaders = 0;
  for (const FollowerConfig& f : scenario_.followers) {
    auto law = registry.formations.find(f.law.type)->create(f.law.params);
    law->setup(FollowerGeometry{scenario_.robots[static_cast<std::size_t>(f.robot)].head_offset});
    constraint_offset_.push_back(static_cast<int>(labels_.size()));
    for (int c = 0; c < law->num_constraints(); ++c) {
      const ConstraintInfo info = law->constraint(c);
      labels_.push_back({f.robot, f.leaders[static_cast<std::size_t>(info.leader_slot)], info.kind});
    }
    max_leaders = std::max(max_leaders, f.leaders.size());
    laws_.push_back(std::move(law));
  }
  leader_buffer_.resize(max_leaders);
  frame_.constraints.resize(labels_.size());
  // Faults in the loop: only when the scenario has any (else the step is unchanged, bit for bit).
  if (scenario_.faults.any()) faults_ = std::make_unique<FaultModel>(scenario_, registry);

  // r_r of seed eq. 15 for the whole formation: a disc about the leader's
  // centre covering every robot's footprint at the start.
  const Pose& p0 = poses_[0];
  double formation_radius = scenario_.robots[0].radius;
  for (std::size_t i = 1; i < n; ++i) {
    const double reach = std::hypot(poses_[i].x - p0.x, poses_[i].y - p0.y) + scenario_.robots[i].radius;
    formation_radius = std::max(formation_radius, reach);
  }
  PlanningProblem problem;
  problem.world = &scenario_.world;
  problem.leader_start = p0;
  problem.formation_radius = formation_radius;
  problem.dt = dt_;
  problem.seed = scenario_.seed;
  setup_ = reference_->setup(problem);
  if (!setup_.ok) status_ = reference_->specs().can_fail ? RunStatus::no_path : RunStatus::invalid;
}

Simulator::~Simulator() = default;

void Simulator::compute_controls() {
  const double t = time();
  frame_.step = step_;
  frame_.t = t;

  // Leader: reference, tracking law, limits.
  const RobotSpec& leader_spec = scenario_.robots[0];
  if (faults_) faults_->begin_step(step_, poses_);  // dropouts, and every robot's sensed pose
  const Pose& leader_seen = faults_ ? faults_->sensed(0) : poses_[0];
  const Reference ref = reference_->reference(t, leader_seen);
  const TrackingOutput tracked = tracking_->command(leader_seen, ref);
  {
    RobotFrame& rf = frame_.robots[0];
    const LimitedTwist_<double> limited =
        apply_limits(tracked.command, previous_applied_[0], dt_, leader_spec.limits, leader_spec.half_wheel_separation());
    rf.pose = poses_[0];
    rf.command = tracked.command;
    rf.applied = limited.applied;
    rf.limit_flags = limited.flags;
    rf.singular = false;
    rf.wheels = to_wheels(limited.applied, leader_spec.half_wheel_separation());
    rf.limited = limited.applied;
    rf.sensed = leader_seen;
    rf.fault_flags = 0;
    if (faults_) faults_->command_sent(0, limited.applied);
  }
  frame_.leader.reference = ref;
  frame_.leader.error = tracked.error;
  last_reference_ = ref;

  // Followers in graph order, each with its leaders' applied commands of this step.
  for (std::size_t k = 0; k < laws_.size(); ++k) {
    const FollowerConfig& f = scenario_.followers[k];
    const std::size_t j = static_cast<std::size_t>(f.robot);
    for (std::size_t s = 0; s < f.leaders.size(); ++s) {
      const std::size_t i = static_cast<std::size_t>(f.leaders[s]);
      leader_buffer_[s] = faults_ ? faults_->leader_state(j, i) : LeaderState{poses_[i], frame_.robots[i].applied};
    }
    const std::span<const LeaderState> leaders(leader_buffer_.data(), f.leaders.size());
    const std::span<ConstraintSample> samples(frame_.constraints.data() + constraint_offset_[k],
                                              static_cast<std::size_t>(laws_[k]->num_constraints()));
    const Pose& self_seen = faults_ ? faults_->sensed(j) : poses_[j];
    FormationOutput out = laws_[k]->command(self_seen, leaders, samples);
    if (faults_) out = faults_->follower_command(k, out);  // dropped: zero; lost a leader: the fallback law
    const RobotSpec& spec = scenario_.robots[j];
    const LimitedTwist_<double> limited =
        apply_limits(out.command, previous_applied_[j], dt_, spec.limits, spec.half_wheel_separation());
    RobotFrame& rf = frame_.robots[j];
    rf.pose = poses_[j];
    rf.command = out.command;
    rf.applied = limited.applied;
    rf.limit_flags = limited.flags;
    rf.singular = out.singular;
    rf.wheels = to_wheels(limited.applied, spec.half_wheel_separation());
    rf.limited = limited.applied;
    rf.sensed = self_seen;
    rf.fault_flags = 0;
    if (faults_) faults_->command_sent(j, limited.applied);
  }
  // Actuation faults: what the wheels do with each limited command (sets applied).
  if (faults_)
    for (std::size_t i = 0; i < frame_.robots.size(); ++i) faults_->actuate(i, frame_.robots[i]);
}

// Status precedence, from the first that applies:
// 1. a failed setup (no_path, invalid) was decided before the first step;
// 2. invalid: a robot's state or command became non-finite;
// 3. collision with stop_on_collision: the run ends at its first collision;
// 4. whatever ends the run (reached, stuck, timeout, completed) is kept in
//    end_without_collision(), and the status is collision if any robot
//    collided during the run (time_to_target is still reported).
void Simulator::conclude_step() {
  const double t = time();
  for (const RobotFrame& rf : frame_.robots) {
    const bool finite = std::isfinite(rf.pose.x) && std::isfinite(rf.pose.y) && std::isfinite(rf.pose.theta) &&
                        std::isfinite(rf.applied.v) && std::isfinite(rf.applied.omega);
    if (!finite && status_ == RunStatus::running) {
      status_ = RunStatus::invalid;
      end_reason_ = "a robot's pose or command became non-finite";
      return;  // nothing to measure
    }
  }
  if (probe_ != nullptr) {
    bool collided = probe_->measure(frame_);
    if (faults_) collided = faults_->remove_left_robots(frame_, collided);  // robots that left are not obstacles
    if (collided && !first_collision_time_) first_collision_time_ = t;
  }
  if (status_ != RunStatus::running) return;
  if (first_collision_time_ && scenario_.simulation.stop_on_collision) {
    status_ = RunStatus::collision;
    return;
  }

  RunStatus end = RunStatus::running;
  if (scenario_.world.target) {
    const Vec2 target = *scenario_.world.target;
    if (std::hypot(poses_[0].x - target.x, poses_[0].y - target.y) <= scenario_.world.arrival_radius) {
      end = RunStatus::reached;
      time_to_target_ = t;
    }
  }
  if (end == RunStatus::running) {
    if (last_reference_.mode == ReferenceMode::stuck) {
      end = RunStatus::stuck;
      end_reason_ = "the reference generator reports that it cannot make progress";
    } else if (stuck_without_progress(t)) {
      end = RunStatus::stuck;
      end_reason_ = "the leader made no progress towards the target within simulation.stuck_window";
    } else if (step_ >= max_steps_) {
      end = scenario_.world.target ? RunStatus::timeout : RunStatus::completed;
    }
  }
  if (end == RunStatus::running) return;
  end_without_collision_ = end;
  status_ = first_collision_time_ ? RunStatus::collision : end;
}

bool Simulator::stuck_without_progress(double t) {
  const SimulationConfig& sim = scenario_.simulation;
  if (!scenario_.world.target || !(sim.stuck_window > 0.0) || !(sim.stuck_progress > 0.0)) return false;
  const Vec2 target = *scenario_.world.target;
  const double d = std::hypot(poses_[0].x - target.x, poses_[0].y - target.y);
  if (d <= best_target_distance_ - sim.stuck_progress || !std::isfinite(best_target_distance_)) {
    best_target_distance_ = d;
    best_target_time_ = t;
    return false;
  }
  // Gains smaller than stuck_progress do not restart the window.
  return t - best_target_time_ >= sim.stuck_window;
}

void Simulator::integrate() {
  const Integrator method = scenario_.simulation.integrator;
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    poses_[i] = lcform::integrate(method, poses_[i], frame_.robots[i].applied, dt_);
    previous_applied_[i] = frame_.robots[i].limited;  // the drive limits act on what the robot sent
  }
  reference_->advance(time(), dt_);
  ++step_;
}

RunStatus Simulator::run(std::span<StepObserver* const> observers) {
  while (status_ == RunStatus::running) {
    compute_commands();
    for (StepObserver* o : observers) o->on_step(*this, frame_);
    if (status_ != RunStatus::running) break;
    integrate();
  }
  return status_;
}

}  // namespace lcform
