// The tuning run: initial evaluations, the backend, final evaluations, the
// log of evaluations and test checkpoints.
#include "lcform/tuning/tuner.hpp"

#include <chrono>
#include <cmath>
#include <cstring>

namespace lcform::tuning {

SetSummary summarise(const SetEvaluation& e) {
  SetSummary s;
  s.cost = e.cost;
  s.terms = e.terms;
  s.scenario_cost = e.scenario_cost;
  s.constraint_cost = e.constraint_cost;
  s.min_clearance = e.min_clearance;
  s.peak_wheel_speed = e.peak_wheel_speed;
  s.mean_time_to_target = e.mean_time_to_target;
  return s;
}

std::vector<int> bound_sides(const std::vector<TunedParameter>& parameters, const std::vector<double>& x) {
  std::vector<int> out;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const ParameterSpec& p = parameters[i].spec;
    const double tol = 1e-6 * (p.max - p.min);
    out.push_back(x[i] <= p.min + tol ? -1 : x[i] >= p.max - tol ? 1 : 0);
  }
  return out;
}

namespace detail {

Objective::Objective(TuningProblem& problem, const TuneOptions& options, int budget)
    : problem_(problem), options_(options), budget_(budget),
      stride_(std::max(1, budget / std::max(1, options.test_checkpoints))) {}

const SetEvaluation& Objective::evaluate(const double* x, bool jacobians) {
  const std::size_t n = problem_.parameters.size();
  const bool same = last_x_.size() == n && std::memcmp(last_x_.data(), x, n * sizeof(double)) == 0;
  if (same && (last_has_jacobians_ || !jacobians)) return last_;
  last_ = problem_.train->evaluate(x, jacobians);
  last_has_jacobians_ = jacobians;
  last_x_.assign(x, x + n);
  if (jacobians) ++result_.jacobian_evaluations;
  if (same) return last_;  // derivatives at a point already logged
  ++result_.evaluations;
  last_was_best_ = best_x_.empty() || last_.cost < best_;
  if (last_was_best_) {
    best_ = last_.cost;
    best_x_ = last_x_;
  }
  result_.history.push_back({result_.evaluations, last_.cost, best_, -1.0});
  if (options_.progress) options_.progress({result_.evaluations, budget_, last_.cost, best_, phase_});
  return last_;
}

void Objective::checkpoint(const double* x) {
  if (result_.history.empty()) return;
  result_.history.back().test_cost = problem_.test->evaluate(x, false).cost;
  last_checkpoint_ = result_.evaluations;
}

void Objective::maybe_checkpoint(const double* x) {
  if (last_was_best_ && result_.evaluations - last_checkpoint_ >= stride_) checkpoint(x);
}

}  // namespace detail

TuningResult tune(TuningProblem& problem, const TuneOptions& options) {
  const BackendOptions& b = problem.spec.backend;
  const bool ceres = b.type == "ceres";
  detail::Objective objective(problem, options, ceres ? b.max_iterations : b.max_evaluations);
  TuningResult& r = objective.result();
  r.backend = b.type;
  r.algorithm = !b.algorithm.empty() ? b.algorithm : ceres ? "levenberg_marquardt" : "bobyqa";
  std::vector<double> x;
  for (const TunedParameter& p : problem.parameters) x.push_back(p.initial);
  r.initial = x;
  r.test_initial = summarise(problem.test->evaluate(x.data(), false));

  const auto start = std::chrono::steady_clock::now();
  objective.set_phase(r.algorithm);
  r.train_initial = summarise(objective.evaluate(x.data(), false));
  objective.checkpoint(x.data());
  if (ceres) detail::run_ceres(objective, x);
  else detail::run_nlopt(objective, x);
  // The best point seen (a derivative-free method's last point need not be it).
  if (!objective.best_x().empty()) {
    const double final_cost = objective.evaluate(x.data(), false).cost;
    if (objective.best_x() != x && final_cost > r.history.back().best_train_cost) x = objective.best_x();
  }
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  r.final = x;
  r.train_final = summarise(problem.train->evaluate(x.data(), false));
  r.test_final = summarise(problem.test->evaluate(x.data(), false));
  if (!r.history.empty()) r.history.back().test_cost = r.test_final.cost;
  r.on_bound = bound_sides(problem.parameters, x);
  r.rollouts = problem.train->rollouts() + problem.test->rollouts();
  return r;
}

}  // namespace lcform::tuning
