// One run of a scenario, in memory (simulate), and its files on disk
// (write_run): trajectory.csv, leader.csv, formation.csv, summary.json,
// scenario.resolved.yaml and the PNG figures, written completely or not at all.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "lcform/core/recorder.hpp"
#include "lcform/core/run_summary.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/simulator.hpp"

namespace lcform::experiments {

struct RunResult {
  std::unique_ptr<Simulator> simulator;  // the finished run (scenario, labels, setup)
  std::unique_ptr<Recorder> recorder;
  RunSummary summary;
  std::string resolved_yaml;             // scenario.resolved.yaml
  std::string scenario_hash;             // FNV-1a of resolved_yaml
  std::string trajectory_hash;           // trajectory_hash(*recorder)
};

/// FNV-1a 64 (16 hex digits) over the IEEE-754 bit patterns, as little-endian
/// bytes, of every recorded robot row in order (step by step, robots in
/// order): t, x, y, theta (the true pose) and v, omega (the applied command).
/// Equal hashes mean bit-identical trajectories; timing plays no part.
std::string trajectory_hash(const Recorder& recorder);

/// Runs the scenario to its end, recording every step in memory.
RunResult simulate(const Scenario& scenario, const StrategyRegistry& registry);

struct WriteOptions {
  bool figures = true;  // draw the PNG figures (needs python3 with matplotlib)
};

/// Writes every output of `run` into `dir`: first into a staging folder next
/// to it, then moved into place, so that `dir` holds a complete run or is left
/// as it was. Throws std::runtime_error naming what failed.
void write_run(const std::filesystem::path& dir, const RunResult& run, const WriteOptions& options);

/// Draws the figures of the run in `run_dir` into `run_dir` (lcform plot).
/// Throws std::runtime_error if the plotting script fails.
void draw_figures(const std::filesystem::path& run_dir);

/// The summary as JSON text (summary.json).
std::string summary_json(const RunResult& run);

}  // namespace lcform::experiments
