// A tuning file (`lcform tune TUNE.yaml`), read into option structs with
// commented defaults and IsValid(std::string*) as Ceres' options have. The
// format is documented in experiments/tuning/README.md; errors name the
// file, the key, the kind and the reason (lcform::ScenarioError), as
// scenario errors do.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/scenario_error.hpp"
#include "lcform/core/scenario_io.hpp"

namespace lcform::tuning {

/// The terms of the cost. Each term's raw value is a sum over the set's
/// scenarios of a time mean of squared errors (per-step terms: residual
/// sqrt(w / N) e over the N steps of the horizon), so a weight means the same
/// at any dt and horizon. The optimised cost normalises each term by its
/// scale (its unweighted value at the initial gains on the training set, or
/// the user's `cost.scales`), so that the weights mean what they say: at the
/// initial gains, term t contributes w_t to the normalised training cost.
enum class CostTerm {
  tracking,           // leader's position error e1, e2 [m] (docs/equations.md section 2)
  formation,          // every constraint's error: l [m], psi [rad] times the pair's l_d [m]
  effort,             // wheel speeds of the applied commands [m/s]
  limit_violation,    // commanded wheel speed, |v|, r |omega| above their limits [m/s]
  clearance_barrier,  // safety_distance - clearance to each obstacle, where positive [m]
  time_to_target,     // the leader's interpolated arrival time [s] (one residual per run)
  trajectory_fit,     // every robot's position against a run with given overrides [m]
};
inline constexpr int kNumCostTerms = 7;
const char* to_string(CostTerm term);

struct CostWeights {
  double tracking = 1.0;            // [1/m^2]
  double formation = 1.0;           // [1/m^2]
  double effort = 0.0;              // [s^2/m^2]
  double limit_violation = 0.0;     // [s^2/m^2]
  double clearance_barrier = 0.0;   // [1/m^2]
  double safety_distance = 0.1;     // [m] clearance below this is penalised (and COBYLA's bound)
  double time_to_target = 0.0;      // [1/s^2]
  double trajectory_fit = 0.0;      // [1/m^2]
  std::vector<Override> fit_set;    // the overrides of the run the fit term pulls towards
  /// A stated scale per term (unweighted, in the term's unit squared), in place
  /// of its value at the initial gains; a term that is zero at the initial
  /// gains needs one. <= 0: not given.
  std::array<double, kNumCostTerms> scales{};

  double weight(CostTerm term) const;
  bool IsValid(std::string* error) const;
};

/// One tuned value: one or more scenario keys (as `--set` takes them, robots
/// and followers by name) that take it together, with bounds in the keys' unit.
struct ParameterSpec {
  std::vector<std::string> keys;  // e.g. leader.tracking.k1; formation.followers[r4].law.k_l
  double min = 0.0;
  double max = 0.0;
  std::optional<double> initial;  // default: the value in the first training scenario
  /// The name used in reports and progress: the key, or the keys joined by ", ".
  std::string name() const;
};

/// A family of scenarios: one base file perturbed by seeded random offsets
/// (uniform in +-value), one scenario per seed. Distinct seeds for training
/// and testing give a held-out set.
struct FamilySpec {
  std::string base;                  // scenario file, relative to the tuning file
  std::vector<std::uint64_t> seeds;
  double obstacle_offset = 0.0;      // [m] each obstacle's centre (x and y)
  double start_offset = 0.0;         // [m] the leader's start position (x and y)
  double start_heading_deg = 0.0;    // [deg] the leader's start heading
  double follower_offset = 0.0;      // [m] followers' start positions off their set-points
  double follower_heading_deg = 0.0; // [deg] followers' start headings off the leader's
};

struct ScenarioSetSpec {
  std::vector<std::string> files;    // scenario files, relative to the tuning file
  std::optional<FamilySpec> family;
  std::vector<Override> set;         // overrides applied to every scenario of the set
  bool empty() const { return files.empty() && !family; }
};

/// An inequality constraint of a constrained method (nlopt cobyla, isres).
struct ConstraintSpec {
  enum class Kind { min_clearance, max_wheel_speed };
  Kind kind = Kind::min_clearance;
  double bound = 0.0;  // min_clearance >= bound [m]; peak commanded wheel speed <= bound [m/s]
};

struct BackendOptions {
  std::string type = "ceres";    // ceres | nlopt
  // ceres: levenberg_marquardt | dogleg; nlopt: bobyqa | sbplx (local,
  // derivative-free), cobyla (constrained), crs2_lm | isres | direct_l (global, then a bobyqa polish).
  std::string algorithm;         // empty: levenberg_marquardt (ceres), bobyqa (nlopt)
  int max_iterations = 50;       // ceres: trust-region iterations
  int max_evaluations = 400;     // nlopt: cost evaluations (all phases together)
  double function_tolerance = 1e-8;   // relative change of the cost that stops
  double parameter_tolerance = 1e-8;  // relative change of the parameters that stops
  double polish_fraction = 0.3;  // global nlopt methods: share of max_evaluations for the local polish
  int threads = 0;               // scenarios evaluated in parallel; 0: hardware threads
  double numeric_step = 1e-4;    // relative central-difference step of numerically differentiated parameters
  std::vector<ConstraintSpec> constraints;  // cobyla / isres; default: min_clearance >= safety_distance

  bool IsValid(std::string* error) const;
};

struct TuningSpec {
  std::string name = "tuning";
  int multi_start = 1;           // optimisations from this many starts (the initial values, then a Latin hypercube)
  int noise_seeds = 1;           // per scenario, the mean over this many draws of its faults' noise (common random numbers)
  double warn_worse = 0.1;       // warn about a held-out term that got worse by more than this share
  std::string source;            // the tuning file
  std::string base_dir;          // relative scenario paths start here
  std::uint64_t seed = 1;        // families' offsets and the global methods' sampling
  double horizon_tail = 3.0;     // [s] simulated after the reference arrives
  BackendOptions backend;
  std::vector<ParameterSpec> parameters;
  ScenarioSetSpec train;
  ScenarioSetSpec test;
  CostWeights cost;
};

/// Reads a tuning file; `overrides` (`--set`) apply to the tuning file's own
/// keys, e.g. backend.type=nlopt. Throws ScenarioError (file, key, kind, reason).
TuningSpec load_tuning_file(const std::string& path, const std::vector<Override>& overrides = {});
TuningSpec load_tuning_text(const std::string& text, const std::string& file_name, const std::string& base_dir,
                            const std::vector<Override>& overrides = {});

}  // namespace lcform::tuning
