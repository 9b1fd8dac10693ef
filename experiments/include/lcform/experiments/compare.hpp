// Running a comparison suite and writing its results: results.csv,
// formation_errors.csv, stats.csv, report.md, tables.tex, benchmark.log
// (OMPL's benchmark log format) and the plots, written into one folder
// completely or not at all. Every output but the timing columns is a pure
// function of the episodes' results in episode order (and the suite).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <ostream>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/recorder.hpp"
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

/// Path quality of one run, from its recorded frames (episode_metrics.cpp;
/// definitions and units in experiments/suites/README.md). The leader's
/// figures use its applied command (v, omega) and its recorded poses;
/// danger_time_share looks at every robot. Absent when not measured (no
/// moving frame, too few frames, zero length).
struct PathQuality {
  std::optional<double> max_curvature;      // max |omega| / |v| over moving frames [1/m]
  std::optional<double> mean_curvature;     // sum |omega| / sum |v| over moving frames (arc-length mean) [1/m]
  std::optional<double> angle_over_length;  // sum |heading change| / path length [rad/m]
  std::optional<double> cusps;              // reversals of the direction of travel (sign changes of v)
  std::optional<double> rms_accel;          // RMS of dv/dt [m/s^2]
  std::optional<double> rms_angular_accel;  // RMS of d omega/dt [rad/s^2]
  std::optional<double> rms_jerk;           // RMS of d^2 v/dt^2 [m/s^3]
  std::optional<double> danger_time_share;  // share of frames with any robot closer than safety_distance [0, 1]
};

/// Below this |v| [m/s] a frame does not count as moving (curvature, cusps): a
/// robot slower than 1 cm/s is taken as turning on the spot.
inline constexpr double kMovingSpeed = 0.01;

/// The path quality of a recorded run; `safety_distance` [m] bounds the danger zone.
PathQuality path_quality(const Recorder& recorder, double safety_distance);

/// One formation constraint's error after settling (formation_errors.csv).
struct ConstraintError {
  std::string follower;       // robot names
  std::string leader;
  ConstraintKind kind = ConstraintKind::distance;
  double setpoint = 0.0;      // [m] for a distance, [deg] for a bearing
  double rms_error = 0.0;     // [mm] for a distance, [deg] for a bearing
  double max_error = 0.0;     // absolute [mm] / [deg]
  double final_error = 0.0;   // signed [mm] / [deg]
};

/// The figures of one episode (one method on one family seed): a row of
/// results.csv. A figure that was not measured is absent: every metric of an
/// episode that did not run (world_invalid; invalid or no_path: the scenario
/// or the method's set-up refused it) and a time to target not reached.
struct EpisodeResult {
  int method = 0;                    // index into Suite::methods
  int family = 0;                    // index into Suite::families
  int seed_index = 0;
  std::uint64_t seed = 0;            // the episode seed (scenario seed, planner seed)
  int world_attempt = 0;             // the draw of the world that was used (0: the first)
  bool world_invalid = false;        // no possible world within the suite's redraws: excluded from every denominator
  RunStatus status = RunStatus::invalid;
  std::string reason;
  std::optional<double> time_to_target;   // [s]
  std::optional<double> end_time;         // [s]
  std::optional<std::int64_t> steps;
  int obstacles = 0;
  std::optional<double> path_length;             // the leader's [m]
  std::optional<double> min_obstacle_clearance;  // any robot's footprint to any obstacle, signed [m]
  std::optional<double> min_robot_clearance;     // footprint to footprint, signed [m]
  std::optional<std::int64_t> collision_steps;   // frames with any robot in collision
  bool safety_from_probe = false;    // clearances from the FCL safety probe (else from disc footprints)
  std::optional<double> rms_formation_error_mm;  // distance constraints after settling [mm]
  std::optional<double> max_formation_error_mm;  // [mm]
  std::optional<double> max_bearing_error_deg;   // bearing constraints after settling [deg]
  std::optional<double> rms_tracking_error;      // leader position error after settling [m]
  PathQuality quality;
  std::vector<ConstraintError> formation_errors;  // per follower and constraint
  std::optional<double> first_collision_time;     // [s]
  int first_collision_robot = -1;
  std::optional<Vec2> first_collision_position;   // that robot's centre then [m]
  std::optional<Vec2> end_position;               // the leader's at the end [m]
  // Timing: the only figures that depend on the machine and on --jobs.
  std::optional<double> planning_time;   // [s]
  std::optional<double> mean_step_time;  // [s]
  std::optional<double> p99_step_time;   // [s]
  std::optional<double> max_step_time;   // [s]
  std::optional<double> wall_time;       // [s]
  std::vector<PathSample> path;      // saved for the first plot_seeds seeds only
  std::string trajectory_hash;       // RunResult::trajectory_hash: bit-identical runs have equal hashes

  bool reached() const { return !world_invalid && status == RunStatus::reached; }
  /// The run went ahead, so its figures were measured.
  bool ran() const { return !world_invalid && status != RunStatus::invalid && status != RunStatus::no_path; }
  /// "world_invalid" or the run status.
  std::string status_text() const;
  /// Ended by the suite's episode_timeout (status timeout, reason
  /// kWallClockLimit): a machine-dependent row.
  bool wall_clock_limited() const;
};

/// The reason of an episode that the suite's episode_timeout ended (Simulator::set_deadline).
inline constexpr const char* kWallClockLimit = "wall-clock limit";

/// The scenario of one episode: the world's scenario (the base, the suite's
/// overrides and the family's world; or a fixed or perturbed family's own
/// scenario), then the method's reference and overrides, and the episode
/// seed. Throws ScenarioError when it does not load (the method's refusal).
/// `check_reference` false leaves out the generator's own set-up check (the
/// suite loader's check of the methods' options).
Scenario episode_scenario(const Suite& suite, int method, const FamilyWorld& world, std::uint64_t seed,
                          const StrategyRegistry& registry, const std::string& label, bool check_reference = true);

/// The label of an episode's scenario in messages.
std::string episode_label(const Suite& suite, int family, int seed_index, const FamilyWorld& world);

/// Runs one episode on its checked world (episode_world); a world marked
/// invalid gives world_invalid, a scenario that does not load status invalid
/// with the reason.
EpisodeResult run_episode(const Suite& suite, int method, int family, int seed_index, const FamilyWorld& world,
                          const StrategyRegistry& registry);

struct SuiteResults {
  /// Every episode, ordered method, family, seed index: the same whatever the worker count.
  std::vector<EpisodeResult> episodes;
  /// [family][seed index]; rebuilt from rows (merge, the journal) they hold
  /// only what the report reads: valid, attempt and invalid_reason.
  std::vector<std::vector<FamilyWorld>> worlds;
  /// paths/: file name -> text (the worlds and the saved paths of the first
  /// plot_seeds seeds of each family).
  std::map<std::string, std::string> path_files;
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

// The outputs, as text, and written to a stream (a suite of 10^5 episodes
// is written as it is formatted, not held as text).
std::string results_csv(const Suite& suite, const SuiteResults& results);
std::string report_markdown(const Suite& suite, const SuiteResults& results);
std::string benchmark_log(const Suite& suite, const SuiteResults& results);
void write_results_csv(std::ostream& out, const Suite& suite, const SuiteResults& results);
void write_formation_errors_csv(std::ostream& out, const Suite& suite, const SuiteResults& results);
void write_report_markdown(std::ostream& out, const Suite& suite, const SuiteResults& results);
void write_benchmark_log(std::ostream& out, const Suite& suite, const SuiteResults& results);
/// The world of one family seed as JSON (obstacles, start, target), for the path overlay.
std::string world_json(const FamilyWorld& world);

/// formation_errors.csv: one row per episode, follower and constraint.
std::string formation_errors_csv(const Suite& suite, const SuiteResults& results);
/// stats.csv, and the paired tests as LaTeX (booktabs) tables.
std::string stats_csv(const Suite& suite, const SuiteResults& results);
std::string tables_tex(const Suite& suite, const SuiteResults& results);

/// The columns of results.csv whose values depend on the machine and on --jobs.
const std::vector<std::string>& timing_columns();

/// The command that reruns one episode into its own run folder.
std::string episode_command(const Suite& suite, int method, int family, int seed_index);

struct CompareWriteOptions {
  bool figures = true;          // draw the plots (needs /usr/bin/python3 with matplotlib)
  std::string format = "png";   // png, pdf or svg
};

/// Writes results.csv, report.md, benchmark.log, paths/ (worlds and paths of the first plot_seeds seeds)
/// and the plots into `dir` through a staging folder: `dir` holds a complete
/// set or is left as it was. Throws std::runtime_error naming what failed.
void write_compare(const std::filesystem::path& dir, const Suite& suite, const SuiteResults& results,
                   const CompareWriteOptions& options);

/// Writes every output file but the plots into an existing `folder` (no
/// staging): results.csv, formation_errors.csv, stats.csv, report.md,
/// tables.tex, benchmark.log and paths/. Throws std::runtime_error.
void write_compare_files(const std::filesystem::path& folder, const Suite& suite, const SuiteResults& results);

/// Draws the plots of a compare output folder into it (experiments/plot/plot_compare.py).
void draw_compare_figures(const std::filesystem::path& dir, const std::string& format = "png");

}  // namespace lcform::experiments
