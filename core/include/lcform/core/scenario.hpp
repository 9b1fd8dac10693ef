// A scenario: everything one run needs, fully resolved (every default filled
// in). Loaded from YAML by scenario_loader.hpp, written back by
// scenario_writer.hpp as scenario.resolved.yaml, which loads to the same value.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/robot.hpp"
#include "lcform/core/unicycle.hpp"
#include "lcform/core/world.hpp"

namespace lcform {

/// A strategy chosen by its registered `type:` name, with its parameter values.
struct StrategyConfig {
  std::string type;
  ParamValues params;  // complete: every declared parameter, defaults filled in
};

/// One follower of the formation graph: robot index, its leaders (indices of
/// robots that come before it) and the law that keeps its constraints.
struct FollowerConfig {
  int robot = -1;
  std::vector<int> leaders;
  StrategyConfig law;
};

struct SimulationConfig {
  double dt = 0.01;              // control period and integration step [s]
  double duration = 120.0;       // longest run [s]; reaching the target ends it earlier
  Integrator integrator = Integrator::rk4;
  int record_every = 1;          // record every n-th step
  double settling_time = 2.0;    // [s] formation and tracking metrics are taken after this
  bool stop_on_collision = false;  // end the run at its first collision (else it goes on, marked)
  /// Stuck: the leader's closest approach to the target has not improved by
  /// stuck_progress [m] within the last stuck_window [s]. 0 in either disables it.
  double stuck_window = 10.0;
  double stuck_progress = 0.05;
};

/// Faults in the loop (scenario key `faults:`, README "Faults"); all off by
/// default. Applied by FaultModel (faults.hpp) inside the simulator's step.
struct SensingFaults {
  std::array<double, 3> pose_noise_std{0.0, 0.0, 0.0};  // Gaussian std of x, y [m] and theta [rad]
  double rate = 0.0;              // camera frames per second [Hz]; 0: a frame every step
  double latency = 0.0;           // a frame reaches the laws this long after it was taken [s]
  double drop_probability = 0.0;  // each frame is lost with this probability
  bool any() const {
    return pose_noise_std[0] > 0.0 || pose_noise_std[1] > 0.0 || pose_noise_std[2] > 0.0 || rate > 0.0 ||
           latency > 0.0 || drop_probability > 0.0;
  }
};

struct ActuationFaults {
  double wheel_speed_max = std::numeric_limits<double>::infinity();  // each wheel clamped to +-this [m/s]
  double dead_band = 0.0;         // a wheel asked for less than this does not turn [m/s]
  double delay = 0.0;             // the wheels run a command this long after it was sent [s]
  bool any() const { return wheel_speed_max < std::numeric_limits<double>::infinity() || dead_band > 0.0 || delay > 0.0; }
};

enum class CommandLoss : std::uint8_t { hold, estimate };

struct CommunicationFaults {
  double latency = 0.0;           // a leader's command reaches its followers this long after it was sent [s]
  double drop_probability = 0.0;  // each message (leader -> follower, per step) is lost with this probability
  CommandLoss on_loss = CommandLoss::hold;  // no message this step: hold the last, or estimate from sensed poses
  bool any() const { return latency > 0.0 || drop_probability > 0.0; }
};

enum class DropoutMode : std::uint8_t { stop, leave };

struct Dropout {
  int robot = -1;                 // a follower (never robots[0])
  double time = 0.0;              // from the first step at or after this [s]
  DropoutMode mode = DropoutMode::stop;
};

struct FaultConfig {
  SensingFaults sensing;
  ActuationFaults actuation;
  CommunicationFaults communication;
  std::vector<Dropout> dropouts;  // at most one per robot
  bool any() const { return sensing.any() || actuation.any() || communication.any() || !dropouts.empty(); }
};

struct Scenario {
  std::string name;
  std::string description;
  std::uint64_t seed = 1;         // every random choice of a run flows from it
  SimulationConfig simulation;
  World world;
  std::vector<RobotSpec> robots;  // robots[0] is the leader
  StrategyConfig reference;       // the leader's reference generator
  StrategyConfig tracking;        // the leader's tracking controller
  std::vector<FollowerConfig> followers;  // in robot order: robots[1..]
  FaultConfig faults;             // all off unless the file's `faults:` sets them
  std::string source;             // where it was loaded from (for messages)
};

}  // namespace lcform
