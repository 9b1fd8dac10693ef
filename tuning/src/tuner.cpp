// The tuning run: the starts (multi_start), each start's backend with its
// log of evaluations and test checkpoints, the best start, the report
// evaluations at the initial and final values, and the warnings.
#include "lcform/tuning/tuner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>

namespace lcform::tuning {

SetSummary summarise(const SetEvaluation& e) {
  SetSummary s;
  s.ok = e.ok;
  s.cost = e.cost;
  s.raw_cost = e.raw_cost;
  s.terms = e.terms;
  s.raw_terms = e.raw_terms;
  s.unweighted = e.unweighted;
  s.scenario_cost = e.scenario_cost;
  s.scenario_terms = e.scenario_terms;
  s.constraint_cost = e.constraint_cost;
  s.outcomes = e.outcomes;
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

std::vector<std::vector<double>> start_points(const std::vector<TunedParameter>& parameters, int starts,
                                              std::uint64_t seed) {
  std::vector<std::vector<double>> out;
  std::vector<double> x0;
  for (const TunedParameter& p : parameters) x0.push_back(p.initial);
  out.push_back(x0);
  const int extra = starts - 1;
  if (extra <= 0) return out;
  // A Latin hypercube: per parameter, one point in each of `extra` equal
  // strata, shuffled (Fisher-Yates) by SplitMix64 from the seed.
  std::uint64_t state = seed ^ 0x6d756c7469ull;
  auto next = [&state] {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  auto uniform = [&] { return static_cast<double>(next() >> 11) * 0x1.0p-53; };
  std::vector<std::vector<double>> columns(parameters.size());
  for (std::size_t p = 0; p < parameters.size(); ++p) {
    std::vector<int> order(static_cast<std::size_t>(extra));
    for (int k = 0; k < extra; ++k) order[static_cast<std::size_t>(k)] = k;
    for (int k = extra - 1; k > 0; --k) std::swap(order[static_cast<std::size_t>(k)], order[next() % static_cast<std::uint64_t>(k + 1)]);
    const ParameterSpec& s = parameters[p].spec;
    for (int k = 0; k < extra; ++k)
      columns[p].push_back(s.min + (s.max - s.min) * (order[static_cast<std::size_t>(k)] + uniform()) / extra);
  }
  for (int k = 0; k < extra; ++k) {
    std::vector<double> x;
    for (std::size_t p = 0; p < parameters.size(); ++p) x.push_back(columns[p][static_cast<std::size_t>(k)]);
    out.push_back(x);
  }
  return out;
}

namespace detail {

Objective::Objective(TuningProblem& problem, SetEvaluator& train, SetEvaluator& test, const TuneOptions& options,
                     int budget, int start, int starts)
    : problem_(problem), train_(train), test_(test), options_(options), start_(start), starts_(starts), budget_(budget),
      stride_(std::max(1, budget / std::max(1, options.test_checkpoints))) {}

const SetEvaluation& Objective::evaluate(const double* x, bool jacobians) {
  const std::size_t n = problem_.parameters.size();
  const bool same = last_x_.size() == n && std::memcmp(last_x_.data(), x, n * sizeof(double)) == 0;
  if (same && (last_has_jacobians_ || !jacobians)) return last_;
  train_.evaluate_into(last_, x, jacobians, false, /*reduce=*/problem_.spec.backend.type == "ceres");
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
  if (problem_.spec.backend.type == "nlopt") report(result_.evaluations, "evaluation");
  return last_;
}

void Objective::report(int done, const char* unit) {
  if (!options_.progress) return;
  static std::mutex mutex;  // starts may run in parallel: one report at a time
  std::lock_guard<std::mutex> lock(mutex);
  options_.progress({start_, starts_, done, budget_, unit, last_.cost, best_, phase_});
}

void Objective::checkpoint(const double* x) {
  if (result_.history.empty()) return;
  result_.history.back().test_cost = test_.evaluate(x, false).cost;
  last_checkpoint_ = result_.evaluations;
}

void Objective::maybe_checkpoint(const double* x) {
  if (last_was_best_ && result_.evaluations - last_checkpoint_ >= stride_) checkpoint(x);
}

}  // namespace detail

namespace {

/// One start: the backend from x, on its own evaluators.
TuningResult run_start(TuningProblem& problem, SetEvaluator& train, SetEvaluator& test, const TuneOptions& options,
                       std::vector<double> x, int start, int starts) {
  const BackendOptions& b = problem.spec.backend;
  const bool ceres = b.type == "ceres";
  detail::Objective objective(problem, train, test, options, ceres ? b.max_iterations : b.max_evaluations, start, starts);
  TuningResult& r = objective.result();
  r.backend = b.type;
  r.algorithm = !b.algorithm.empty() ? b.algorithm : ceres ? "levenberg_marquardt" : "bobyqa";
  r.initial = x;
  objective.set_phase(r.algorithm);
  objective.evaluate(x.data(), false);
  objective.checkpoint(x.data());
  if (ceres) detail::run_ceres(objective, x);
  else detail::run_nlopt(objective, x);
  // The best point seen (a derivative-free method's last point need not be it).
  if (!objective.best_x().empty()) {
    const double final_cost = objective.evaluate(x.data(), false).cost;
    if (objective.best_x() != x && !(final_cost <= r.history.back().best_train_cost)) x = objective.best_x();
  }
  r.final = x;
  return r;
}

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f %%", 100.0 * share);
  return buf;
}

void warn(const TuningProblem& problem, TuningResult& r) {
  // Held-out terms that got worse by more than the stated share.
  for (int t = 0; t < kNumCostTerms; ++t) {
    const auto term = static_cast<CostTerm>(t);
    if (!(problem.spec.cost.weight(term) > 0.0)) continue;
    const double before = r.test_initial.unweighted[static_cast<std::size_t>(t)];
    const double after = r.test_final.unweighted[static_cast<std::size_t>(t)];
    if (before > 0.0 && after > before * (1.0 + problem.spec.warn_worse))
      r.warnings.push_back(std::string("held-out term '") + to_string(term) + "' got worse by " +
                           percent(after / before - 1.0) + " (more than warn_worse = " + percent(problem.spec.warn_worse) +
                           "): the cost traded it for other terms");
  }
  // Scenarios that collide or miss the target at the initial or the final values.
  auto scenarios = [&](const SetEvaluator& set, const SetSummary& s, const char* which, const char* when) {
    for (std::size_t i = 0; i < s.outcomes.size() && i < set.size(); ++i) {
      const MemberOutcome& o = s.outcomes[i];
      const std::string& label = set.members()[i].member.label;
      if (o.collided)
        r.warnings.push_back(std::string(which) + " scenario " + label + " collides at the " + when + " values");
      if (set.members()[i].scenario.world.target && !o.figures.arrived)
        r.warnings.push_back(std::string(which) + " scenario " + label + " does not reach its target within the horizon at the " +
                             when + " values");
    }
  };
  scenarios(*problem.train, r.train_initial, "training", "initial");
  scenarios(*problem.train, r.train_final, "training", "final");
  scenarios(*problem.test, r.test_initial, "held-out", "initial");
  scenarios(*problem.test, r.test_final, "held-out", "final");
  for (std::size_t i = 0; i < problem.parameters.size(); ++i)
    if (r.on_bound[i] != 0)
      r.warnings.push_back("'" + problem.parameters[i].spec.name() + "' ended on its " +
                           (r.on_bound[i] < 0 ? "lower" : "upper") + " bound: the optimum may lie beyond it");
}

}  // namespace

TuningResult tune(TuningProblem& problem, const TuneOptions& options) {
  const int starts = problem.spec.multi_start;
  const std::vector<std::vector<double>> points = start_points(problem.parameters, starts, problem.spec.seed);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<TuningResult> results(static_cast<std::size_t>(starts));
  const std::string algorithm = problem.spec.backend.algorithm;
  const bool global = algorithm == "crs2_lm" || algorithm == "isres" || algorithm == "direct_l";
  const int threads = problem.train->threads();
  if (starts == 1 || global || threads <= 1) {
    // One start at a time (NLopt's global methods share one random state), scenarios in parallel.
    for (int s = 0; s < starts; ++s)
      results[static_cast<std::size_t>(s)] =
          run_start(problem, *problem.train, *problem.test, options, points[static_cast<std::size_t>(s)], s, starts);
  } else {
    // Starts in parallel, each with its own single-threaded evaluators (the same numbers: sums are ordered).
    std::atomic<int> next{0};
    std::vector<std::thread> pool;
    std::exception_ptr failure;
    std::mutex failure_mutex;
    for (int w = 0; w < std::min(threads, starts); ++w) {
      pool.emplace_back([&] {
        for (int s = next++; s < starts; s = next++) {
          try {
            SetEvaluator train(*problem.train);
            SetEvaluator test(*problem.test);
            train.set_threads(1);
            test.set_threads(1);
            results[static_cast<std::size_t>(s)] =
                run_start(problem, train, test, options, points[static_cast<std::size_t>(s)], s, starts);
            results[static_cast<std::size_t>(s)].rollouts = train.rollouts() + test.rollouts();
          } catch (...) {
            std::lock_guard<std::mutex> lock(failure_mutex);
            if (!failure) failure = std::current_exception();
          }
        }
      });
    }
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  }
  // The best start by its final training cost (ties: the earlier start).
  int best = 0;
  std::vector<StartResult> summary;
  for (int s = 0; s < starts; ++s) {
    const TuningResult& rs = results[static_cast<std::size_t>(s)];
    const double cost = rs.history.empty() ? std::numeric_limits<double>::infinity() : rs.history.back().best_train_cost;
    summary.push_back({rs.initial, rs.final, cost, rs.evaluations, rs.termination});
    if (cost < summary[static_cast<std::size_t>(best)].train_cost) best = s;
  }
  std::int64_t own_rollouts = 0;  // of starts that ran on their own evaluators
  for (const TuningResult& rs : results) own_rollouts += rs.rollouts;
  TuningResult r = results[static_cast<std::size_t>(best)];
  r.starts = summary;
  r.best_start = best;
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Report evaluations at the initial and final values: the safety monitor and the trajectory hashes.
  const std::vector<double>& x0 = points.front();
  r.initial = x0;
  r.train_initial = summarise(problem.train->evaluate(x0.data(), false, true));
  r.test_initial = summarise(problem.test->evaluate(x0.data(), false, true));
  r.train_final = summarise(problem.train->evaluate(r.final.data(), false, true));
  r.test_final = summarise(problem.test->evaluate(r.final.data(), false, true));
  for (auto* set : {problem.train.get(), problem.test.get()}) {
    const SetSummary& s = set == problem.train.get() ? r.train_initial : r.test_initial;
    for (std::size_t i = 0; i < set->size(); ++i) set->members()[i].initial_hash = s.outcomes[i].trajectory_hash;
  }
  if (!r.history.empty()) r.history.back().test_cost = r.test_final.cost;
  r.on_bound = bound_sides(problem.parameters, r.final);
  r.rollouts = own_rollouts + problem.train->rollouts() + problem.test->rollouts();
  warn(problem, r);
  return r;
}

}  // namespace lcform::tuning
