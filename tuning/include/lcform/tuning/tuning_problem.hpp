// A tuning problem, resolved: the scenarios of the training and the test set
// (files, or a seeded family), the tuned parameters with their bounds, their
// initial values and how each is differentiated, and the evaluation of the
// cost of one set at a parameter vector, its scenarios run in parallel.
//
// Differentiation, per parameter and scenario: a key that drives only gains
// of the templated laws (the leader's k1, k2, k3; a follower's k_l, k_psi,
// k_a, k_b; a preset's k_l, k_psi) is differentiated automatically, through
// the laws and the integrator (rollout.hpp, ceres::Jet). Any other numeric
// key (a set-point, which also moves `pose: setpoints` starts; a reference
// option such as speed or r_v, which changes the replayed reference; a
// limit) is differentiated by central differences, rebuilding the scenario
// through `--set` at x +- h. A scenario whose strategies have no templated
// law here is evaluated by lcform::Simulator itself, every parameter numerically.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/tuning/rollout.hpp"
#include "lcform/tuning/tuning_spec.hpp"

namespace lcform::tuning {

/// One scenario of a set: its YAML text (a family member is already
/// perturbed) and the overrides applied before the tuned parameters.
struct ScenarioMember {
  std::string label;      // e.g. paper.yaml#seed=3
  std::string file_name;  // for messages
  std::string text;
  std::vector<Override> overrides;
};

/// The members of a set; throws ScenarioError naming the tuning file's key.
std::vector<ScenarioMember> build_members(const ScenarioSetSpec& set, const std::string& set_key,
                                          const TuningSpec& spec, const StrategyRegistry& registry);

struct MemberModel {
  ScenarioMember member;
  RolloutModel model;                         // at the scenario's own values
  std::vector<std::vector<GainTarget>> targets;  // per parameter; empty: numeric differentiation
  bool rebuild = false;                       // some parameter needs the scenario rebuilt per evaluation
};

struct TunedParameter {
  ParameterSpec spec;
  double initial = 0.0;
  bool automatic = true;  // differentiated automatically in every scenario
};

/// What one set costs at one parameter vector. cost = sum of squared residuals.
struct SetEvaluation {
  double cost = 0.0;
  std::array<double, kNumCostTerms> terms{};
  std::vector<double> scenario_cost;
  std::vector<std::vector<double>> constraint_cost;  // per scenario, per formation constraint
  double min_clearance = 0.0;      // over the set [m]
  double peak_wheel_speed = 0.0;   // commanded, over the set [m/s]
  double mean_time_to_target = 0.0;
  std::vector<std::vector<double>> residuals;  // per scenario
  std::vector<std::vector<double>> jacobians;  // per scenario, row-major residuals x parameters (if asked)
};

class SetEvaluator {
 public:
  SetEvaluator(const StrategyRegistry& registry, std::vector<MemberModel> members,
               const std::vector<TunedParameter>& parameters, const BackendOptions& options);

  /// Every scenario at x (in parallel, summed in a fixed order: the result
  /// does not depend on the number of threads).
  SetEvaluation evaluate(const double* x, bool jacobians) const;
  /// One scenario (used by the Ceres cost function when its cache misses).
  void evaluate_member(std::size_t i, const double* x, std::vector<double>* residuals,
                       std::vector<double>* jacobian, RolloutSummary* summary) const;

  std::size_t size() const { return members_.size(); }
  int num_residuals(std::size_t i) const { return members_[i].model.layout.total; }
  int num_parameters() const { return static_cast<int>(parameters_.size()); }
  const std::vector<MemberModel>& members() const { return members_; }
  std::int64_t rollouts() const { return rollouts_.load(); }

 private:
  RolloutModel model_at(const MemberModel& mm, const double* x) const;
  void residuals_at(const MemberModel& mm, const RolloutModel& model, const double* x, double* r,
                    RolloutSummary* summary) const;

  const StrategyRegistry& registry_;
  std::vector<MemberModel> members_;
  std::vector<TunedParameter> parameters_;
  BackendOptions options_;
  mutable std::atomic<std::int64_t> rollouts_{0};
};

/// The tuned parameters and both sets' evaluators, from a tuning spec.
struct TuningProblem {
  TuningSpec spec;
  std::vector<TunedParameter> parameters;
  std::unique_ptr<SetEvaluator> train;
  std::unique_ptr<SetEvaluator> test;
};

/// Resolves the spec: loads and perturbs the scenarios, checks every key,
/// finds initial values and how each parameter is differentiated, builds the
/// fit targets. Throws ScenarioError (file, key, kind, reason).
TuningProblem build_problem(const TuningSpec& spec, const StrategyRegistry& registry);

/// Poses of every robot at t_k, k = 0..steps-1, of lcform::Simulator run on `scenario` (fit targets, tests).
std::vector<std::vector<Pose>> simulator_poses(const Scenario& scenario, const StrategyRegistry& registry,
                                               std::int64_t steps);

}  // namespace lcform::tuning
