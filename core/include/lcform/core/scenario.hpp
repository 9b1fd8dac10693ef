// A scenario: everything one run needs, fully resolved (every default filled
// in). Loaded from YAML by scenario_loader.hpp, written back by
// scenario_writer.hpp as scenario.resolved.yaml, which loads to the same value.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/follower_config.hpp"
#include "lcform/core/formation_schedule.hpp"
#include "lcform/core/params.hpp"
#include "lcform/core/robot.hpp"
#include "lcform/core/strategy_config.hpp"
#include "lcform/core/unicycle.hpp"
#include "lcform/core/world.hpp"

namespace lcform {

/// One formation (a team; README "Several formations"): its robots, the
/// leader's reference and tracking law, the follower graph and its target.
/// A file without `teams:` is one team holding every robot. Robot indices
/// are global (into Scenario::robots): a team's robots are contiguous there,
/// teams in file order, and the first of a team's robots leads it. Every
/// other team's robots are moving obstacles to a team's generator and
/// filters (and to the safety monitor).
struct TeamConfig {
  std::string name;
  int first_robot = 0;   // the team's leader
  int num_robots = 0;    // robots first_robot .. first_robot + num_robots - 1
  StrategyConfig reference;  // the leader's reference generator
  StrategyConfig tracking;   // the leader's tracking controller
  std::vector<FollowerConfig> followers;  // one per robot after the leader, in robot order
  std::optional<Vec2> target;             // where the leader is sent; absent: the team only tracks its reference
  double arrival_radius = 0.05;           // [m] leader centre within this of the target: reached
  /// `formation_schedule:` changes of set-points or graph during the run, in file order (formation_schedule.hpp).
  std::vector<FormationChange> schedule;

  int leader() const { return first_robot; }
  bool contains(int robot) const { return robot >= first_robot && robot < first_robot + num_robots; }
};

struct SimulationConfig {
  double dt = 0.01;              // control period and integration step [s]
  double duration = 120.0;       // longest run [s]; reaching the target ends it earlier
  Integrator integrator = Integrator::rk4;
  int record_every = 1;          // record every n-th step
  double settling_time = 2.0;    // [s] formation and tracking metrics are taken after this
  /// [s] string stability's peaks are taken from this time (string_stability.hpp); absent: the settling time.
  std::optional<double> string_stability_from;
  bool stop_on_collision = false;  // end the run at its first collision (else it goes on, marked)
  /// End the run when the leader reaches the target (else it runs its whole
  /// duration; the status is still `reached`, with the first arrival time).
  /// The tuner's resolved scenarios say false: a fixed horizon.
  bool stop_at_target = true;
  /// Stuck: the leader's closest approach to the target has not improved by
  /// stuck_progress [m] within the last stuck_window [s]. 0 in either disables it.
  double stuck_window = 10.0;
  double stuck_progress = 0.05;

  /// When string stability's peaks start [s]: string_stability_from, else the settling time.
  double string_stability_start() const { return string_stability_from.value_or(settling_time); }
};

struct Scenario {
  std::string name;
  std::string description;
  std::uint64_t seed = 1;         // every random choice of a run flows from it
  SimulationConfig simulation;
  World world;
  /// Every robot of every team, team by team; robots[0] leads the first team.
  std::vector<RobotSpec> robots;
  /// The formations, at least one. With one team, World::target and
  /// World::arrival_radius are that team's; with several they are unset
  /// (each team has its own) and the file gives `teams:`.
  std::vector<TeamConfig> teams;
  /// Faults in the loop (`faults:`, README "Faults in the loop"), each a
  /// registered fault model with its options, in the file's order; none by default.
  std::vector<StrategyConfig> faults;
  std::string source;             // where it was loaded from (for messages)

  /// The team robot `robot` belongs to (-1 if none).
  int team_of(int robot) const;
  /// The follower entry of robot `robot` in its team (nullptr for a leader).
  const FollowerConfig* follower_of(int robot) const;
};

}  // namespace lcform
