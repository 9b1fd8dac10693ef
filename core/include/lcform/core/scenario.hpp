// A scenario: everything one run needs, fully resolved (every default filled
// in). Loaded from YAML by scenario_loader.hpp, written back by
// scenario_writer.hpp as scenario.resolved.yaml, which loads to the same value.
#pragma once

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
  /// End the run when the leader reaches the target (else it runs its whole
  /// duration; the status is still `reached`, with the first arrival time).
  /// The tuner's resolved scenarios say false: a fixed horizon.
  bool stop_at_target = true;
  /// Stuck: the leader's closest approach to the target has not improved by
  /// stuck_progress [m] within the last stuck_window [s]. 0 in either disables it.
  double stuck_window = 10.0;
  double stuck_progress = 0.05;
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
  /// Faults in the loop (`faults:`, README "Faults in the loop"), each a
  /// registered fault model with its options, in the file's order; none by default.
  std::vector<StrategyConfig> faults;
  std::string source;             // where it was loaded from (for messages)
};

}  // namespace lcform
