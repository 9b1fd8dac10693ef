// Faults in the loop (README "Faults"): what the laws see of the robots
// (sensing: Gaussian pose noise, a camera slower than the control rate,
// latency, lost frames), what a follower hears of its leaders' commands
// (communication: latency, lost messages; hold the last or estimate from
// sensed poses), what the wheels do with the command (actuation: delay, dead
// band, per-wheel saturation) and followers that drop out at a set time
// (their followers fall back to a separation-bearing law to the nearest
// remaining ancestor).
//
// The FaultModel is made by the Simulator when Scenario::faults has anything
// on; with every fault off it does not exist and the step is the same as
// without faults, bit for bit. Every buffer is sized at construction (the ring
// buffers from latency / dt); the step hooks do not allocate, throw or do I/O.
//
// Random draws: one std::mt19937_64 stream per robot and purpose (sensing,
// communication), seeded from Scenario::seed and the robot's index through
// SplitMix64, with our own uniform ((x >> 11) 2^-53) and normal (Box-Muller)
// draws, a fixed number per frame or message, so a run does not depend on the
// order robots are evaluated in nor on which faults are on. mt19937_64 is
// specified bit for bit by the standard; the normal draws use std::log,
// std::sqrt, std::cos and std::sin, so they are bit-identical on one platform
// (glibc's libm) and may differ in the last bit across C libraries.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "lcform/core/drive.hpp"
#include "lcform/core/formation_controller.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/simulator.hpp"

namespace lcform {

/// What a fault did to a robot in one step (bit flags in RobotFrame::fault_flags).
enum FaultFlags : unsigned {
  kFaultNone = 0u,
  kFaultSensingNoise = 1u << 0,  // the laws saw a noisy pose of this robot
  kFaultSensingStale = 1u << 1,  // the laws saw a pose taken at an earlier step (camera rate, latency, lost frame)
  kFaultFrameLost = 1u << 2,     // this robot's camera frame of this step was lost
  kFaultCommandLost = 1u << 3,   // a leader's command did not reach this follower this step (held or estimated)
  kFaultActuation = 1u << 4,     // the wheels did not run the limited command (delay, dead band, saturation)
  kFaultDropped = 1u << 5,       // the robot has dropped out (stopped or left)
  kFaultFallback = 1u << 6,      // the follower runs its fallback law: it lost a leader
};

std::string_view to_string(DropoutMode mode);
std::string_view to_string(CommandLoss loss);

/// A seeded random stream: mt19937_64 with draws of our own.
class FaultRng {
 public:
  explicit FaultRng(std::uint64_t seed = 0) : engine_(seed) {}
  /// Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Two independent standard normal draws (Box-Muller; uses two uniforms).
  void normal_pair(double* a, double* b);

 private:
  std::mt19937_64 engine_;
};

/// SplitMix64 of `seed` mixed with `a` and `b`: the seed of one stream.
std::uint64_t fault_stream_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b);

/// A follower that lost a leader and what it does since.
struct FallbackEvent {
  int follower = -1;    // robot index
  int lost = -1;        // the leader that dropped out (the first one, if several)
  int leader = -1;      // the robot it keeps (l, psi) to now
  double time = 0.0;    // [s]
  double l = 0.0;       // set-point [m]: the start geometry (leader's centre to follower's head)
  double psi = 0.0;     // set-point [rad], wrapped
};

struct DropoutEvent {
  int robot = -1;
  double time = 0.0;    // [s] of the first step it was out
  DropoutMode mode = DropoutMode::stop;
};

class FaultModel {
 public:
  /// Sizes every buffer; makes the fallback laws when there are dropouts
  /// (the registry's separation_bearing; without it a follower that loses a leader stops).
  FaultModel(const Scenario& scenario, const StrategyRegistry& registry);
  ~FaultModel();
  FaultModel(const FaultModel&) = delete;
  FaultModel& operator=(const FaultModel&) = delete;

  // Step hooks, in the order the simulator calls them in phase 1.
  /// Dropouts due at this step, fallbacks, and every robot's sensed pose.
  void begin_step(std::int64_t step, std::span<const Pose> true_poses);
  const Pose& sensed(std::size_t robot) const { return sensed_[robot]; }
  /// Robot `robot` sent `limited` this step (its followers hear it through the communication faults).
  void command_sent(std::size_t robot, const Twist& limited);
  /// What follower `follower` (robot index) knows of leader robot `leader` this step.
  LeaderState leader_state(std::size_t follower, std::size_t leader);
  /// After the follower's own law (entry `k` of Scenario::followers, robot j):
  /// zero for a dropped robot, the fallback law's command after a lost leader.
  FormationOutput follower_command(std::size_t k, const FormationOutput& own);
  /// The wheels: delay, dead band, saturation (a dropped robot stands still).
  /// Sets rf.applied, rf.wheels and rf.fault_flags from rf.limited.
  void actuate(std::size_t robot, RobotFrame& rf);
  /// Removes robots that left from the probe's safety samples; returns whether any robot is in collision.
  bool remove_left_robots(StepFrame& frame, bool any_collision) const;

  bool dropped(std::size_t robot) const { return dropped_[robot] != 0; }
  unsigned flags(std::size_t robot) const { return flags_[robot]; }
  const std::vector<DropoutEvent>& dropout_events() const { return dropout_events_; }
  const std::vector<FallbackEvent>& fallback_events() const { return fallback_events_; }
  /// The follower's current fallback (index into fallback_events()), -1 if none.
  int active_fallback(std::size_t robot) const { return active_fallback_[robot]; }
  /// The fallback law's samples (l, psi) of robot `robot` this step.
  const ConstraintSample* fallback_samples(std::size_t robot) const { return &fallback_samples_[2 * robot]; }

  std::int64_t sensing_period_steps() const { return sensing_period_; }
  std::int64_t sensing_latency_steps() const { return sensing_latency_; }
  std::int64_t command_latency_steps() const { return command_latency_; }
  std::int64_t actuation_delay_steps() const { return actuation_delay_; }

 private:
  void update_fallbacks(double t);
  Twist estimate_twist(std::size_t robot) const;

  const Scenario& scenario_;
  FaultConfig config_;
  double dt_ = 0.01;
  std::size_t n_ = 0;
  std::int64_t step_ = 0;
  std::int64_t sensing_period_ = 1, sensing_latency_ = 0, command_latency_ = 0, actuation_delay_ = 0;
  bool sensing_on_ = false, communication_on_ = false, actuation_on_ = false;

  std::vector<FaultRng> sensing_rng_, communication_rng_;  // per robot
  std::vector<unsigned> flags_;
  // Sensing: the pose the laws see, the frames in flight (ring of latency + 1 per robot),
  // and the last two delivered frames with their capture steps (for command estimates).
  std::vector<Pose> sensed_;
  std::vector<Pose> frame_ring_;
  std::vector<std::int64_t> frame_ring_step_;  // capture step of a slot's frame, -1 when none (lost / no frame)
  std::vector<Pose> last_frame_, previous_frame_;
  std::vector<std::int64_t> last_frame_step_, previous_frame_step_;
  // Communication: each robot's sent commands (ring of latency + 1), and per
  // link (follower, leader) the last command received.
  std::vector<Twist> command_ring_;
  std::vector<Twist> link_last_;
  // Actuation: the wheel speeds in flight (ring of delay + 1 per robot).
  std::vector<WheelSpeeds> wheel_ring_;
  // Dropouts and fallbacks.
  std::vector<std::int64_t> dropout_step_;  // per robot, -1: never
  std::vector<char> dropped_, left_;
  std::vector<DropoutEvent> dropout_events_;
  std::vector<FallbackEvent> fallback_events_;
  std::vector<int> active_fallback_;                         // per robot
  std::vector<std::unique_ptr<FormationController>> fallback_law_;  // [follower robot * n + leader robot]
  std::vector<ConstraintSample> fallback_samples_;           // 2 per robot
  std::vector<double> fallback_l_, fallback_psi_;            // set-points per (follower, leader)
  bool any_left_ = false;
};

}  // namespace lcform
