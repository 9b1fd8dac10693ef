// Faults in the loop (see faults.hpp and README "Faults").
#include "lcform/core/faults.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lcform {

namespace {

constexpr std::uint64_t kSensingStream = 1;
constexpr std::uint64_t kCommunicationStream = 2;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Whole steps of a duration [s] (rounded to the nearest step).
std::int64_t steps_of(double seconds, double dt) { return seconds > 0.0 ? std::llround(seconds / dt) : 0; }

std::size_t slot(std::int64_t step, std::int64_t size) { return static_cast<std::size_t>(step % size); }

double number_param(const ParamValues& params, const char* a, const char* b, double fallback) {
  for (const char* name : {a, b}) {
    const auto it = params.find(name);
    if (it != params.end() && std::holds_alternative<double>(it->second)) return std::get<double>(it->second);
  }
  return fallback;
}

}  // namespace

std::string_view to_string(DropoutMode mode) { return mode == DropoutMode::leave ? "leave" : "stop"; }
std::string_view to_string(CommandLoss loss) { return loss == CommandLoss::estimate ? "estimate" : "hold"; }

void FaultRng::normal_pair(double* a, double* b) {
  // 1 - u is in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * kPi * u2;
  *a = r * std::cos(phi);
  *b = r * std::sin(phi);
}

std::uint64_t fault_stream_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return splitmix64(splitmix64(splitmix64(seed) ^ a) ^ b);
}

FaultModel::FaultModel(const Scenario& scenario, const StrategyRegistry& registry)
    : scenario_(scenario), config_(scenario.faults), dt_(scenario.simulation.dt), n_(scenario.robots.size()) {
  const std::size_t n = n_;
  sensing_on_ = config_.sensing.any();
  communication_on_ = config_.communication.any();
  actuation_on_ = config_.actuation.any();
  if (config_.sensing.rate > 0.0)
    sensing_period_ = std::max<std::int64_t>(1, std::llround(1.0 / (config_.sensing.rate * dt_)));
  sensing_latency_ = steps_of(config_.sensing.latency, dt_);
  command_latency_ = steps_of(config_.communication.latency, dt_);
  actuation_delay_ = steps_of(config_.actuation.delay, dt_);

  for (std::size_t i = 0; i < n; ++i) {
    sensing_rng_.emplace_back(fault_stream_seed(scenario.seed, kSensingStream, i));
    communication_rng_.emplace_back(fault_stream_seed(scenario.seed, kCommunicationStream, i));
  }
  flags_.assign(n, 0u);
  sensed_.resize(n);
  for (std::size_t i = 0; i < n; ++i) sensed_[i] = scenario.robots[i].initial_pose;
  const std::size_t frames = static_cast<std::size_t>(sensing_latency_ + 1);
  frame_ring_.assign(n * frames, Pose{});
  frame_ring_step_.assign(n * frames, -1);
  last_frame_ = sensed_;
  previous_frame_ = sensed_;
  last_frame_step_.assign(n, -1);
  previous_frame_step_.assign(n, -1);
  command_ring_.assign(n * static_cast<std::size_t>(command_latency_ + 1), Twist{});
  link_last_.assign(n * n, Twist{});
  wheel_ring_.assign(n * static_cast<std::size_t>(actuation_delay_ + 1), WheelSpeeds{});

  dropout_step_.assign(n, -1);
  dropped_.assign(n, 0);
  left_.assign(n, 0);
  active_fallback_.assign(n, -1);
  fallback_samples_.assign(2 * n, ConstraintSample{});
  for (const Dropout& d : config_.dropouts) {
    // The first step at or after the dropout time (a tolerance for t = k dt in floating point).
    dropout_step_[static_cast<std::size_t>(d.robot)] =
        static_cast<std::int64_t>(std::ceil(d.time / dt_ - 1e-9));
  }
  dropout_events_.reserve(config_.dropouts.size());
  // Each dropout can make each follower fall back once.
  fallback_events_.reserve(n * (config_.dropouts.size() + 1));

  // Fallback laws: separation-bearing from every follower to every robot before
  // it, with the start geometry as set-points and the follower's own gains.
  const auto* sb = registry.formations.find("separation_bearing");
  if (!config_.dropouts.empty() && sb != nullptr) {
    fallback_law_.resize(n * n);
    fallback_l_.assign(n * n, 0.0);
    fallback_psi_.assign(n * n, 0.0);
    for (const FollowerConfig& f : scenario.followers) {
      const std::size_t j = static_cast<std::size_t>(f.robot);
      const RobotSpec& spec = scenario.robots[j];
      ParamValues values;
      for (const ParamInfo& p : sb->params) values[p.name] = p.default_value;
      const double k_l = number_param(f.law.params, "k_l", "k_a", std::get<double>(values["k_l"]));
      const double k_psi = number_param(f.law.params, "k_psi", "k_b", std::get<double>(values["k_psi"]));
      for (std::size_t x = 0; x < j; ++x) {
        // Measure the start geometry with the law's own definitions of l and psi.
        auto probe = sb->create(values);
        probe->setup(FollowerGeometry{spec.head_offset});
        ConstraintSample samples[2];
        const LeaderState leader{scenario.robots[x].initial_pose, Twist{}};
        probe->command(spec.initial_pose, std::span<const LeaderState>(&leader, 1), std::span<ConstraintSample>(samples, 2));
        const double l = std::max(samples[0].value, 1e-6);
        const double psi = samples[1].value;
        ParamValues fb = values;
        fb["l"] = l;
        fb["psi_deg"] = rad_to_deg(psi);
        fb["k_l"] = k_l;
        fb["k_psi"] = k_psi;
        fallback_law_[j * n + x] = sb->create(fb);
        fallback_law_[j * n + x]->setup(FollowerGeometry{spec.head_offset});
        fallback_l_[j * n + x] = l;
        fallback_psi_[j * n + x] = psi;
      }
    }
  }
}

FaultModel::~FaultModel() = default;

void FaultModel::begin_step(std::int64_t step, std::span<const Pose> true_poses) {
  step_ = step;
  const double t = static_cast<double>(step) * dt_;
  std::fill(flags_.begin(), flags_.end(), 0u);

  // Dropouts due now.
  bool new_dropout = false;
  for (const Dropout& d : config_.dropouts) {
    const std::size_t r = static_cast<std::size_t>(d.robot);
    if (dropped_[r] == 0 && step >= dropout_step_[r]) {
      dropped_[r] = 1;
      left_[r] = d.mode == DropoutMode::leave ? 1 : 0;
      any_left_ = any_left_ || left_[r] != 0;
      dropout_events_.push_back(DropoutEvent{d.robot, t, d.mode});
      new_dropout = true;
    }
  }
  if (new_dropout) update_fallbacks(t);

  // Sensing: one camera frame per robot every sensing_period_ steps, noisy,
  // lost with drop_probability, delivered sensing_latency_ steps later; the
  // laws see the latest delivered frame (held between frames).
  const SensingFaults& sc = config_.sensing;
  const std::int64_t ring = sensing_latency_ + 1;
  for (std::size_t i = 0; i < n_; ++i) {
    const Pose& truth = true_poses[i];
    if (!sensing_on_) {
      sensed_[i] = truth;
    } else {
      Pose* frames = frame_ring_.data() + i * static_cast<std::size_t>(ring);
      std::int64_t* frame_steps = frame_ring_step_.data() + i * static_cast<std::size_t>(ring);
      const std::size_t in = slot(step, ring);
      frame_steps[in] = -1;
      if (step % sensing_period_ == 0) {
        // A fixed number of draws per frame: four normals (three used) and one uniform.
        double nx, ny, nt, unused;
        FaultRng& rng = sensing_rng_[i];
        rng.normal_pair(&nx, &ny);
        rng.normal_pair(&nt, &unused);
        const bool lost = rng.uniform() < sc.drop_probability;
        if (lost) {
          flags_[i] |= kFaultFrameLost;
        } else {
          frames[in] = Pose{truth.x + sc.pose_noise_std[0] * nx, truth.y + sc.pose_noise_std[1] * ny,
                            truth.theta + sc.pose_noise_std[2] * nt};
          frame_steps[in] = step;
        }
      }
      const std::int64_t due = step - sensing_latency_;
      std::int64_t captured = -1;
      if (due >= 0) {
        const std::size_t out = slot(due, ring);
        if (frame_steps[out] == due) {
          captured = due;
          sensed_[i] = frames[out];
        }
      }
      if (captured < 0) {
        // Nothing new arrived: hold the last delivered pose (the true start pose before the first).
        flags_[i] |= kFaultSensingStale;
        if (sc.pose_noise_std[0] > 0.0 || sc.pose_noise_std[1] > 0.0 || sc.pose_noise_std[2] > 0.0)
          if (last_frame_step_[i] >= 0) flags_[i] |= kFaultSensingNoise;
        continue;
      }
      if (captured != step) flags_[i] |= kFaultSensingStale;
      if (sc.pose_noise_std[0] > 0.0 || sc.pose_noise_std[1] > 0.0 || sc.pose_noise_std[2] > 0.0)
        flags_[i] |= kFaultSensingNoise;
      previous_frame_[i] = last_frame_[i];
      previous_frame_step_[i] = last_frame_step_[i];
      last_frame_[i] = sensed_[i];
      last_frame_step_[i] = captured;
      continue;
    }
    previous_frame_[i] = last_frame_[i];
    previous_frame_step_[i] = last_frame_step_[i];
    last_frame_[i] = truth;
    last_frame_step_[i] = step;
  }
}

void FaultModel::update_fallbacks(double t) {
  if (fallback_law_.empty()) return;
  for (const FollowerConfig& f : scenario_.followers) {
    const std::size_t j = static_cast<std::size_t>(f.robot);
    if (dropped_[j] != 0) continue;
    const int current = active_fallback_[j];
    int lost = -1;
    if (current >= 0) {
      const FallbackEvent& e = fallback_events_[static_cast<std::size_t>(current)];
      if (dropped_[static_cast<std::size_t>(e.leader)] == 0) continue;  // its fallback leader is still there
      lost = e.leader;
    } else {
      for (int l : f.leaders)
        if (dropped_[static_cast<std::size_t>(l)] != 0) {
          lost = l;
          break;
        }
      if (lost < 0) continue;  // every leader is still there
    }
    // The new leader: the first of its own leaders still there, else the
    // nearest ancestor along first leaders (robots[0] never drops out).
    int leader = -1;
    for (int l : f.leaders)
      if (dropped_[static_cast<std::size_t>(l)] == 0) {
        leader = l;
        break;
      }
    if (leader < 0) {
      leader = f.leaders.front();
      while (dropped_[static_cast<std::size_t>(leader)] != 0) {
        const FollowerConfig* up = nullptr;
        for (const FollowerConfig& g : scenario_.followers)
          if (g.robot == leader) up = &g;
        leader = up != nullptr ? up->leaders.front() : 0;
      }
    }
    const std::size_t link = j * n_ + static_cast<std::size_t>(leader);
    fallback_events_.push_back(FallbackEvent{f.robot, lost, leader, t, fallback_l_[link], fallback_psi_[link]});
    active_fallback_[j] = static_cast<int>(fallback_events_.size()) - 1;
  }
}

void FaultModel::command_sent(std::size_t robot, const Twist& limited) {
  command_ring_[robot * static_cast<std::size_t>(command_latency_ + 1) + slot(step_, command_latency_ + 1)] = limited;
}

Twist FaultModel::estimate_twist(std::size_t robot) const {
  // From the two latest frames of the robot that reached the laws.
  if (previous_frame_step_[robot] < 0 || last_frame_step_[robot] <= previous_frame_step_[robot]) return Twist{};
  const Pose& a = previous_frame_[robot];
  const Pose& b = last_frame_[robot];
  const double span = static_cast<double>(last_frame_step_[robot] - previous_frame_step_[robot]) * dt_;
  const double turn = wrap_angle(b.theta - a.theta);
  const double heading = a.theta + 0.5 * turn;
  const double v = ((b.x - a.x) * std::cos(heading) + (b.y - a.y) * std::sin(heading)) / span;
  return Twist{v, turn / span};
}

LeaderState FaultModel::leader_state(std::size_t follower, std::size_t leader) {
  const std::int64_t ring = command_latency_ + 1;
  const Twist* sent = command_ring_.data() + leader * static_cast<std::size_t>(ring);
  Twist& last = link_last_[follower * n_ + leader];
  if (!communication_on_) {
    last = sent[slot(step_, ring)];
    return LeaderState{sensed_[leader], last};
  }
  // One uniform per link and step, drawn from the follower's stream.
  const bool lost_message = communication_rng_[follower].uniform() < config_.communication.drop_probability;
  const std::int64_t due = step_ - command_latency_;
  if (due >= 0 && !lost_message) {
    last = sent[slot(due, ring)];
    return LeaderState{sensed_[leader], last};
  }
  flags_[follower] |= kFaultCommandLost;
  if (config_.communication.on_loss == CommandLoss::estimate) return LeaderState{sensed_[leader], estimate_twist(leader)};
  return LeaderState{sensed_[leader], last};  // hold (zero before the first message)
}

FormationOutput FaultModel::follower_command(std::size_t k, const FormationOutput& own) {
  const std::size_t j = static_cast<std::size_t>(scenario_.followers[k].robot);
  if (dropped_[j] != 0) {
    flags_[j] |= kFaultDropped;
    return FormationOutput{};
  }
  const int fb = active_fallback_[j];
  if (fb < 0) return own;
  flags_[j] |= kFaultFallback;
  const FallbackEvent& e = fallback_events_[static_cast<std::size_t>(fb)];
  const std::size_t leader = static_cast<std::size_t>(e.leader);
  FormationController& law = *fallback_law_[j * n_ + leader];
  const LeaderState state = leader_state(j, leader);
  return law.command(sensed_[j], std::span<const LeaderState>(&state, 1),
                     std::span<ConstraintSample>(fallback_samples_.data() + 2 * j, 2));
}

void FaultModel::actuate(std::size_t robot, RobotFrame& rf) {
  const RobotSpec& spec = scenario_.robots[robot];
  const double r = spec.half_wheel_separation();
  if (dropped_[robot] != 0) {
    // Stopped where it is: no command, no motion.
    rf.command = rf.limited = rf.applied = Twist{};
    rf.wheels = WheelSpeeds{};
    flags_[robot] |= kFaultDropped;
    rf.fault_flags = flags_[robot];
    return;
  }
  if (actuation_on_) {
    const ActuationFaults& a = config_.actuation;
    const std::int64_t ring = actuation_delay_ + 1;
    WheelSpeeds* wheels = wheel_ring_.data() + robot * static_cast<std::size_t>(ring);
    wheels[slot(step_, ring)] = to_wheels(rf.limited, r);
    const std::int64_t due = step_ - actuation_delay_;
    WheelSpeeds w = due >= 0 ? wheels[slot(due, ring)] : WheelSpeeds{};  // still before the first command
    for (double* s : {&w.left, &w.right}) {
      if (std::abs(*s) < a.dead_band) *s = 0.0;
      *s = std::clamp(*s, -a.wheel_speed_max, a.wheel_speed_max);
    }
    rf.wheels = w;
    rf.applied = from_wheels(w, r);
    if (rf.applied.v != rf.limited.v || rf.applied.omega != rf.limited.omega) flags_[robot] |= kFaultActuation;
  }
  rf.fault_flags = flags_[robot];
}

bool FaultModel::remove_left_robots(StepFrame& frame, bool any_collision) const {
  if (!any_left_) return any_collision;
  bool any = false;
  for (std::size_t i = 0; i < n_; ++i) {
    SafetySample& s = frame.robots[i].safety;
    if (left_[i] != 0) {
      s = SafetySample{};
      continue;
    }
    if (s.robot >= 0 && left_[static_cast<std::size_t>(s.robot)] != 0) {
      // The nearest robot left: the nearest of those still there (discs, as the monitor).
      const bool touched_it = s.robot_clearance <= 0.0;
      s.robot_clearance = std::numeric_limits<double>::infinity();
      s.robot = -1;
      const Pose& p = frame.robots[i].pose;
      for (std::size_t j = 0; j < n_; ++j) {
        if (j == i || left_[j] != 0) continue;
        const Pose& q = frame.robots[j].pose;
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

}  // namespace lcform
