// A tuning problem, resolved: the scenarios of the training and the test set
// (files, or a seeded family), the tuned parameters with their bounds, their
// initial values and how each is differentiated, and the evaluation of the
// cost of one set at a parameter vector, its scenarios run in parallel.
//
// Every evaluation runs the simulator itself (core/simulator.hpp), on double
// for the values and on Jet for the derivatives, over the scenario's fixed
// horizon (the reference's arrival at the initial values plus horizon_tail,
// decided before the optimisation; the run does not stop at the target).
//
// Differentiation, per parameter and scenario: a key that sets only options
// of strategy instances, each to the key's value exactly (found by loading
// the scenario at two values and comparing the resolved scenarios), and
// whose strategies are all written on the scalar template (with a reference
// that ignores the leader's pose), is differentiated automatically: its
// options are seeded as Jets. Any other key (a set-point that also moves a
// `pose: setpoints` start, a reference option, an option of a double-only
// strategy) gets central differences, rebuilding the scenario through `--set`.
// The report lists which keys got which, and why.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/tuning/cost.hpp"
#include "lcform/tuning/tuning_spec.hpp"

namespace lcform::tuning {

/// One scenario of a set: its YAML text (a family member is already
/// perturbed) and the overrides applied before the tuned parameters.
struct ScenarioMember {
  std::string label;      // e.g. paper.yaml#seed=3
  std::string file_name;  // for messages
  std::string text;
  std::vector<Override> overrides;
  double weight = 1.0;    // its share of the set's cost (1 / noise_seeds for each noise draw)
};

/// The members of a set; throws ScenarioError naming the tuning file's key.
std::vector<ScenarioMember> build_members(const ScenarioSetSpec& set, const std::string& set_key,
                                          const TuningSpec& spec, const StrategyRegistry& registry);

/// How one tuned parameter reaches one scenario.
struct ParameterBinding {
  /// The strategy options the parameter's keys set, each to its value (empty:
  /// the keys do more than that, so the scenario is rebuilt at each value).
  std::vector<std::pair<StrategySlot, std::string>> options;
  bool automatic = false;  // options non-empty and every strategy on the derivative path is templated
  std::string numeric_reason;  // why central differences, when not automatic
};

struct MemberModel {
  ScenarioMember member;
  std::vector<Override> horizon;  // the overrides that fix the horizon and the stopping rule
  Scenario scenario;              // at the initial values, with the horizon: what scenarios/<set>_<i>.yaml holds
  std::vector<ConstraintLabel> labels;
  CostModel cost;
  std::vector<ParameterBinding> bindings;  // per parameter
  std::string jet_blocker;        // why this scenario cannot run on Jets (empty: it can)
  bool rebuild = false;           // some parameter is bound numerically: rebuild the scenario per evaluation
  std::string initial_hash;       // trajectory hash of the run at the initial values (= `lcform run` of the file)
};

struct TunedParameter {
  ParameterSpec spec;
  double initial = 0.0;
  bool automatic = true;  // differentiated automatically in every scenario
  Range declared;         // the declared range of the options it drives (the intersection)
};

/// What one run at one parameter vector reports besides its residuals.
struct MemberOutcome {
  RunFigures figures;
  RunStatus status = RunStatus::running;  // of the run (reached also when it arrived and ran on)
  bool collided = false;                  // only measured on report evaluations (with the safety monitor)
  bool measured_safety = false;
  std::string trajectory_hash;            // only on report evaluations
};

/// What one set costs at one parameter vector. cost = sum of squared residuals
/// (the normalised cost); raw terms are the weighted terms before normalisation.
struct SetEvaluation {
  bool ok = true;                  // every run finished with finite residuals
  double cost = 0.0;
  std::array<double, kNumCostTerms> terms{};      // normalised, weighted
  std::array<double, kNumCostTerms> raw_terms{};  // weighted, not normalised (the cost before normalisation)
  std::array<double, kNumCostTerms> unweighted{}; // neither: sum over scenarios of time means of e^2 (the scales' unit)
  double raw_cost = 0.0;
  std::vector<double> scenario_cost;                      // normalised, per scenario
  std::vector<std::array<double, kNumCostTerms>> scenario_terms;  // normalised, per scenario and term
  std::vector<std::vector<double>> constraint_cost;  // per scenario, per formation constraint (normalised)
  std::vector<MemberOutcome> outcomes;
  double min_clearance = 0.0;      // over the set [m]
  double peak_wheel_speed = 0.0;   // commanded, over the set [m/s]
  double mean_time_to_target = 0.0;
  std::vector<std::vector<double>> residuals;  // per scenario
  std::vector<std::vector<double>> jacobians;  // per scenario, row-major residuals x parameters (if asked, not reduced)
  /// With `reduce` (the Ceres backend): per scenario, its least-squares block
  /// reduced to n + 1 rows with the same cost, gradient and J^T J
  /// (tuning/src/least_squares_block.hpp; the block as it is when it has no
  /// more rows); `jacobians` is then left empty.
  std::vector<std::vector<double>> reduced_residuals;
  std::vector<std::vector<double>> reduced_jacobians;  // row-major rows x parameters
};

class SetEvaluator {
 public:
  SetEvaluator(const StrategyRegistry& registry, std::vector<MemberModel> members,
               const std::vector<TunedParameter>& parameters, const BackendOptions& options);
  /// A copy with its own count of runs and its own buffers (for a start that runs beside others).
  SetEvaluator(const SetEvaluator& other);
  SetEvaluator& operator=(const SetEvaluator&) = delete;
  ~SetEvaluator();

  /// Every scenario at x: every run of every scenario (the double run, each
  /// Jet run of up to kJetSize parameters, each central difference) is one
  /// task on options.threads, and sums are taken in a fixed order, so the
  /// result does not depend on the number of threads. `report`: also measure
  /// collisions (the FCL safety monitor) and trajectory hashes. `reduce`
  /// (with `jacobians`): give each scenario's reduced block instead of its Jacobian.
  /// An evaluator keeps its runs' buffers (megabytes per scenario) from one
  /// evaluation to the next, so one evaluator evaluates one point at a time:
  /// a second call while one runs throws std::logic_error (copy it instead).
  SetEvaluation evaluate(const double* x, bool jacobians, bool report = false, bool reduce = false) const;
  /// The same into `e`, whose vectors keep their memory (the backends' evaluation of every step).
  void evaluate_into(SetEvaluation& e, const double* x, bool jacobians, bool report = false, bool reduce = false) const;
  /// One scenario, its runs one after the other (the Ceres cost function when its cache misses, benchmarks).
  void evaluate_member(std::size_t i, const double* x, std::vector<double>* residuals,
                       std::vector<double>* jacobian, MemberOutcome* outcome, bool report = false) const;

  std::size_t size() const { return members_.size(); }
  int num_residuals(std::size_t i) const { return members_[i].cost.layout.total; }
  int num_parameters() const { return static_cast<int>(parameters_.size()); }
  const std::vector<MemberModel>& members() const { return members_; }
  std::vector<MemberModel>& members() { return members_; }
  std::int64_t rollouts() const { return rollouts_.load(); }
  int threads() const;
  /// Runs on `threads` threads from now on (0: every core).
  void set_threads(int threads) { options_.threads = threads; }
  /// The terms' weights and scales: every member's residual factors
  /// sqrt(w_t m_w / (N s_t)) per step (sqrt(w_t m_w / s_t) for the time to
  /// target), m_w the member's weight, N its horizon in steps.
  void set_scales(const CostWeights& weights, const std::array<double, kNumCostTerms>& scales);

 private:
  Scenario scenario_at(const MemberModel& mm, const double* x) const;
  bool residuals_at(const MemberModel& mm, const Scenario& s, double* r, MemberOutcome* outcome, bool report) const;
  struct MemberRuns;  // the runs of one member's evaluation (set_evaluator.cpp)
  struct Buffers;     // what the runs write into, kept between evaluations (set_evaluator.cpp)
  void plan_runs(MemberRuns& runs, std::size_t i, bool jacobian, std::vector<double>* residuals,
                 MemberOutcome* outcome) const;
  void run(MemberRuns& runs, int k, const double* x, bool report) const;
  void finish(MemberRuns& runs, std::vector<double>* jacobian, std::vector<double>* reduced_residuals,
              std::vector<double>* reduced_jacobian) const;
  /// Member i's cost from its residuals r: the total, per term, per formation constraint.
  void member_sums(std::size_t i, const std::vector<double>& r, double* total, std::array<double, kNumCostTerms>* own,
                   std::vector<double>* per_constraint) const;

  const StrategyRegistry& registry_;
  std::vector<MemberModel> members_;
  std::vector<TunedParameter> parameters_;
  BackendOptions options_;
  CostWeights weights_;
  std::array<double, kNumCostTerms> scales_{1, 1, 1, 1, 1, 1, 1};
  mutable std::atomic<std::int64_t> rollouts_{0};
  mutable std::unique_ptr<Buffers> buffers_;
  mutable std::atomic<bool> evaluating_{false};
};

/// The tuned parameters and both sets' evaluators, from a tuning spec.
struct TuningProblem {
  TuningSpec spec;
  std::vector<TunedParameter> parameters;
  std::array<double, kNumCostTerms> scales{};  // what each term is divided by (unweighted units)
  std::unique_ptr<SetEvaluator> train;
  std::unique_ptr<SetEvaluator> test;
};

/// Resolves the spec: loads and perturbs the scenarios (with `scenario_overrides`,
/// e.g. `--params`, before each set's own `set:`), checks every key, finds
/// initial values, the horizon, how each parameter is differentiated, the
/// fit targets and the terms' scales. Throws ScenarioError (file, key, kind, reason).
TuningProblem build_problem(const TuningSpec& spec, const StrategyRegistry& registry,
                            const std::vector<Override>& scenario_overrides = {});

/// Poses of every robot at t_k, k = 0..steps, of a run of `scenario` (fit targets, tests).
std::vector<std::vector<Pose>> simulator_poses(const Scenario& scenario, const StrategyRegistry& registry,
                                               std::int64_t steps);

}  // namespace lcform::tuning
