// The built-in faults in the loop (faults.hpp): options, checks and the
// stage hooks, instantiated for double and Jet.
#include "lcform/controllers/faults.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <set>

namespace lcform::controllers {

namespace {

constexpr std::uint64_t kSensingStream = 1;
constexpr std::uint64_t kCommunicationStream = 2;
constexpr std::uint64_t kObstacleSensingStream = 3;

/// Whole steps of a duration [s] (rounded to the nearest step).
std::int64_t steps_of(double seconds, double dt) { return seconds > 0.0 ? std::llround(seconds / dt) : 0; }

std::size_t slot(std::int64_t step, std::int64_t size) { return static_cast<std::size_t>(step % size); }

/// The frames a ring holds for each of its owners (robots, obstacles) with a
/// delay of `delay` steps: the one taken now and every one still in flight.
/// setup sizes each ring owners * ring_length(delay); the hooks index it by ring_line.
std::int64_t ring_length(std::int64_t delay) { return delay + 1; }
std::size_t ring_size(std::size_t owners, std::int64_t delay) { return owners * static_cast<std::size_t>(ring_length(delay)); }

/// Owner `owner`'s ring_length(delay) frames of `ring`, checked (with
/// assertions on) to lie within it; every slot() of it is then inside.
template <class Ring>
auto* ring_line(Ring& ring, std::size_t owner, std::int64_t delay) {
  const auto length = static_cast<std::size_t>(ring_length(delay));
  assert((owner + 1) * length <= ring.size() && "a fault's ring is smaller than what fills it");
  return ring.data() + owner * length;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// A delay is held in a ring buffer of delay / dt steps.
void check_delay(const char* name, double seconds, double dt, std::vector<StrategyProblem>* problems) {
  if (dt > 0.0 && seconds / dt > 1e6)
    problems->push_back({name, "more than 1e6 time steps (" + num(seconds) + " s at dt = " + num(dt) +
                                   " s): shorten it or raise dt"});
}

}  // namespace

// ---------------------------------------------------------------------------
// sensing

template <class T>
const ParamTable<typename SensingFault<T>::Options>& SensingFault<T>::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.reals("pose_noise_std", &Options::pose_noise_std, 3, "m, m, rad",
            "Gaussian standard deviation of the sensed x, y [m] and theta [rad]; or {position: m, heading_deg: deg}",
            Range::non_negative(),
            {{"position", {0, 1}, 1.0}, {"heading", {2}, 1.0}, {"heading_deg", {2}, kPi / 180.0}})
        .real("rate", &Options::rate, "Hz", "camera frames per second; 0: a frame every step", Range::non_negative())
        .real("latency", &Options::latency, "s", "a frame reaches the laws this long after it was taken",
              Range::non_negative())
        .real("drop_probability", &Options::drop_probability, "", "each frame is lost with this probability",
              Range::closed(0.0, 1.0));
    return t;
  }();
  return table;
}

template <class T>
void SensingFault<T>::check(const Options& o, const StrategyCheckContext& c, std::vector<StrategyProblem>* problems) {
  if (o.pose_noise_std.size() == 3) {
    if (o.pose_noise_std[0] > 1e3 || o.pose_noise_std[1] > 1e3)
      problems->push_back({"pose_noise_std", "a position noise above 1 km is no camera: give at most 1e3 m"});
    if (o.pose_noise_std[2] > kPi)
      problems->push_back({"pose_noise_std", "a heading noise above pi rad (180 deg) is no camera: give at most pi"});
  }
  if (o.rate > 0.0 && c.dt > 0.0 && o.rate * c.dt > 1.0 + 1e-9)
    problems->push_back({"rate", "faster than the control rate 1/dt = " + num(1.0 / c.dt) +
                                     " Hz: give at most that, or 0 for a frame every step"});
  check_delay("latency", o.latency, c.dt, problems);
}

template <class T>
bool SensingFault<T>::active() const {
  return noisy_ || o_.rate > 0.0 || o_.latency > 0.0 || o_.drop_probability > 0.0;
}

template <class T>
void SensingFault<T>::setup(const FaultContext& context) {
  const std::size_t n = context.robots.size();
  noisy_ = o_.pose_noise_std[0] > 0.0 || o_.pose_noise_std[1] > 0.0 || o_.pose_noise_std[2] > 0.0;
  period_ = o_.rate > 0.0 ? std::max<std::int64_t>(1, std::llround(1.0 / (o_.rate * context.dt))) : 1;
  latency_ = steps_of(o_.latency, context.dt);
  rng_.clear();
  for (std::size_t i = 0; i < n; ++i) rng_.emplace_back(fault_stream_seed(context.seed, kSensingStream, i));
  ring_.assign(ring_size(n, latency_), Pose_<T>{});
  ring_step_.assign(ring_size(n, latency_), -1);
  held_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Pose& p = context.robots[i].initial_pose;
    held_[i] = Pose_<T>{T(p.x), T(p.y), T(p.theta)};
  }
  delivered_.assign(n, 0);
  const std::size_t m = context.moving_obstacles.size();
  obstacle_rng_.clear();
  for (std::size_t k = 0; k < m; ++k) obstacle_rng_.emplace_back(fault_stream_seed(context.seed, kObstacleSensingStream, k));
  obstacle_ring_.assign(ring_size(m, latency_), ObstacleObservation{});
  obstacle_ring_step_.assign(ring_size(m, latency_), -1);
  obstacle_held_.assign(context.moving_obstacles.begin(), context.moving_obstacles.end());
}

template <class T>
void SensingFault<T>::sense_obstacle(std::size_t k, std::int64_t step, ObstacleObservation& seen, SenseResult& result) {
  if (!active() || k >= obstacle_held_.size()) return;
  const std::int64_t ring = ring_length(latency_);
  ObstacleObservation* frames = ring_line(obstacle_ring_, k, latency_);
  std::int64_t* frame_steps = ring_line(obstacle_ring_step_, k, latency_);
  const std::size_t in = slot(step, ring);
  frame_steps[in] = -1;
  if (step % period_ == 0) {
    // A fixed number of draws per frame: two normals and one uniform.
    double nx, ny;
    FaultRng& rng = obstacle_rng_[k];
    rng.normal_pair(&nx, &ny);
    if (rng.uniform() < o_.drop_probability) {
      result.flags |= kFaultFrameLost;
    } else {
      frames[in] = ObstacleObservation{
          Vec2{seen.position.x + o_.pose_noise_std[0] * nx, seen.position.y + o_.pose_noise_std[1] * ny}, seen.velocity};
      frame_steps[in] = step;
    }
  }
  const std::int64_t due = step - latency_;
  if (due >= 0 && frame_steps[slot(due, ring)] == due) {
    obstacle_held_[k] = frames[slot(due, ring)];
    result.captured = due;
    if (due != step) result.flags |= kFaultSensingStale;
  } else {
    // Nothing new arrived: hold the last delivered observation (the start before the first).
    result.flags |= kFaultSensingStale;
    result.captured = -1;
  }
  if (noisy_) result.flags |= kFaultSensingNoise;
  seen = obstacle_held_[k];
}

template <class T>
void SensingFault<T>::sense(std::size_t i, std::int64_t step, const Pose_<T>& /*truth*/, Pose_<T>& seen,
                            SenseResult& result) {
  if (!active()) return;
  const std::int64_t ring = ring_length(latency_);
  Pose_<T>* frames = ring_line(ring_, i, latency_);
  std::int64_t* frame_steps = ring_line(ring_step_, i, latency_);
  const std::size_t in = slot(step, ring);
  frame_steps[in] = -1;
  if (step % period_ == 0) {
    // A fixed number of draws per frame: four normals (three used) and one uniform.
    double nx, ny, nt, unused;
    FaultRng& rng = rng_[i];
    rng.normal_pair(&nx, &ny);
    rng.normal_pair(&nt, &unused);
    const bool lost = rng.uniform() < o_.drop_probability;
    if (lost) {
      result.flags |= kFaultFrameLost;
    } else {
      frames[in] = Pose_<T>{seen.x + o_.pose_noise_std[0] * nx, seen.y + o_.pose_noise_std[1] * ny,
                            seen.theta + o_.pose_noise_std[2] * nt};
      frame_steps[in] = step;
    }
  }
  const std::int64_t due = step - latency_;
  std::int64_t captured = -1;
  if (due >= 0) {
    const std::size_t out = slot(due, ring);
    if (frame_steps[out] == due) {
      captured = due;
      held_[i] = frames[out];
    }
  }
  seen = held_[i];
  if (captured < 0) {
    // Nothing new arrived: hold the last delivered pose (the true start pose before the first).
    result.flags |= kFaultSensingStale;
    if (noisy_ && delivered_[i] != 0) result.flags |= kFaultSensingNoise;
    result.captured = -1;
    return;
  }
  if (captured != step) result.flags |= kFaultSensingStale;
  if (noisy_) result.flags |= kFaultSensingNoise;
  delivered_[i] = 1;
  result.captured = captured;
}

// ---------------------------------------------------------------------------
// communication

template <class T>
const ParamTable<typename CommunicationFault<T>::Options>& CommunicationFault<T>::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.real("latency", &Options::latency, "s", "a leader's command reaches its followers this long after it was sent",
           Range::non_negative())
        .real("drop_probability", &Options::drop_probability, "",
              "each message (leader -> follower, per step) is lost with this probability", Range::closed(0.0, 1.0))
        .choice("on_loss", &Options::on_loss, {"hold", "estimate"},
                "no message this step: hold the last one received, or estimate it from the leader's sensed poses");
    return t;
  }();
  return table;
}

template <class T>
void CommunicationFault<T>::check(const Options& o, const StrategyCheckContext& c, std::vector<StrategyProblem>* problems) {
  check_delay("latency", o.latency, c.dt, problems);
}

template <class T>
void CommunicationFault<T>::setup(const FaultContext& context) {
  n_ = context.robots.size();
  dt_ = context.dt;
  active_ = o_.latency > 0.0 || o_.drop_probability > 0.0;
  estimate_ = o_.on_loss == "estimate";
  latency_ = steps_of(o_.latency, context.dt);
  rng_.clear();
  for (std::size_t i = 0; i < n_; ++i) rng_.emplace_back(fault_stream_seed(context.seed, kCommunicationStream, i));
  ring_.assign(ring_size(n_, latency_), Twist_<T>{});
  last_.assign(n_ * n_, Twist_<T>{});
}

template <class T>
void CommunicationFault<T>::sent(std::size_t robot, std::int64_t step, const Twist_<T>& command) {
  ring_line(ring_, robot, latency_)[slot(step, ring_length(latency_))] = command;
}

template <class T>
unsigned CommunicationFault<T>::hear(std::size_t follower, std::size_t leader, std::int64_t step,
                                     const SensedHistory_<T>& sensed, Twist_<T>& heard) {
  if (!active_) return kFaultNone;
  const std::int64_t ring = ring_length(latency_);
  const Twist_<T>* sent = ring_line(ring_, leader, latency_);
  assert(follower * n_ + leader < last_.size());
  Twist_<T>& last = last_[follower * n_ + leader];
  // One uniform per link and step, drawn from the follower's stream.
  const bool lost = rng_[follower].uniform() < o_.drop_probability;
  const std::int64_t due = step - latency_;
  if (due >= 0 && !lost) {
    last = sent[slot(due, ring)];
    heard = last;
    return kFaultNone;
  }
  if (estimate_) {
    // From the two latest frames of the leader that reached the laws.
    const std::int64_t s0 = sensed.previous_step[leader], s1 = sensed.last_step[leader];
    if (s0 < 0 || s1 <= s0) {
      heard = Twist_<T>{};
    } else {
      using std::cos;
      using std::sin;
      const Pose_<T>& a = sensed.previous[leader];
      const Pose_<T>& b = sensed.last[leader];
      const double span = static_cast<double>(s1 - s0) * dt_;
      const T turn = wrap_angle(T(b.theta - a.theta));
      const T heading = a.theta + 0.5 * turn;
      const T v = ((b.x - a.x) * cos(heading) + (b.y - a.y) * sin(heading)) / span;
      heard = Twist_<T>{v, turn / span};
    }
  } else {
    heard = last;  // hold (zero before the first message)
  }
  return kFaultCommandLost;
}

// ---------------------------------------------------------------------------
// actuation

template <class T>
const ParamTable<typename ActuationFault<T>::Options>& ActuationFault<T>::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.real("wheel_speed_max", &Options::wheel_speed_max, "m/s",
           "each wheel clamped to +-this (the hardware clamp: bends the path); 0: no clamp", Range::non_negative())
        .real("dead_band", &Options::dead_band, "m/s", "a wheel asked for less than this does not turn",
              Range::non_negative())
        .real("delay", &Options::delay, "s", "the wheels run a command this long after it was sent",
              Range::non_negative());
    return t;
  }();
  return table;
}

template <class T>
void ActuationFault<T>::check(const Options& o, const StrategyCheckContext& c, std::vector<StrategyProblem>* problems) {
  if (o.dead_band > 0.0 && o.wheel_speed_max > 0.0 && !(o.dead_band < o.wheel_speed_max))
    problems->push_back({"dead_band", "must be below wheel_speed_max"});
  check_delay("delay", o.delay, c.dt, problems);
}

template <class T>
void ActuationFault<T>::setup(const FaultContext& context) {
  active_ = o_.wheel_speed_max > 0.0 || o_.dead_band > 0.0 || o_.delay > 0.0;
  delay_ = steps_of(o_.delay, context.dt);
  ring_.assign(ring_size(context.robots.size(), delay_), WheelSpeeds_<T>{});
}

template <class T>
unsigned ActuationFault<T>::actuate(std::size_t robot, std::int64_t step, WheelSpeeds_<T>& wheels) {
  if (!active_) return kFaultNone;
  const std::int64_t ring = ring_length(delay_);
  WheelSpeeds_<T>* line = ring_line(ring_, robot, delay_);
  line[slot(step, ring)] = wheels;
  const std::int64_t due = step - delay_;
  wheels = due >= 0 ? line[slot(due, ring)] : WheelSpeeds_<T>{};  // still before the first command
  const double cap = o_.wheel_speed_max > 0.0 ? o_.wheel_speed_max : std::numeric_limits<double>::infinity();
  for (T* s : {&wheels.left, &wheels.right}) {
    using std::abs;
    if (abs(*s) < o_.dead_band) *s = T(0.0);
    if (*s > cap) *s = T(cap);
    if (*s < -cap) *s = T(-cap);
  }
  return kFaultActuation;
}

// ---------------------------------------------------------------------------
// dropouts

template <class T>
const ParamTable<typename DropoutFault<T>::Dropout>& DropoutFault<T>::dropout_table() {
  static const ParamTable<Dropout> table = [] {
    ParamTable<Dropout> t;
    t.robot("robot", &Dropout::robot, "the robot that drops out (its name; a leader hands over to the next robot of its team)")
        .real("time", &Dropout::time, "s", "from the first step at or after this", Range::non_negative())
        .required()
        .choice("mode", &Dropout::mode, {"stop", "leave"},
                "stop: it stands still where it is (still an obstacle); leave: it leaves the world");
    return t;
  }();
  return table;
}

template <class T>
const ParamTable<typename DropoutFault<T>::Options>& DropoutFault<T>::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.records("dropouts", &Options::dropouts, dropout_table(),
              "robots that drop out: [{robot: r3, time: 12.5, mode: stop}, ...]");
    return t;
  }();
  return table;
}

template <class T>
void DropoutFault<T>::check(const Options& o, const StrategyCheckContext& c, std::vector<StrategyProblem>* problems) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < o.dropouts.size(); ++i) {
    const std::string key = "dropouts[" + std::to_string(i) + "].robot";
    const std::string& name = o.dropouts[i].robot;
    // A leader that drops out hands its reference over to the next robot of
    // its team (README "Leader hand-over"): a lone robot has nobody to hand over to.
    if (c.robot_names.size() == 1 && name == c.robot_names.front())
      problems->push_back({key, "the leader cannot drop out: it is the only robot, nobody takes over its reference"});
    if (!seen.insert(name).second) problems->push_back({key, "robot '" + name + "' already drops out"});
  }
}

template <class T>
void DropoutFault<T>::setup(const FaultContext& context) {
  const std::size_t n = context.robots.size();
  step_.assign(n, -1);
  mode_.assign(n, Availability::stopped);
  for (const Dropout& d : o_.dropouts) {
    const auto it = std::find(context.robot_names.begin(), context.robot_names.end(), d.robot);
    if (it == context.robot_names.end()) continue;  // the loader refuses unknown names
    const auto r = static_cast<std::size_t>(it - context.robot_names.begin());
    // The first step at or after the dropout time (a tolerance for t = k dt in floating point).
    step_[r] = static_cast<std::int64_t>(std::ceil(d.time / context.dt - 1e-9));
    mode_[r] = d.mode == "leave" ? Availability::left : Availability::stopped;
  }
}

template <class T>
Availability DropoutFault<T>::availability(std::size_t robot, std::int64_t step) const {
  if (step_[robot] < 0 || step < step_[robot]) return Availability::active;
  return mode_[robot];
}

void register_faults(StrategyRegistry& registry) {
  registry.faults.add_templated<SensingFault>(
      "sensing", "camera frames of every robot's pose: Gaussian noise, a rate, latency, lost frames");
  registry.faults.add_templated<CommunicationFault>(
      "communication", "the leaders' commands a follower's law uses: latency, lost messages held or estimated");
  registry.faults.add_templated<ActuationFault>(
      "actuation", "what the wheels do with the limited command: delay, dead band, per-wheel clamp");
  registry.faults.add_templated<DropoutFault>(
      "dropouts", "robots that stop (or leave the world) at set times; their followers fall back, a leader hands over");
}

template class SensingFault<double>;
template class SensingFault<Jet>;
template class CommunicationFault<double>;
template class CommunicationFault<Jet>;
template class ActuationFault<double>;
template class ActuationFault<Jet>;
template class DropoutFault<double>;
template class DropoutFault<Jet>;

}  // namespace lcform::controllers
