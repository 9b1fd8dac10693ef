// What a run will hold and write, estimated from its scenario before it
// starts, so that the loader refuses a run above the output cap instead of
// the machine running out of memory or disk during it (README "Caps").
//
//   recording: robots x recorded frames x sizeof(RobotRow), plus the leader's
//              and the constraints' rows (Recorder, in memory);
//   set-up:    the buffers the simulator sizes at the start for faults in
//              the loop: room for a fallback event per follower and dropout
//              (robots x (robots + 1)), and with dropouts a fallback law per
//              robot pair (robots x robots); a fault strategy's own buffers
//              (delay lines of delay / dt steps) are not counted;
//   output:    the CSV files at a bounded width per row (12 significant
//              digits: at most 20 characters per number and its comma).
#pragma once

#include <algorithm>
#include <cstdint>

#include "lcform/core/recorder.hpp"
#include "lcform/core/scenario.hpp"

namespace lcform {

/// The default cap on a run's estimated memory and output [bytes] (4 GB;
/// `lcform run --max-output SIZE` raises it).
inline constexpr double kDefaultMaxOutputBytes = 4e9;

struct RunSizeEstimate {
  double recorded_frames = 0.0;  // frames the recorder keeps (every record_every-th step, and the last)
  double recording_bytes = 0.0;  // [bytes] in memory
  double setup_bytes = 0.0;      // [bytes] buffers sized at the start
  double output_bytes = 0.0;     // [bytes] of trajectory.csv, leader.csv, formation.csv and obstacles.csv
  double memory_bytes() const { return recording_bytes + setup_bytes; }
};

/// `constraints`: the number of formation constraints (rows of formation.csv
/// per frame); `dropouts`: whether a fault of the scenario drops robots out.
inline RunSizeEstimate estimate_run_size(const Scenario& sc, double constraints, bool dropouts = false) {
  const SimulationConfig& sim = sc.simulation;
  const double n = static_cast<double>(sc.robots.size());
  RunSizeEstimate e;
  const double steps = sim.dt > 0.0 ? sim.duration / sim.dt : 0.0;
  e.recorded_frames = steps / static_cast<double>(sim.record_every > 0 ? sim.record_every : 1) + 2.0;
  // One leader row per team, one obstacle row per moving obstacle (obstacles.csv).
  const double teams = static_cast<double>(std::max<std::size_t>(sc.teams.size(), 1));
  double moving = 0.0;
  double longest_name = 0.0;
  for (const Obstacle& o : sc.world.obstacles) {
    if (!o.motion) continue;
    moving += 1.0;
    longest_name = std::max(longest_name, static_cast<double>(o.name.size()) + 2.0);
  }
  e.recording_bytes = e.recorded_frames * (n * static_cast<double>(sizeof(RobotRow)) +
                                           teams * static_cast<double>(sizeof(LeaderRow)) +
                                           constraints * static_cast<double>(sizeof(ConstraintRow)) +
                                           moving * static_cast<double>(sizeof(ObstacleRow)));
  for (const RobotSpec& r : sc.robots) longest_name = std::max(longest_name, static_cast<double>(r.name.size()) + 2.0);
  for (const TeamConfig& t : sc.teams) longest_name = std::max(longest_name, static_cast<double>(t.name.size()) + 2.0);
  constexpr double kNumber = 20.0;  // "-1.23456789012e-300" and its comma
  e.output_bytes = e.recorded_frames * (n * (15.0 * kNumber + 4.0 * 2.0 + 2.0 * longest_name) +  // trajectory.csv
                                        teams * (10.0 * kNumber + 14.0 + 12.0 + longest_name) +  // leader.csv
                                        constraints * (3.0 * kNumber + 3.0 * longest_name + 4.0) +  // formation.csv
                                        moving * (4.0 * kNumber + longest_name));                 // obstacles.csv
  if (!sc.faults.empty()) {
    // The simulator's and the metrics' room for every fallback event.
    e.setup_bytes += n * (n + 1.0) * (sizeof(FallbackEvent) + 2.0 * 3.0 * sizeof(double));
    if (dropouts) e.setup_bytes += n * n * (sizeof(void*) + 2.0 * sizeof(double));  // a fallback law per pair
  }
  return e;
}

}  // namespace lcform
