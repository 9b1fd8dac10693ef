// Running a comparison suite and writing its results: results.csv,
// report.md, benchmark.log (OMPL's benchmark log format) and the PNG plots,
// written into one folder completely or not at all.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/core/scenario.hpp"
#include "lcform/core/status.hpp"
#include "lcform/experiments/compare_families.hpp"
#include "lcform/experiments/compare_suite.hpp"

namespace lcform::experiments {

/// One position sample of a saved path.
struct PathSample {
  double t = 0.0;   // [s]
  int robot = 0;
  double x = 0.0;   // [m]
  double y = 0.0;   // [m]
};

/// The figures of one episode (one method on one family seed): a row of results.csv.
struct EpisodeResult {
  int method = 0;                    // index into Suite::methods
  int family = 0;                    // index into Suite::families
  int seed_index = 0;
  std::uint64_t seed = 0;            // the episode seed (scenario seed, planner seed)
  RunStatus status = RunStatus::invalid;
  std::string reason;
  std::optional<double> time_to_target;   // [s]
  double end_time = 0.0;             // [s]
  std::int64_t steps = 0;
  int obstacles = 0;
  double path_length = 0.0;          // the leader's [m]
  double min_obstacle_clearance = 0.0;  // any robot's footprint to any obstacle, signed [m]
  double min_robot_clearance = 0.0;     // footprint to footprint, signed [m]
  std::int64_t collision_steps = 0;  // frames with any robot in collision
  bool safety_from_probe = false;    // clearances from the FCL safety probe (else from disc footprints)
  double rms_formation_error = 0.0;  // distance constraints after settling [m]
  double max_formation_error = 0.0;  // [m]
  double max_bearing_error = 0.0;    // bearing constraints after settling [deg]
  double rms_tracking_error = 0.0;   // leader position error after settling [m]
  // Timing: the only figures that depend on the machine and on --jobs.
  double planning_time = 0.0;        // [s]
  double mean_step_time = 0.0;       // [s]
  double max_step_time = 0.0;        // [s]
  double wall_time = 0.0;            // [s]
  std::vector<PathSample> path;      // saved for the first plot_seeds seeds only
  std::string trajectory_hash;       // RunResult::trajectory_hash: bit-identical runs have equal hashes

  bool reached() const { return status == RunStatus::reached; }
};

/// The scenario of one episode: the base, the suite's overrides, the family's
/// world, the method's reference and overrides, and the episode seed.
/// Throws ScenarioError when it does not load.
Scenario episode_scenario(const Suite& suite, int method, const FamilyWorld& world, std::uint64_t seed,
                          const StrategyRegistry& registry, const std::string& label);

/// Runs one episode; a scenario that does not load gives status invalid with the reason.
EpisodeResult run_episode(const Suite& suite, int method, int family, int seed_index, const FamilyWorld& world,
                          const StrategyRegistry& registry);

struct SuiteResults {
  /// Every episode, ordered method, family, seed index: the same whatever the worker count.
  std::vector<EpisodeResult> episodes;
  std::vector<std::vector<FamilyWorld>> worlds;  // [family][seed index]
  double wall_time = 0.0;            // [s] of the whole suite
  int jobs = 1;
};

/// Called after each finished episode with (done, total), from any worker
/// thread but never by two at once.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

/// Runs every episode on `jobs` worker threads (0: every core).
SuiteResults run_suite(const Suite& suite, const StrategyRegistry& registry, int jobs,
                       const ProgressCallback& progress = {});

/// A progress bar with ETA on stderr when it is a terminal, else a line per ~10%.
ProgressCallback stderr_progress(const std::string& label);

// The outputs, as text.
std::string results_csv(const Suite& suite, const SuiteResults& results);
std::string report_markdown(const Suite& suite, const SuiteResults& results);
std::string benchmark_log(const Suite& suite, const SuiteResults& results);
/// The world of one family seed as JSON (obstacles, start, target), for the path overlay.
std::string world_json(const FamilyWorld& world);

/// The columns of results.csv whose values depend on the machine and on --jobs.
const std::vector<std::string>& timing_columns();

struct CompareWriteOptions {
  bool figures = true;  // draw the PNG plots (needs /usr/bin/python3 with matplotlib)
};

/// Writes results.csv, report.md, benchmark.log, paths/ (worlds and paths of the first plot_seeds seeds)
/// and the plots into `dir` through a staging folder: `dir` holds a complete
/// set or is left as it was. Throws std::runtime_error naming what failed.
void write_compare(const std::filesystem::path& dir, const Suite& suite, const SuiteResults& results,
                   const CompareWriteOptions& options);

/// Draws the plots of a compare output folder into it (experiments/plot/plot_compare.py).
void draw_compare_figures(const std::filesystem::path& dir);

}  // namespace lcform::experiments
