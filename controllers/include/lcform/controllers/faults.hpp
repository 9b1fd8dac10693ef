// The built-in faults in the loop (README "Faults in the loop";
// docs/equations.md section 9), each a FaultModel_<T> strategy
// (core/include/lcform/core/fault_model.hpp) written on the scalar template:
//
//   sensing        one camera frame per robot every 1/rate s: the pose plus
//                  Gaussian noise, lost with drop_probability, delivered
//                  `latency` later; the laws see the latest delivered frame
//   communication  a follower hears each leader's command `latency` late; a
//                  lost message is held or estimated from sensed poses
//   actuation      the wheels run the limited command `delay` late, through
//                  a dead band and a per-wheel clamp
//   dropouts       followers that stop (or leave) at set times
//
// Delays and rates are whole steps (rounded); every buffer is sized in
// setup. Random streams (fault_model.hpp): sensing uses purpose 1,
// communication purpose 2, one stream per robot; the sensing of moving
// obstacles purpose 3, one stream per moving obstacle.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lcform/core/fault_model.hpp"
#include "lcform/core/params.hpp"
#include "lcform/core/registry.hpp"

namespace lcform::controllers {

template <class T>
class SensingFault final : public FaultModel_<T> {
 public:
  struct Options {
    std::vector<double> pose_noise_std{0.0, 0.0, 0.0};  // Gaussian std of x, y [m] and theta [rad]
    double rate = 0.0;              // camera frames per second [Hz]; 0: a frame every step
    double latency = 0.0;           // a frame reaches the laws this long after it was taken [s]
    double drop_probability = 0.0;  // each frame is lost with this probability
  };
  static const ParamTable<Options>& param_table();
  static void check(const Options& o, const StrategyCheckContext& c, std::vector<StrategyProblem>* problems);

  explicit SensingFault(Options options) : o_(std::move(options)) {}
  void setup(const FaultContext& context) override;
  void sense(std::size_t robot, std::int64_t step, const Pose_<T>& truth, Pose_<T>& seen, SenseResult& result) override;
  /// The same camera for the moving obstacles (position noise, rate, latency,
  /// lost frames; the velocity travels with its frame, without noise), from
  /// streams of their own so that the robots' draws do not change.
  void sense_obstacle(std::size_t index, std::int64_t step, ObstacleObservation& seen, SenseResult& result) override;

 private:
  bool active() const;
  Options o_;
  bool noisy_ = false;
  std::int64_t period_ = 1, latency_ = 0;
  std::vector<FaultRng> rng_;               // per robot
  std::vector<Pose_<T>> ring_;              // frames in flight, latency + 1 per robot
  std::vector<std::int64_t> ring_step_;     // capture step of a slot's frame, -1 when none
  std::vector<Pose_<T>> held_;              // the pose the laws see between frames, per robot
  std::vector<char> delivered_;             // per robot: a frame has reached the laws
  // Moving obstacles: as the robots' buffers, per moving obstacle.
  std::vector<FaultRng> obstacle_rng_;
  std::vector<ObstacleObservation> obstacle_ring_;
  std::vector<std::int64_t> obstacle_ring_step_;
  std::vector<ObstacleObservation> obstacle_held_;
};

template <class T>
class CommunicationFault final : public FaultModel_<T> {
 public:
  struct Options {
    double latency = 0.0;           // a leader's command reaches its followers this long after it was sent [s]
    double drop_probability = 0.0;  // each message (leader -> follower, per step) is lost with this probability
    std::string on_loss = "hold";   // hold the last command received, or estimate it from sensed poses
  };
  static const ParamTable<Options>& param_table();
  static void check(const Options& o, const StrategyCheckContext& c, std::vector<StrategyProblem>* problems);

  explicit CommunicationFault(Options options) : o_(std::move(options)) {}
  void setup(const FaultContext& context) override;
  void sent(std::size_t robot, std::int64_t step, const Twist_<T>& command) override;
  unsigned hear(std::size_t follower, std::size_t leader, std::int64_t step, const SensedHistory_<T>& sensed,
                Twist_<T>& heard) override;

 private:
  Options o_;
  bool active_ = false, estimate_ = false;
  double dt_ = 0.01;
  std::size_t n_ = 0;
  std::int64_t latency_ = 0;
  std::vector<FaultRng> rng_;       // per follower
  std::vector<Twist_<T>> ring_;     // sent commands, latency + 1 per robot
  std::vector<Twist_<T>> last_;     // per link (follower, leader): the last command received
};

template <class T>
class ActuationFault final : public FaultModel_<T> {
 public:
  struct Options {
    double wheel_speed_max = 0.0;  // each wheel clamped to +-this [m/s]; 0: no clamp
    double dead_band = 0.0;        // a wheel asked for less than this does not turn [m/s]
    double delay = 0.0;            // the wheels run a command this long after it was sent [s]
  };
  static const ParamTable<Options>& param_table();
  static void check(const Options& o, const StrategyCheckContext& c, std::vector<StrategyProblem>* problems);

  explicit ActuationFault(Options options) : o_(options) {}
  void setup(const FaultContext& context) override;
  unsigned actuate(std::size_t robot, std::int64_t step, WheelSpeeds_<T>& wheels) override;

 private:
  Options o_;
  bool active_ = false;
  std::int64_t delay_ = 0;
  std::vector<WheelSpeeds_<T>> ring_;  // wheel speeds in flight, delay + 1 per robot
};

template <class T>
class DropoutFault final : public FaultModel_<T> {
 public:
  struct Dropout {
    std::string robot;           // a follower's name
    double time = 0.0;           // from the first step at or after this [s]
    std::string mode = "stop";   // stop: stands still (still an obstacle); leave: leaves the world
  };
  struct Options {
    std::vector<Dropout> dropouts;  // at most one per robot
  };
  static const ParamTable<Dropout>& dropout_table();
  static const ParamTable<Options>& param_table();
  static void check(const Options& o, const StrategyCheckContext& c, std::vector<StrategyProblem>* problems);

  explicit DropoutFault(Options options) : o_(std::move(options)) {}
  void setup(const FaultContext& context) override;
  Availability availability(std::size_t robot, std::int64_t step) const override;
  bool has_dropouts() const override { return !o_.dropouts.empty(); }

 private:
  Options o_;
  std::vector<std::int64_t> step_;   // per robot: the first step out, -1: never
  std::vector<Availability> mode_;   // per robot
};

/// Registers "sensing", "communication", "actuation" and "dropouts" in registry.faults.
void register_faults(StrategyRegistry& registry);

}  // namespace lcform::controllers
