// Physical checks of a scenario whose keys, types and ranges are sound: the
// geometry of the formation's set-points, the start (footprints, obstacles,
// target), the gains against the time step of the sampled loop, and the
// reference generator's own set-up. Private to lcform_core; called by the
// scenario loader, which records every problem in its YamlReader.
#pragma once

#include <string>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/core/yaml_reader.hpp"

namespace lcform::detail {

/// What the checks know of one team's file keys.
struct TeamCheck {
  bool preset = false;                   // its formation is a preset
  std::string preset_key;                // where: `formation` or `teams[k].formation`
  std::vector<ParamInfo> preset_params;  // the preset's declared parameters (empty without a preset)
  ParamValues preset_values;             // and their values
  std::string leader_key;                // `leader` or `teams[k].leader` (a team's own, else the default)
  std::string target_key;                // `world.target` or `teams[k].target`
};

/// What the checks need beyond the Scenario: where each robot's law, pose
/// and safety filter were written (so that a message names the key to
/// change) and which robots are placed on their set-points.
struct CheckContext {
  const StrategyRegistry* registry = nullptr;
  /// Per robot: the key of its law, e.g. `formation.followers[2].law`; for a
  /// preset its formation's key; empty for a team's leader.
  std::vector<std::string> law_key;
  /// Per team, per follower entry in the order read: the key of its law.
  std::vector<std::vector<std::string>> team_law_key;
  std::vector<TeamCheck> teams;          // per team
  std::vector<bool> on_setpoints;        // per robot: `pose: setpoints`
  std::vector<std::string> robot_key;    // per robot: `robots[i]` or `teams[k].robots[i]`
  std::vector<std::string> filter_key;   // per robot: where its safety filter is given (empty: none)
};

/// Set-points no geometry can meet, whatever the start: l-l distances that
/// no placement of the head points meets given the leaders' own set-points
/// and d, and distance set-points that put two footprints on top of each
/// other for every heading. Run before the followers are placed.
void check_setpoint_geometry(YamlReader& r, const Scenario& sc, const CheckContext& ctx);

/// Displacement set-points (a consensus law's offsets: constraints dx, dy to
/// a neighbour, p_follower - p_neighbour between head points) that no
/// formation meets: placed along a spanning tree of each team's displacement
/// graph, every other edge must close (around every cycle the offsets sum to
/// zero; two neighbours that keep offsets to each other keep opposite ones).
/// The offsets are compared as given, in one frame: a team whose laws state
/// them in different frames is compared as at a leader's heading of 0. An
/// inconsistency goes to `warnings` (if given), naming the edge that does not
/// close and by how much: the run is well defined (the law settles where the
/// sum of the squared displacement errors is least) but its errors cannot
/// reach zero.
void check_displacement_consistency(YamlReader& r, const Scenario& sc, const CheckContext& ctx,
                                    std::vector<ScenarioIssue>* warnings);

/// The start, after placement: robots overlapping or touching obstacles or
/// each other (a clearance of at most kTouchingClearance), the target inside
/// an obstacle. Two robots closer than kSafetyMargin, footprint to
/// footprint, go to `warnings` (if given), naming both and the clearance.
void check_start(YamlReader& r, const Scenario& sc, const CheckContext& ctx, std::vector<ScenarioIssue>* warnings);

/// Gains against the time step: every decay rate k [1/s] (declared with the
/// role kRoleDecayRate: the formation laws' k_l, k_psi, k_a, k_b, a preset's
/// k_l, k_psi, Kanayama's k1) needs k dt <= 1, the sampled loop's dead-beat limit.
void check_gains(YamlReader& r, const Scenario& sc, const CheckContext& ctx);

/// Every decay rate [1/s] among `params` (declared with kRoleDecayRate; values `values`) against dt, at `key`.
void check_rates(YamlReader& r, const std::string& key, const std::vector<ParamInfo>& params, const ParamValues& values,
                 double dt);

/// Calls the set-up of a reactive generator that can fail (the limit cycle:
/// target inside an r_v circle) on the run's PlanningProblem and turns a
/// failure into an infeasible issue at `leader.reference`; so is an
/// avoidance radius (r_v) not larger than its obstacle, and one that leaves
/// less than the formation's radius beside it goes to `warnings` (if given).
void check_reference_setup(YamlReader& r, const Scenario& sc, const CheckContext& ctx,
                           std::vector<ScenarioIssue>* warnings);

}  // namespace lcform::detail
