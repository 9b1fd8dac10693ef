// The two-phase step, written once on the scalar T (simulator.hpp), and the
// faults' stages around it (fault_model.hpp), instantiated for double and Jet.
#include "lcform/core/simulator.hpp"

#include "lcform/core/fixed_buffer.hpp"
#include "lcform/core/moving_world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace lcform {

// ---------------------------------------------------------------------------
// Set-up shared by every caller.

double formation_radius(const Scenario& scenario, std::size_t team) {
  const TeamConfig& t = scenario.teams[team];
  const Pose& p0 = scenario.robots[static_cast<std::size_t>(t.leader())].initial_pose;
  double radius = scenario.robots[static_cast<std::size_t>(t.leader())].radius;
  for (int i = t.first_robot + 1; i < t.first_robot + t.num_robots; ++i) {
    const RobotSpec& r = scenario.robots[static_cast<std::size_t>(i)];
    radius = std::max(radius, std::hypot(r.initial_pose.x - p0.x, r.initial_pose.y - p0.y) + r.radius);
  }
  return radius;
}

PlanningProblem planning_problem(const Scenario& scenario, std::size_t team) {
  PlanningProblem problem;
  problem.leader_start = scenario.robots[static_cast<std::size_t>(scenario.teams[team].leader())].initial_pose;
  problem.formation_radius = formation_radius(scenario, team);
  problem.dt = scenario.simulation.dt;
  problem.seed = scenario.seed;
  std::size_t moving = 0;
  for (const Obstacle& o : scenario.world.obstacles) moving += o.motion ? 1 : 0;
  problem.max_moving = moving + scenario.robots.size() - static_cast<std::size_t>(scenario.teams[team].num_robots);
  return problem;  // world: the caller's copy of team_world (it must outlive the generator)
}

World team_world(const Scenario& scenario, std::size_t team) {
  World world = scenario.world;
  world.target = scenario.teams[team].target;
  world.arrival_radius = scenario.teams[team].arrival_radius;
  return world;
}

RunStatus worse_status(RunStatus a, RunStatus b) {
  // Rank: larger is worse.
  auto rank = [](RunStatus s) {
    switch (s) {
      case RunStatus::running: return 0;
      case RunStatus::reached: return 1;
      case RunStatus::completed: return 2;
      case RunStatus::timeout: return 3;
      case RunStatus::stuck: return 4;
      case RunStatus::collision: return 5;
      case RunStatus::no_path: return 6;
      case RunStatus::invalid: return 7;
    }
    return 7;
  };
  return rank(b) > rank(a) ? b : a;
}

namespace {

bool any_dropouts(const Scenario& scenario, const StrategyRegistry& registry) {
  for (const StrategyConfig& f : scenario.faults) {
    const auto* entry = registry.faults.find(f.type);
    if (entry != nullptr && entry->create(f.params)->has_dropouts()) return true;
  }
  return false;
}

}  // namespace

std::string jet_blocker(const Scenario& scenario, const StrategyRegistry& registry) {
  for (const TeamConfig& team : scenario.teams) {
    const std::string of_team = scenario.teams.size() > 1 ? " of team '" + team.name + "'" : "";
    const auto* reference = registry.references.find(team.reference.type);
    if (reference == nullptr) return "no reference generator '" + team.reference.type + "'";
    const GeneratorSpecs specs = reference->create(team.reference.params)->specs();
    if (specs.uses_leader_pose)
      return "reference generator '" + team.reference.type + "'" + of_team +
             " uses the leader's measured pose (its reference depends on the gains)";
    if (specs.observes_moving && scenario.teams.size() > 1)
      return "reference generator '" + team.reference.type + "'" + of_team +
             " reacts to the other teams' robots (its reference depends on the gains)";
    if (specs.replan_period > 0.0 && scenario.teams.size() > 1)
      return "reference generator '" + team.reference.type + "'" + of_team +
             " replans round the other teams' robots (its reference depends on the gains)";
    if (!team.schedule.empty())
      return "the formation_schedule" + of_team +
             " moves set-points from the file's values (a tuned set-point's derivative would not flow through it)";
    const auto* tracker = registry.trackers.find(team.tracking.type);
    if (tracker == nullptr || !tracker->templated())
      return "tracking controller '" + team.tracking.type + "'" + of_team + " is not written on the scalar template";
    for (const FollowerConfig& f : team.followers) {
      const auto* law = registry.formations.find(f.law.type);
      if (law == nullptr || !law->templated())
        return "formation law '" + f.law.type + "' of robot '" +
               scenario.robots[static_cast<std::size_t>(f.robot)].name + "' is not written on the scalar template";
    }
  }
  for (const RobotSpec& r : scenario.robots) {
    if (r.safety_filter.type.empty()) continue;
    const auto* filter = registry.filters.find(r.safety_filter.type);
    if (filter == nullptr || !filter->templated())
      return "safety filter '" + r.safety_filter.type + "' of robot '" + r.name + "' is not written on the scalar template";
  }
  for (const StrategyConfig& f : scenario.faults) {
    const auto* fault = registry.faults.find(f.type);
    if (fault == nullptr || !fault->templated()) return "fault '" + f.type + "' is not written on the scalar template";
  }
  if (!registry.dropout_fallback.empty() && any_dropouts(scenario, registry)) {
    const auto* fallback = registry.formations.find(registry.dropout_fallback);
    if (fallback == nullptr || !fallback->templated())
      return "the dropout fallback law '" + registry.dropout_fallback + "' is not written on the scalar template";
  }
  return {};
}

void StepTiming::add(double seconds) {
  sum += seconds;
  max = std::max(max, seconds);
  ++count;
  // Quarter octaves from 1 ns: bin b holds (2^((b-1)/4), 2^(b/4)] ns.
  const double ns = seconds * 1e9;
  int b = ns <= 1.0 ? 0 : static_cast<int>(std::ceil(4.0 * std::log2(ns)));
  ++bins[std::clamp(b, 0, kBins - 1)];
}

double StepTiming::quantile(double q) const {
  if (count == 0) return 0.0;
  const auto rank = static_cast<std::int64_t>(std::ceil(q * static_cast<double>(count)));
  std::int64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins[b];
    if (seen >= rank) return std::min(max, std::exp2(b / 4.0) * 1e-9);
  }
  return max;
}

// ---------------------------------------------------------------------------
// The simulator.

namespace {

/// Strategy instances on T: the double entry's create, or its Jet create with the slot's seeds.
template <class T, class Entry>
auto create_on(const Entry& entry, const ParamValues& values, const ScalarSeeds& seeds, StrategySlot slot) {
  if constexpr (std::is_same_v<T, double>) {
    return entry.create(values);
  } else {
    if (!entry.create_jet) throw std::invalid_argument("'" + entry.name + "' is not written on the scalar template");
    const auto it = seeds.find(slot);
    return entry.create_jet(values, it == seeds.end() ? JetSeeds{} : it->second);
  }
}

template <class T>
Pose value_pose(const Pose_<T>& p) {
  return Pose{value_of(p.x), value_of(p.y), value_of(p.theta)};
}

/// The first parameter of `params` with `role`, skipping `skip` of them.
const ParamInfo* with_role(const std::vector<ParamInfo>& params, unsigned role, int skip = 0) {
  for (const ParamInfo& p : params)
    if ((p.roles & role) != 0 && skip-- == 0) return &p;
  return nullptr;
}

/// A value measured in SI units [m, rad] in the file unit of `p`.
double in_file_units(const ParamInfo& p, double si) { return p.unit == "deg" ? rad_to_deg(si) : si; }

}  // namespace

template <class T>
BasicSimulator<T>::BasicSimulator(const Scenario& scenario, const StrategyRegistry& registry, const ScalarSeeds& seeds)
    : scenario_(scenario), registry_(registry), dt_(scenario.simulation.dt), envelope_(divergence_envelope(scenario)) {
  max_steps_ = static_cast<std::int64_t>(std::llround(scenario_.simulation.duration / dt_));
  const std::size_t n = scenario_.robots.size();
  poses_.resize(n);
  previous_applied_.assign(n, Twist_<T>{});
  frame_.robots.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Pose& p = scenario_.robots[i].initial_pose;
    poses_[i] = Pose_<T>{T(p.x), T(p.y), T(p.theta)};
  }
  team_of_.assign(n, 0);

  // Moving obstacles, in World order.
  obstacle_offset_.assign(scenario_.world.obstacles.size(), Vec2{});
  moving_index_.assign(scenario_.world.obstacles.size(), -1);
  std::vector<ObstacleObservation> moving_at_start;
  for (std::size_t o = 0; o < scenario_.world.obstacles.size(); ++o) {
    const Obstacle& obstacle = scenario_.world.obstacles[o];
    obstacle_circle_.push_back(bounding_circle(obstacle));
    if (!obstacle.motion) continue;
    moving_index_[o] = static_cast<int>(moving_.size());
    moving_.push_back(static_cast<int>(o));
    moving_origin_.push_back(obstacle_reference_point(obstacle));
    const MotionState start = motion_state(*obstacle.motion, moving_origin_.back(), 0.0);
    moving_start_.push_back(start.position);
    moving_at_start.push_back(ObstacleObservation{moving_origin_.back(), start.velocity});
  }
  moving_seen_ = moving_at_start;
  frame_.obstacles.resize(moving_.size());
  for (std::size_t m = 0; m < moving_.size(); ++m) frame_.obstacles[m].obstacle = moving_[m];

  // Teams: each leader's generator and tracking law; the followers of every team in robot order.
  std::size_t max_leaders = 1;
  teams_.resize(scenario_.teams.size());
  frame_.leaders.resize(scenario_.teams.size());
  for (std::size_t k = 0; k < scenario_.teams.size(); ++k) {
    const TeamConfig& tc = scenario_.teams[k];
    Team& team = teams_[k];
    team.leader = tc.leader();
    for (int i = tc.first_robot; i < tc.first_robot + tc.num_robots; ++i) team_of_[static_cast<std::size_t>(i)] = static_cast<int>(k);
    team.world = team_world(scenario_, k);
    team.reference = registry.references.find(tc.reference.type)->create(tc.reference.params);
    team.tracking = create_on<T>(*registry.trackers.find(tc.tracking.type), tc.tracking.params, seeds,
                                 StrategySlot{StrategySlot::Kind::tracking, static_cast<int>(k)});
  }
  for (std::size_t i = 0; i < n; ++i) {
    const FollowerConfig* f = scenario_.follower_of(static_cast<int>(i));
    if (f == nullptr) continue;
    auto law = create_on<T>(*registry.formations.find(f->law.type), f->law.params, seeds,
                            StrategySlot{StrategySlot::Kind::follower_law, f->robot});
    law->setup(FollowerGeometry{scenario_.robots[i].head_offset});
    constraint_offset_.push_back(static_cast<int>(labels_.size()));
    for (int c = 0; c < law->num_constraints(); ++c) {
      const ConstraintInfo info = law->constraint(c);
      labels_.push_back({f->robot, f->leaders[static_cast<std::size_t>(info.leader_slot)], info.kind});
    }
    max_leaders = std::max(max_leaders, f->leaders.size());
    law_specs_.push_back(law->specs());
    laws_.push_back(std::move(law));
    followers_.push_back(f);
  }
  num_followers_ = laws_.size();
  start_constraints_ = labels_.size();
  law_of_robot_.assign(n, -1);
  follower_of_robot_.assign(n, -1);
  for (std::size_t k = 0; k < num_followers_; ++k) {
    active_law_.push_back(k);
    law_of_robot_[static_cast<std::size_t>(followers_[k]->robot)] = static_cast<int>(k);
    follower_of_robot_[static_cast<std::size_t>(followers_[k]->robot)] = static_cast<int>(k);
  }
  // The laws of the schedules' new graphs, made now so that a change only
  // switches between laws (no allocation in the step). They carry no
  // derivative seeds: the tuner runs a scheduled scenario on values (jet_blocker).
  std::size_t graph_entries = 0;
  change_laws_.resize(scenario_.teams.size());
  for (std::size_t k = 0; k < scenario_.teams.size(); ++k) {
    for (const FormationChange& change : scenario_.teams[k].schedule) {
      change_laws_[k].push_back(change.followers.empty() ? -1 : static_cast<int>(laws_.size()));
      for (const FollowerConfig& f : change.followers) {
        auto law = create_on<T>(*registry.formations.find(f.law.type), f.law.params, ScalarSeeds{},
                                StrategySlot{StrategySlot::Kind::follower_law, f.robot});
        law->setup(FollowerGeometry{scenario_.robots[static_cast<std::size_t>(f.robot)].head_offset});
        constraint_offset_.push_back(static_cast<int>(labels_.size()));
        for (int c = 0; c < law->num_constraints(); ++c) {
          const ConstraintInfo info = law->constraint(c);
          labels_.push_back({f.robot, f.leaders[static_cast<std::size_t>(info.leader_slot)], info.kind});
        }
        max_leaders = std::max(max_leaders, f.leaders.size());
        law_specs_.push_back(law->specs());
        laws_.push_back(std::move(law));
        followers_.push_back(&f);
        ++graph_entries;
      }
    }
  }
  graph_events_.reserve(graph_entries);
  constraint_active_.assign(labels_.size(), 0);
  std::fill(constraint_active_.begin(), constraint_active_.begin() + static_cast<std::ptrdiff_t>(start_constraints_), 1);
  leader_buffer_.resize(max_leaders + 1);  // + the team leader, for laws that read it (FormationSpecs)
  frame_.constraints.resize(labels_.size());
  make_schedule();  // formation schedules, if any team has one

  // Faults in the loop, in the file's order.
  availability_.assign(n, Availability::active);
  active_fallback_.assign(n, -1);
  if (!scenario_.faults.empty()) {
    std::vector<std::string> names;
    for (const RobotSpec& r : scenario_.robots) names.push_back(r.name);
    FaultContext context;
    context.seed = scenario_.seed;
    context.dt = dt_;
    context.robots = scenario_.robots;
    context.robot_names = names;
    context.moving_obstacles = moving_at_start;
    bool dropouts = false;
    for (std::size_t i = 0; i < scenario_.faults.size(); ++i) {
      const StrategyConfig& f = scenario_.faults[i];
      auto fault = create_on<T>(*registry.faults.find(f.type), f.params, seeds,
                                StrategySlot{StrategySlot::Kind::fault, static_cast<int>(i)});
      fault->setup(context);
      dropouts = dropouts || fault->has_dropouts();
      faults_.push_back(std::move(fault));
    }
    sensed_.resize(n);
    for (std::size_t i = 0; i < n; ++i) sensed_[i] = poses_[i];
    last_frame_ = sensed_;
    previous_frame_ = sensed_;
    last_frame_step_.assign(n, -1);
    previous_frame_step_.assign(n, -1);
    sent_.assign(n, Twist_<T>{});
    fault_flags_.assign(n, 0u);
    dropout_events_.reserve(n);
    handover_events_.reserve(n);
    leads_.assign(n, 0);
    // Each dropout can make each follower fall back once, and so can each new law a change gives it.
    fallback_events_.reserve(n * (n + 1) + graph_entries);
    if (dropouts) make_fallback_laws(seeds);
  }
  make_filters(seeds);

  // The generators' set-up, each on its team's world; the worst failure stops the run before it starts.
  const bool anything_moves = !moving_.empty() || teams_.size() > 1;
  for (std::size_t k = 0; k < teams_.size(); ++k) {
    Team& team = teams_[k];
    PlanningProblem problem = planning_problem(scenario_, k);
    problem.world = &team.world;
    team.setup = team.reference->setup(problem);
    const GeneratorSpecs specs = team.reference->specs();
    team.observes = specs.observes_moving && anything_moves;
    team.replan_period = specs.replan_period;
    any_replanning_ = any_replanning_ || specs.replan_period > 0.0;
    if (team.observes) team.perceived.reserve(problem.max_moving);
    if (!team.setup.ok) {
      team.status = team.end = specs.can_fail ? RunStatus::no_path : RunStatus::invalid;
      team.ended = true;
      status_ = worse_status(status_, team.status);
    }
  }
  if (status_ != RunStatus::running)
    for (Team& team : teams_)
      if (!team.ended) team.end_reason = "the run did not start: another team's generator failed its set-up";
}

template <class T>
BasicSimulator<T>::~BasicSimulator() = default;

// Safety filters: one per robot that names one, set up on the robot's body and limits.
template <class T>
void BasicSimulator<T>::make_filters(const ScalarSeeds& seeds) {
  const std::size_t n = scenario_.robots.size();
  filters_.resize(n);
  std::size_t most = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const RobotSpec& spec = scenario_.robots[i];
    if (spec.safety_filter.type.empty()) continue;
    auto filter = create_on<T>(*registry_.filters.find(spec.safety_filter.type), spec.safety_filter.params, seeds,
                               StrategySlot{StrategySlot::Kind::filter, static_cast<int>(i)});
    filter->setup(SafetyFilterSetup{spec.radius, spec.head_offset, spec.half_wheel_separation(), spec.limits, dt_});
    most = std::max(most, static_cast<std::size_t>(std::max(filter->max_neighbours(), 1)));
    filters_[i] = std::move(filter);
    any_filter_ = true;
  }
  neighbours_.assign(most, FilterNeighbour_<T>{});
  neighbour_distance_.assign(most, 0.0);
}

template <class T>
void BasicSimulator<T>::make_fallback_laws(const ScalarSeeds& seeds) {
  const auto* fb = registry_.formations.find(registry_.dropout_fallback);
  if (fb == nullptr) return;  // without a fallback law a follower that loses a leader stops
  const std::size_t n = scenario_.robots.size();
  fallback_law_.resize(n * n);
  fallback_l_.assign(n * n, 0.0);
  fallback_psi_.assign(n * n, 0.0);
  const ParamInfo* fb_l = with_role(fb->params, kRoleDistanceSetpoint);
  const ParamInfo* fb_psi = with_role(fb->params, kRoleBearingSetpoint);
  const ParamInfo* fb_kl = with_role(fb->params, kRoleDistanceGain);
  const ParamInfo* fb_kpsi = with_role(fb->params, kRoleBearingGain);
  // Per follower, with the gains of its law at the start (a change's new law keeps these fallbacks).
  std::size_t most_samples = 0;
  for (std::size_t k = 0; k < num_followers_; ++k) {
    const FollowerConfig& f = *followers_[k];
    const std::size_t j = static_cast<std::size_t>(f.robot);
    const RobotSpec& spec = scenario_.robots[j];
    const auto* own = registry_.formations.find(f.law.type);
    // The follower's gains: its first distance gain; its first bearing gain, else its second distance gain.
    const ParamInfo* own_kl = with_role(own->params, kRoleDistanceGain);
    const ParamInfo* own_kpsi = with_role(own->params, kRoleBearingGain);
    if (own_kpsi == nullptr) own_kpsi = with_role(own->params, kRoleDistanceGain, 1);
    ParamValues values = default_values(fb->params);
    JetSeeds fb_seeds;
    const auto own_seeds = seeds.find(StrategySlot{StrategySlot::Kind::follower_law, f.robot});
    auto take_gain = [&](const ParamInfo* from, const ParamInfo* to) {
      if (from == nullptr || to == nullptr) return;
      values[to->name] = f.law.params.at(from->name);
      if (own_seeds == seeds.end()) return;
      for (const JetSeed& s : own_seeds->second)
        if (s.name == from->name) fb_seeds.push_back({to->name, s.value});
    };
    take_gain(own_kl, fb_kl);
    take_gain(own_kpsi, fb_kpsi);
    // Every robot of its team before it.
    for (auto x = static_cast<std::size_t>(scenario_.teams[static_cast<std::size_t>(team_of_[j])].first_robot); x < j; ++x) {
      auto probe = fb->create(values);
      probe->setup(FollowerGeometry{spec.head_offset});
      std::vector<ConstraintSample> samples(static_cast<std::size_t>(probe->num_constraints()));
      const LeaderState leader{scenario_.robots[x].initial_pose, Twist{}};
      probe->command(spec.initial_pose, std::span<const LeaderState>(&leader, 1), samples);
      double l = 0.0, psi = 0.0;
      for (int c = 0; c < probe->num_constraints(); ++c)
        (probe->constraint(c).kind == ConstraintKind::distance ? l : psi) = samples[static_cast<std::size_t>(c)].value;
      l = std::max(l, 1e-6);
      ParamValues at = values;
      if (fb_l != nullptr) at[fb_l->name] = in_file_units(*fb_l, l);
      if (fb_psi != nullptr) at[fb_psi->name] = in_file_units(*fb_psi, psi);
      std::unique_ptr<FormationController_<T>> law;
      if constexpr (std::is_same_v<T, double>) {
        law = fb->create(at);
      } else {
        if (!fb->create_jet) throw std::invalid_argument("the dropout fallback law is not written on the scalar template");
        law = fb->create_jet(at, fb_seeds);
      }
      law->setup(FollowerGeometry{spec.head_offset});
      most_samples = std::max(most_samples, static_cast<std::size_t>(law->num_constraints()));
      fallback_law_[j * n + x] = std::move(law);
      fallback_l_[j * n + x] = l;
      fallback_psi_[j * n + x] = psi;
    }
  }
  // The fallback laws' samples: a row per robot, as wide as the widest law's
  // num_constraints() and never narrower than the (l, psi) the run summary reads.
  fallback_samples_.assign(n * std::max<std::size_t>(most_samples, 2), ConstraintSample_<T>{});
}

template <class T>
void BasicSimulator<T>::begin_faults() {
  const double t = time();
  std::fill(fault_flags_.begin(), fault_flags_.end(), 0u);
  for (auto& f : faults_) f->begin_step(step_);
  update_availability(t);
  // Sensing: each fault in turn changes what the laws see of each robot.
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    Pose_<T> seen = poses_[i];
    SenseResult result{kFaultNone, step_};
    for (auto& f : faults_) f->sense(i, step_, poses_[i], seen, result);
    sensed_[i] = seen;
    fault_flags_[i] |= result.flags;
    if (result.captured >= 0) {
      previous_frame_[i] = last_frame_[i];
      previous_frame_step_[i] = last_frame_step_[i];
      last_frame_[i] = seen;
      last_frame_step_[i] = result.captured;
    }
  }
}

template <class T>
void BasicSimulator<T>::update_availability(double t) {
  bool new_dropout = false;
  for (std::size_t i = 0; i < availability_.size(); ++i) {
    if (availability_[i] != Availability::active) continue;
    for (const auto& f : faults_) {
      const Availability a = f->availability(i, step_);
      if (a == Availability::active) continue;
      availability_[i] = a;
      any_left_ = any_left_ || a == Availability::left;
      push_reserved(dropout_events_, DropoutEvent{static_cast<int>(i), t, a});  // reserved n: each robot leaves once
      new_dropout = true;
      break;
    }
  }
  if (new_dropout) {
    hand_over_leaders(t);  // a team whose leader dropped out gets a new one first,
    update_fallbacks(t);   // so that the followers that lost a leader can fall back to it
  }
}

// Leader hand-over: the first robot of the team after the leader, in robot
// order, still there takes over the team's reference from its own pose (at
// this step); the generator restarts its reference there where it can
// (ReferenceGenerator::hand_over). Its own formation law stops acting.
template <class T>
void BasicSimulator<T>::hand_over_leaders(double t) {
  for (std::size_t k = 0; k < teams_.size(); ++k) {
    Team& team = teams_[k];
    if (!dropped(static_cast<std::size_t>(team.leader))) continue;
    const TeamConfig& tc = scenario_.teams[k];
    int next = -1;
    for (int i = tc.first_robot; i < tc.first_robot + tc.num_robots && next < 0; ++i)
      if (!dropped(static_cast<std::size_t>(i))) next = i;
    // Reserved n: each hand-over retires a leader that dropped out, each robot drops out once.
    if (next < 0 || !has_reserved_room(handover_events_)) continue;  // nobody left to lead
    const Pose from = value_pose(poses_[static_cast<std::size_t>(next)]);
    const Reference before = team.last_reference;
    HandoverEvent e{static_cast<int>(k), team.leader, next, t, false, 0.0};
    e.reference_moved = team.reference->hand_over(t, from);
    const Reference after = team.reference->reference(t, from);
    e.jump = std::hypot(after.pose.x - before.pose.x, after.pose.y - before.pose.y);
    handover_events_.push_back(e);
    team.leader = next;
    leads_[static_cast<std::size_t>(next)] = 1;
  }
}

template <class T>
void BasicSimulator<T>::update_fallbacks(double t) {
  if (fallback_law_.empty()) return;
  const std::size_t n = scenario_.robots.size();
  for (std::size_t k = 0; k < num_followers_; ++k) {
    const FollowerConfig& f = *followers_[active_law_[k]];  // its graph now (a schedule's change may have rewired it)
    const std::size_t j = static_cast<std::size_t>(f.robot);
    if (dropped(j) || leads_[j]) continue;  // a new leader keeps no constraint
    const int current = active_fallback_[j];
    int lost = -1;
    if (current >= 0) {
      const FallbackEvent& e = fallback_events_[static_cast<std::size_t>(current)];
      if (!dropped(static_cast<std::size_t>(e.leader))) continue;  // its fallback leader is still there
      lost = e.leader;
    } else {
      for (int l : f.leaders)
        if (dropped(static_cast<std::size_t>(l))) {
          lost = l;
          break;
        }
      if (lost < 0) continue;  // every leader is still there
    }
    // The new leader: the first of its own leaders still there, else the
    // nearest ancestor along first leaders (a team's leader never drops out).
    int leader = -1;
    // Only robots before it (whose commands of the step are known): a
    // consensus law's neighbours may come after it.
    const int team_leader = teams_[static_cast<std::size_t>(team_of_[j])].leader;  // after any hand-over
    for (int l : f.leaders)
      if (l < f.robot && !dropped(static_cast<std::size_t>(l))) {
        leader = l;
        break;
      }
    if (leader < 0) {
      leader = f.leaders.front() < f.robot ? f.leaders.front() : team_leader;
      while (dropped(static_cast<std::size_t>(leader))) {
        // Strictly up the robot order, so that a cycle of neighbours ends at the team's leader.
        const int up_law = law_of_robot_[static_cast<std::size_t>(leader)];
        const FollowerConfig* up = up_law < 0 ? nullptr : followers_[static_cast<std::size_t>(up_law)];
        if (up == nullptr) {
          // The team's first leader: whoever leads the team now (a hand-over).
          leader = team_leader;
          break;
        }
        leader = up->leaders.front() < leader ? up->leaders.front() : team_leader;
      }
      if (dropped(static_cast<std::size_t>(leader)) || static_cast<std::size_t>(leader) >= j) continue;  // none before it
    }
    const std::size_t link = j * n + static_cast<std::size_t>(leader);
    if (!has_reserved_room(fallback_events_)) continue;  // never: sized for every case
    fallback_events_.push_back(FallbackEvent{f.robot, lost, leader, t, fallback_l_[link], fallback_psi_[link]});
    active_fallback_[j] = static_cast<int>(fallback_events_.size()) - 1;
  }
}

template <class T>
LeaderState_<T> BasicSimulator<T>::leader_state(std::size_t follower, std::size_t leader) {
  if (faults_.empty()) return LeaderState_<T>{poses_[leader], frame_.robots[leader].applied};
  Twist_<T> heard = sent_[leader];
  const SensedHistory_<T> history{last_frame_, previous_frame_, last_frame_step_, previous_frame_step_};
  for (auto& f : faults_) fault_flags_[follower] |= f->hear(follower, leader, step_, history, heard);
  return LeaderState_<T>{sensed_[leader], heard};
}

template <class T>
FormationOutput_<T> BasicSimulator<T>::follower_command(std::size_t j, const FormationOutput_<T>& own) {
  if (dropped(j)) {
    fault_flags_[j] |= kFaultDropped;
    return FormationOutput_<T>{};
  }
  const int fb = active_fallback_[j];
  if (fb < 0) return own;
  fault_flags_[j] |= kFaultFallback;
  const FallbackEvent& e = fallback_events_[static_cast<std::size_t>(fb)];
  const std::size_t leader = static_cast<std::size_t>(e.leader);
  FormationController_<T>& law = *fallback_law_[j * scenario_.robots.size() + leader];
  const LeaderState_<T> state = leader_state(j, leader);
  // Robot j's row of fallback_samples_ (make_fallback_laws: as wide as the widest fallback law).
  const std::size_t row = fallback_samples_.size() / scenario_.robots.size();
  const auto num_samples = static_cast<std::size_t>(law.num_constraints());
  assert(num_samples <= row);
  return law.command(sensed_[j], std::span<const LeaderState_<T>>(&state, 1),
                     std::span<ConstraintSample_<T>>(fallback_samples_.data() + row * j, num_samples));
}

template <class T>
void BasicSimulator<T>::actuate(std::size_t robot, RobotFrame_<T>& rf) {
  const double r = scenario_.robots[robot].half_wheel_separation();
  if (dropped(robot)) {
    // Stopped where it is: no command, no motion.
    rf.command = rf.limited = rf.applied = Twist_<T>{};
    rf.wheels = WheelSpeeds_<T>{};
    fault_flags_[robot] |= kFaultDropped;
    rf.fault_flags = fault_flags_[robot];
    return;
  }
  WheelSpeeds_<T> w = to_wheels(rf.limited, r);
  unsigned acted = kFaultNone;
  for (auto& f : faults_) acted |= f->actuate(robot, step_, w);
  if (acted != kFaultNone) {
    // Only a fault that acted replaces the command by what the wheels do
    // (from_wheels(to_wheels(u)) need not equal u to the last bit).
    rf.wheels = w;
    rf.applied = from_wheels(w, r);
    const bool changed = value_of(rf.applied.v) != value_of(rf.limited.v) || value_of(rf.applied.omega) != value_of(rf.limited.omega);
    if (changed) fault_flags_[robot] |= kFaultActuation;
  }
  rf.fault_flags = fault_flags_[robot];
}

// The limits, the frame and the communication record of robot `robot`'s command of this step.
template <class T>
void BasicSimulator<T>::finish_command(std::size_t robot, const Twist_<T>& command, bool singular, bool faulty,
                                       const Pose_<T>& seen) {
  const RobotSpec& spec = scenario_.robots[robot];
  RobotFrame_<T>& rf = frame_.robots[robot];
  const Twist_<T> filtered = any_filter_ ? filter_command(robot, command, rf) : command;
  const LimitedTwist_<T> limited =
      apply_limits(filtered, previous_applied_[robot], dt_, spec.limits, spec.half_wheel_separation());
  rf.pose = poses_[robot];
  rf.command = command;
  rf.filtered = filtered;
  rf.applied = limited.applied;
  rf.limit_flags = limited.flags;
  rf.singular = singular;
  rf.wheels = to_wheels(limited.applied, spec.half_wheel_separation());
  rf.limited = limited.applied;
  rf.sensed = seen;
  rf.fault_flags = 0;
  if (faulty) {
    sent_[robot] = limited.applied;
    for (auto& f : faults_) f->sent(robot, step_, limited.applied);
  }
}

// A team's leader: what its generator perceives, its reference (on values), its tracking law.
template <class T>
void BasicSimulator<T>::command_leader(std::size_t k, double t, bool faulty) {
  Team& team = teams_[k];
  const std::size_t leader = static_cast<std::size_t>(team.leader);
  const Pose_<T>& seen = faulty ? sensed_[leader] : poses_[leader];
  if (team.observes) perceive(k);
  const Reference ref = team.reference->reference(t, value_pose(seen));
  const TrackingOutput_<T> tracked = team.tracking->command(seen, lift_reference<T>(ref));
  finish_command(leader, tracked.command, false, faulty, seen);
  frame_.leaders[k].reference = ref;
  frame_.leaders[k].error = tracked.error;
  team.last_reference = ref;
}

template <class T>
void BasicSimulator<T>::compute_controls() {
  const double t = time();
  frame_.step = step_;
  frame_.t = t;
  const bool faulty = !faults_.empty();
  if (faulty) begin_faults();  // dropouts, and every robot's sensed pose
  if (!moving_.empty()) update_obstacles(t);

  // Every team's leader first, then the followers of every team in robot
  // order, each with its leaders' applied commands of this step.
  for (std::size_t k = 0; k < teams_.size(); ++k) command_leader(k, t, faulty);
  // Formation schedules: which change fires now, and the set-points of the transitions under way.
  for (std::size_t k = 0; k < schedule_.size(); ++k) update_schedule(k, t);
  for (std::size_t follower = 0; follower < num_followers_; ++follower) {
    const std::size_t k = active_law_[follower];  // the law it runs now (a schedule's change may have replaced it)
    const FollowerConfig& f = *followers_[k];
    const std::size_t j = static_cast<std::size_t>(f.robot);
    const FormationSpecs& specs = law_specs_[k];
    // leader_buffer_: the most leaders of any law, + the team leader (sized in the constructor).
    if (specs.needs_leader_commands) {
      for (std::size_t s = 0; s < f.leaders.size(); ++s) {
        LCFORM_ASSERT_FITS(s, leader_buffer_);
        leader_buffer_[s] = leader_state(j, static_cast<std::size_t>(f.leaders[s]));
      }
    } else {
      // Poses of the step's snapshot only (as the law sees them): no command
      // of this step is read, so neighbours may come after it, cycles allowed.
      for (std::size_t s = 0; s < f.leaders.size(); ++s) {
        LCFORM_ASSERT_FITS(s, leader_buffer_);
        leader_buffer_[s] = LeaderState_<T>{seen_pose(static_cast<std::size_t>(f.leaders[s])), Twist_<T>{}};
      }
    }
    std::size_t given = f.leaders.size();
    if (specs.reads_team_leader) {  // the leader's command is computed first: always of this step
      LCFORM_ASSERT_FITS(given, leader_buffer_);
      leader_buffer_[given++] = leader_state(j, static_cast<std::size_t>(teams_[static_cast<std::size_t>(team_of_[j])].leader));
    }
    const std::span<const LeaderState_<T>> leaders(leader_buffer_.data(), given);
    // The law's samples: its num_constraints() slots of frame_.constraints (labels_, from the same count).
    const auto num_samples = static_cast<std::size_t>(laws_[k]->num_constraints());
    assert(static_cast<std::size_t>(constraint_offset_[k]) + num_samples <= frame_.constraints.size());
    const std::span<ConstraintSample_<T>> samples(frame_.constraints.data() + constraint_offset_[k], num_samples);
    const Pose_<T>& self_seen = faulty ? sensed_[j] : poses_[j];
    FormationOutput_<T> out = laws_[k]->command(self_seen, leaders, samples);
    if (faulty && leads_[j]) {
      fault_flags_[j] |= kFaultLeading;  // leads its team since a hand-over: its samples are measured, its command is the leader's
      continue;
    }
    if (faulty) out = follower_command(j, out);  // dropped: zero; lost a leader: the fallback law
    finish_command(j, out.command, out.singular, faulty, self_seen);
  }
  // Actuation faults: what the wheels do with each limited command (sets applied).
  if (faulty)
    for (std::size_t i = 0; i < frame_.robots.size(); ++i) actuate(i, frame_.robots[i]);
}

template <class T>
bool BasicSimulator<T>::remove_left_robots(bool any_collision) {
  if (!any_left_) return any_collision;
  bool any = false;
  const std::size_t n = frame_.robots.size();
  for (std::size_t i = 0; i < n; ++i) {
    SafetySample& s = frame_.robots[i].safety;
    if (left(i)) {
      s = SafetySample{};
      continue;
    }
    if (s.robot >= 0 && left(static_cast<std::size_t>(s.robot))) {
      // The nearest robot left: the nearest of those still there (discs, as the monitor).
      const bool touched_it = s.robot_clearance <= 0.0;
      s.robot_clearance = std::numeric_limits<double>::infinity();
      s.robot = -1;
      const Pose p = value_pose(frame_.robots[i].pose);
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i || left(j)) continue;
        const Pose q = value_pose(frame_.robots[j].pose);
        const double c = std::hypot(p.x - q.x, p.y - q.y) - scenario_.robots[i].radius - scenario_.robots[j].radius;
        if (c < s.robot_clearance) {
          s.robot_clearance = c;
          s.robot = static_cast<int>(j);
        }
      }
      if (touched_it && !(s.obstacle_clearance <= 0.0) && !(s.robot_clearance <= 0.0)) s.in_collision = false;
    }
    any = any || s.in_collision;
  }
  return any;
}

// Status precedence, from the first that applies:
// 1. a failed setup (no_path, invalid) was decided before the first step;
// 2. invalid: a robot's state or command became non-finite;
// 3. collision with stop_on_collision: the run ends at its first collision;
// 4. each team ends on its own (reached, stuck, timeout, completed: its
//    `end`); the run ends when every team has. A team's status is collision
//    if one of its robots collided during the run (its time_to_target is
//    still reported), else its end. With stop_at_target false a team that
//    reached its target goes on to the duration and ends `reached`. The
//    run's status is the worst team's (worse_status): `reached` only when
//    every team reached its target.
template <class T>
void BasicSimulator<T>::conclude_step() {
  const double t = time();
  if (status_ == RunStatus::running) {
    divergence_ = first_divergence(frame_.robots, envelope_, t);  // divergence.hpp: no allocation, no text
    if (divergence_.robot >= 0) {
      status_ = RunStatus::invalid;
      for (Team& team : teams_) {
        if (team.ended) continue;
        team.ended = true;
        team.status = team.end = RunStatus::invalid;
        team.end_reason = "diverged";  // the full reason: format_divergence, in the summary
      }
      return;  // nothing to measure
    }
  }
  if constexpr (std::is_same_v<T, double>) {
    if (probe_ != nullptr) {
      bool collided = probe_->measure(frame_);
      collided = remove_left_robots(collided);  // robots that left are not obstacles
      if (collided) {
        if (!first_collision_time_) first_collision_time_ = t;
        for (std::size_t i = 0; i < frame_.robots.size(); ++i) {
          Team& team = teams_[static_cast<std::size_t>(team_of_[i])];
          if (frame_.robots[i].safety.in_collision && !team.first_collision) team.first_collision = t;
        }
      }
    }
  }
  if (status_ != RunStatus::running) return;
  if (first_collision_time_ && scenario_.simulation.stop_on_collision) {
    for (Team& team : teams_) {
      if (team.ended) continue;
      team.ended = true;  // `end` stays running: the collision stopped it
      if (!team.first_collision) team.end_reason = "the run stopped at another team's collision (simulation.stop_on_collision)";
    }
    finish_run();
    return;
  }
  bool all_ended = true;
  for (Team& team : teams_) {
    conclude_team(team, t);
    all_ended = all_ended && team.ended;
  }
  if (all_ended) finish_run();
}

template <class T>
void BasicSimulator<T>::conclude_team(Team& team, double t) {
  if (team.ended) return;
  RunStatus end = RunStatus::running;
  const std::size_t leader = static_cast<std::size_t>(team.leader);
  const double lx = value_of(poses_[leader].x), ly = value_of(poses_[leader].y);
  if (team.world.target && !team.time_to_target) {
    const Vec2 target = *team.world.target;
    if (std::hypot(lx - target.x, ly - target.y) <= team.world.arrival_radius) team.time_to_target = t;
  }
  if (team.time_to_target && scenario_.simulation.stop_at_target) end = RunStatus::reached;
  if (end == RunStatus::running) {
    if (team.time_to_target) {
      // Reached, running on to the horizon: only the duration ends it.
      if (step_ >= max_steps_) end = RunStatus::reached;
    } else if (team.last_reference.mode == ReferenceMode::stuck) {
      end = RunStatus::stuck;
      team.end_reason = "the reference generator reports that it cannot make progress";
    } else if (stuck_without_progress(team, t)) {
      end = RunStatus::stuck;
      team.end_reason = "the leader made no progress towards the target within simulation.stuck_window";
    } else if (step_ >= max_steps_) {
      end = team.world.target ? RunStatus::timeout : RunStatus::completed;
    }
  }
  if (end == RunStatus::running) return;
  team.ended = true;
  team.end = end;
}

template <class T>
void BasicSimulator<T>::finish_run() {
  RunStatus worst = RunStatus::running;
  for (Team& team : teams_) {
    team.status = team.first_collision ? RunStatus::collision : team.end;
    worst = worse_status(worst, team.status);
  }
  status_ = worst == RunStatus::running ? RunStatus::collision : worst;
}

template <class T>
std::optional<double> BasicSimulator<T>::time_to_target() const {
  std::optional<double> last;
  for (const Team& team : teams_) {
    if (!team.time_to_target) return std::nullopt;
    last = last ? std::max(*last, *team.time_to_target) : *team.time_to_target;
  }
  return last;
}

template <class T>
RunStatus BasicSimulator<T>::end_without_collision() const {
  RunStatus worst = RunStatus::running;
  for (const Team& team : teams_) {
    if (team.end == RunStatus::running) return RunStatus::running;  // a collision stopped it (or it goes on)
    worst = worse_status(worst, team.end);
  }
  return worst;
}

template <class T>
const char* BasicSimulator<T>::end_reason() const {
  for (const Team& team : teams_)
    if (team.status == status_ && team.end_reason[0] != '\0') return team.end_reason;
  for (const Team& team : teams_)
    if (team.end_reason[0] != '\0') return team.end_reason;
  return "";
}

template <class T>
bool BasicSimulator<T>::stuck_without_progress(Team& team, double t) {
  const SimulationConfig& sim = scenario_.simulation;
  if (!team.world.target || !(sim.stuck_window > 0.0) || !(sim.stuck_progress > 0.0)) return false;
  const Vec2 target = *team.world.target;
  const std::size_t leader = static_cast<std::size_t>(team.leader);
  const double d = std::hypot(value_of(poses_[leader].x) - target.x, value_of(poses_[leader].y) - target.y);
  if (d <= team.best_target_distance - sim.stuck_progress || !std::isfinite(team.best_target_distance)) {
    team.best_target_distance = d;
    team.best_target_time = t;
    return false;
  }
  // Gains smaller than stuck_progress do not restart the window.
  return t - team.best_target_time >= sim.stuck_window;
}

template <class T>
void BasicSimulator<T>::integrate() {
  const Integrator method = scenario_.simulation.integrator;
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    poses_[i] = lcform::integrate(method, poses_[i], frame_.robots[i].applied, dt_);
    previous_applied_[i] = frame_.robots[i].limited;  // the drive limits act on what the robot sent
  }
  for (Team& team : teams_) team.reference->advance(time(), dt_);
  ++step_;
}

template <class T>
RunStatus BasicSimulator<T>::run(std::span<BasicStepObserver<T>* const> observers) {
  using Clock = std::chrono::steady_clock;
  const bool clocked = time_steps_ || stop_poll_ || deadline_ != Clock::time_point::max();
  while (status_ == RunStatus::running) {
    const auto t0 = clocked ? Clock::now() : Clock::time_point{};
    compute_controls();
    const auto t1 = clocked ? Clock::now() : Clock::time_point{};
    conclude_step();
    bool stop_requested = false;
    if (stop_poll_ && t1 >= next_stop_poll_ && status_ == RunStatus::running) {
      next_stop_poll_ = t1 + stop_interval_;
      stop_requested = stop_poll_();
    }
    if ((t1 >= deadline_ || stop_requested) && status_ == RunStatus::running) {
      // The wall-clock limit (set_deadline) or a stop request (set_stop_poll):
      // this frame is the last, for every team still running.
      for (Team& team : teams_) {
        if (team.ended) continue;
        team.ended = true;
        team.end = RunStatus::timeout;
        team.end_reason = stop_requested ? "stopped" : "wall-clock limit";
      }
      finish_run();
      stopped_by_deadline_ = !stop_requested;
    }
    for (BasicStepObserver<T>* o : observers) o->on_step(*this, frame_);
    double seconds = std::chrono::duration<double>(t1 - t0).count();
    if (status_ == RunStatus::running) {
      const auto t2 = time_steps_ ? Clock::now() : Clock::time_point{};
      integrate();
      if (time_steps_) seconds += std::chrono::duration<double>(Clock::now() - t2).count();
    }
    if (time_steps_) timing_.add(seconds);
    between_steps();  // not real-time, so not in the step's timing
  }
  return status_;
}

template class BasicSimulator<double>;
template class BasicSimulator<Jet>;

}  // namespace lcform
