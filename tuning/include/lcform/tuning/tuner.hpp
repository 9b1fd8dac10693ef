// Running a tuning problem with one of two backends and collecting what the
// report needs. Costs are sums of squared residuals over the scenarios of a
// set (Ceres' own `cost` is half of that; the report uses the full sum).
//
// Backends:
// - ceres: one residual block per training scenario over one parameter
//   block, bounds by SetParameterLower/UpperBound, a trust-region solver
//   (Levenberg-Marquardt by default, or dogleg) with DENSE_QR. The scenarios
//   of an evaluation are run in parallel in an EvaluationCallback, and each
//   block's cost function copies its part (deterministic: one thread per
//   scenario slot, nothing summed across threads).
// - nlopt: derivative-free, in coordinates scaled to [0, 1] per parameter:
//   bobyqa, sbplx (local); cobyla (local, with inequality constraints:
//   min clearance >= safety distance by default); crs2_lm, isres, direct_l
//   (global, seeded by the tuning file's seed), then a bobyqa polish (cobyla
//   when there are constraints) with polish_fraction of the evaluations.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lcform/tuning/tuning_problem.hpp"

namespace lcform::tuning {

struct HistoryPoint {
  int evaluation = 0;        // 1-based count of training-set cost evaluations
  double train_cost = 0.0;
  double best_train_cost = 0.0;
  double test_cost = -1.0;   // < 0: the test set was not evaluated here
};

struct Progress {
  int evaluation = 0;
  int max_evaluations = 0;   // the budget (nlopt) or 0
  double cost = 0.0;
  double best = 0.0;
  std::string phase;         // e.g. "levenberg_marquardt", "crs2_lm", "bobyqa polish"
};

struct TuneOptions {
  std::function<void(const Progress&)> progress;  // after every evaluation (from the calling thread)
  int test_checkpoints = 30;  // about this many test-set evaluations along the run
};

struct SetSummary {
  double cost = 0.0;
  std::array<double, kNumCostTerms> terms{};
  std::vector<double> scenario_cost;
  std::vector<std::vector<double>> constraint_cost;
  double min_clearance = 0.0;
  double peak_wheel_speed = 0.0;
  double mean_time_to_target = 0.0;
};
SetSummary summarise(const SetEvaluation& e);

struct TuningResult {
  std::string backend;
  std::string algorithm;
  std::string termination;    // why the solver stopped
  std::string solver_report;  // Ceres' BriefReport, or NLopt's result code
  std::vector<double> initial;
  std::vector<double> final;
  SetSummary train_initial, train_final, test_initial, test_final;
  int evaluations = 0;            // training-set cost evaluations (each runs every training scenario)
  int jacobian_evaluations = 0;   // of those, with derivatives
  std::int64_t rollouts = 0;      // simulated runs, all kinds
  double wall_time = 0.0;         // [s] of the optimisation
  std::vector<HistoryPoint> history;
  std::vector<int> on_bound;      // per parameter: -1 lower, +1 upper, 0 inside
};

TuningResult tune(TuningProblem& problem, const TuneOptions& options = {});

/// Each parameter's side if it ended within 1e-6 of its range of a bound.
std::vector<int> bound_sides(const std::vector<TunedParameter>& parameters, const std::vector<double>& x);

namespace detail {

/// The training objective as the backends see it: logs every evaluation,
/// the best cost so far and the test-set checkpoints.
class Objective {
 public:
  Objective(TuningProblem& problem, const TuneOptions& options, int budget);
  const SetEvaluation& evaluate(const double* x, bool jacobians);
  /// The test set at x, recorded on the last history point.
  void checkpoint(const double* x);
  /// A checkpoint when the last evaluation was a new best and enough evaluations passed.
  void maybe_checkpoint(const double* x);
  void set_phase(std::string phase) { phase_ = std::move(phase); }
  TuningProblem& problem() { return problem_; }
  TuningResult& result() { return result_; }
  const std::vector<double>& best_x() const { return best_x_; }

 private:
  TuningProblem& problem_;
  TuneOptions options_;
  int budget_;
  int stride_;
  int last_checkpoint_ = -1000000;
  bool last_was_best_ = false;
  std::string phase_;
  std::vector<double> last_x_;
  bool last_has_jacobians_ = false;
  SetEvaluation last_;
  std::vector<double> best_x_;
  double best_ = 0.0;
  TuningResult result_;
};

void run_ceres(Objective& objective, std::vector<double>& x);
void run_nlopt(Objective& objective, std::vector<double>& x);

}  // namespace detail

}  // namespace lcform::tuning
