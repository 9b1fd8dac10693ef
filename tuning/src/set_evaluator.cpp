// Evaluating a set of scenarios at a parameter vector (tuning_problem.hpp):
// residuals from the simulator's run on double, Jacobian columns from the
// same run on Jets (kJetSize parameters per run) or central differences,
// scenarios in parallel on a few std::threads, sums in a fixed order.
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "lcform/collision/collision_world.hpp"
#include "lcform/collision/safety_monitor.hpp"
#include "lcform/core/trajectory_hash.hpp"
#include "member_model.hpp"

namespace lcform::tuning {

namespace {

/// Runs fn(i) for i in [0, count) on up to `threads` threads; the first
/// exception is rethrown after every thread has finished.
template <class Fn>
void parallel_for(std::size_t count, int threads, Fn fn) {
  const std::size_t workers = std::min<std::size_t>(count, static_cast<std::size_t>(std::max(1, threads)));
  if (workers <= 1) {
    for (std::size_t i = 0; i < count; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  std::exception_ptr failure;
  std::mutex failure_mutex;
  for (std::size_t w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < count; i = next++) {
        try {
          fn(i);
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

StrategyConfig& config_of(Scenario& s, const StrategySlot& slot) {
  switch (slot.kind) {
    case StrategySlot::Kind::tracking: return s.teams[static_cast<std::size_t>(slot.index)].tracking;
    case StrategySlot::Kind::fault: return s.faults[static_cast<std::size_t>(slot.index)];
    case StrategySlot::Kind::filter: return s.robots[static_cast<std::size_t>(slot.index)].safety_filter;
    case StrategySlot::Kind::follower_law: break;
  }
  for (TeamConfig& team : s.teams)
    for (FollowerConfig& f : team.followers)
      if (f.robot == slot.index) return f.law;
  return s.teams[0].tracking;  // never: bindings name followers of the scenario
}

}  // namespace

SetEvaluator::SetEvaluator(const StrategyRegistry& registry, std::vector<MemberModel> members,
                           const std::vector<TunedParameter>& parameters, const BackendOptions& options)
    : registry_(registry), members_(std::move(members)), parameters_(parameters), options_(options) {}

void SetEvaluator::set_scales(const CostWeights& weights, const std::array<double, kNumCostTerms>& scales) {
  weights_ = weights;
  scales_ = scales;
  for (MemberModel& mm : members_) {
    const double steps = static_cast<double>(std::max<std::int64_t>(1, mm.cost.steps));
    for (int t = 0; t < kNumCostTerms; ++t) {
      const auto term = static_cast<CostTerm>(t);
      const double share = weights.weight(term) * mm.member.weight / scales[static_cast<std::size_t>(t)];
      mm.cost.factor[static_cast<std::size_t>(t)] =
          std::sqrt(term == CostTerm::time_to_target ? share : share / steps);
    }
  }
}

int SetEvaluator::threads() const {
  return options_.threads > 0 ? options_.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

Scenario SetEvaluator::scenario_at(const MemberModel& mm, const double* x) const {
  if (mm.rebuild) {
    std::vector<Override> o = mm.member.overrides;
    o.insert(o.end(), mm.horizon.begin(), mm.horizon.end());
    return load_member(mm.member, with_values(o, parameters_, x), registry_);
  }
  // Every parameter sets strategy options to its value: set them directly.
  Scenario s = mm.scenario;
  for (std::size_t p = 0; p < parameters_.size(); ++p)
    for (const auto& [slot, name] : mm.bindings[p].options) config_of(s, slot).params[name] = x[p];
  return s;
}

bool SetEvaluator::residuals_at(const MemberModel& mm, const Scenario& s, double* r, MemberOutcome* outcome,
                                bool report) const {
  Simulator sim(s, registry_);
  CostObserver<double> cost(mm.cost, s, r);
  std::vector<StepObserver*> observers = {&cost};
  std::unique_ptr<collision::CollisionWorld> world;
  std::unique_ptr<collision::SafetyMonitor> monitor;
  std::unique_ptr<TrajectoryHasher> hasher;
  if (report) {
    // The same measurement as `lcform run` (it does not change the trajectory).
    world = std::make_unique<collision::CollisionWorld>(s.world);
    monitor = std::make_unique<collision::SafetyMonitor>(*world, s);
    sim.set_safety_probe(monitor.get());
    hasher = std::make_unique<TrajectoryHasher>(sim);
    observers.push_back(hasher.get());
  }
  ++rollouts_;
  const RunStatus status = sim.run(observers);
  sim.set_safety_probe(nullptr);
  outcome->figures = cost.figures();
  outcome->status = status;
  outcome->measured_safety = report;
  outcome->collided = report && sim.first_collision_time().has_value();
  if (hasher) outcome->trajectory_hash = hasher->hex();
  if (status == RunStatus::invalid || status == RunStatus::no_path || sim.step_index() < mm.cost.steps) return false;
  for (int k = 0; k < mm.cost.layout.total; ++k)
    if (!std::isfinite(r[k])) return false;
  return true;
}

void SetEvaluator::evaluate_member(std::size_t i, const double* x, std::vector<double>* residuals,
                                   std::vector<double>* jacobian, MemberOutcome* outcome, bool report) const {
  const MemberModel& mm = members_[i];
  const int m = mm.cost.layout.total;
  const int n = num_parameters();
  residuals->assign(static_cast<std::size_t>(m), 0.0);
  if (jacobian != nullptr) jacobian->assign(static_cast<std::size_t>(m) * static_cast<std::size_t>(n), 0.0);
  auto fail = [&] {
    // A run that does not finish (a scenario that no longer loads, a run that
    // diverged): non-finite residuals, which every backend treats as a failed step.
    std::fill(residuals->begin(), residuals->end(), std::numeric_limits<double>::quiet_NaN());
  };
  Scenario s;
  try {
    s = scenario_at(mm, x);
  } catch (const ScenarioError&) {
    fail();
    return;
  }
  if (!residuals_at(mm, s, residuals->data(), outcome, report)) {
    fail();
    return;
  }
  if (jacobian == nullptr) return;

  // Exact derivatives: the parameters whose options run on Jets, kJetSize per run.
  std::vector<int> automatic, numeric;
  for (int p = 0; p < n; ++p) (mm.bindings[static_cast<std::size_t>(p)].automatic ? automatic : numeric).push_back(p);
  std::vector<Jet> rj(static_cast<std::size_t>(m));
  for (std::size_t first = 0; first < automatic.size(); first += kJetSize) {
    const std::size_t last = std::min(automatic.size(), first + kJetSize);
    ScalarSeeds seeds;
    for (std::size_t c = first; c < last; ++c) {
      const int p = automatic[c];
      for (const auto& [slot, name] : mm.bindings[static_cast<std::size_t>(p)].options)
        seeds[slot].push_back({name, Jet(x[p], static_cast<int>(c - first))});
    }
    std::fill(rj.begin(), rj.end(), Jet(0.0));
    BasicSimulator<Jet> sim(s, registry_, seeds);
    CostObserver<Jet> cost(mm.cost, s, rj.data());
    BasicStepObserver<Jet>* observers[] = {&cost};
    ++rollouts_;
    sim.run(observers);
    for (std::size_t c = first; c < last; ++c)
      for (int row = 0; row < m; ++row)
        (*jacobian)[static_cast<std::size_t>(row) * n + automatic[c]] = rj[static_cast<std::size_t>(row)].v[static_cast<int>(c - first)];
  }
  // Central differences for the rest, one-sided at a bound.
  std::vector<double> xp(x, x + n), rp(static_cast<std::size_t>(m)), rm(static_cast<std::size_t>(m));
  for (int p : numeric) {
    const ParameterSpec& ps = parameters_[static_cast<std::size_t>(p)].spec;
    const double h = options_.numeric_step * std::max(1.0, std::abs(x[p]));
    const double hi = std::min(ps.max, x[p] + h), lo = std::max(ps.min, x[p] - h);
    MemberOutcome ignored;
    bool ok = true;
    for (auto [value, out] : {std::pair{hi, &rp}, std::pair{lo, &rm}}) {
      xp[static_cast<std::size_t>(p)] = value;
      try {
        ok = ok && residuals_at(mm, scenario_at(mm, xp.data()), out->data(), &ignored, false);
      } catch (const ScenarioError&) {
        ok = false;
      }
    }
    xp[static_cast<std::size_t>(p)] = x[p];
    for (int row = 0; row < m; ++row)
      (*jacobian)[static_cast<std::size_t>(row) * n + p] =
          ok ? (rp[static_cast<std::size_t>(row)] - rm[static_cast<std::size_t>(row)]) / (hi - lo)
             : std::numeric_limits<double>::quiet_NaN();
  }
}

SetEvaluation SetEvaluator::evaluate(const double* x, bool jacobians, bool report) const {
  SetEvaluation e;
  const std::size_t count = members_.size();
  e.residuals.resize(count);
  e.outcomes.resize(count);
  if (jacobians) e.jacobians.resize(count);
  parallel_for(count, threads(), [&](std::size_t i) {
    evaluate_member(i, x, &e.residuals[i], jacobians ? &e.jacobians[i] : nullptr, &e.outcomes[i], report);
  });
  // Sums in scenario order, whatever thread computed what.
  e.min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    const CostModel& m = members_[i].cost;
    const std::vector<double>& r = e.residuals[i];
    double total = 0.0;
    std::array<double, kNumCostTerms> own{};
    for (const ResidualLayout::Block& b : m.layout.blocks) {
      double sum = 0.0;
      for (int k = b.offset; k < b.offset + b.count; ++k) sum += r[static_cast<std::size_t>(k)] * r[static_cast<std::size_t>(k)];
      e.terms[static_cast<std::size_t>(b.term)] += sum;
      own[static_cast<std::size_t>(b.term)] = sum;
      total += sum;
      if (b.term == CostTerm::formation) {
        std::vector<double> per(static_cast<std::size_t>(b.per_step), 0.0);
        for (int k = 0; k < b.count; ++k)
          per[static_cast<std::size_t>(k % b.per_step)] +=
              r[static_cast<std::size_t>(b.offset + k)] * r[static_cast<std::size_t>(b.offset + k)];
        e.constraint_cost.push_back(per);
      }
    }
    if (e.constraint_cost.size() < i + 1) e.constraint_cost.resize(i + 1);
    e.scenario_cost.push_back(total);
    e.scenario_terms.push_back(own);
    e.cost += total;
    e.ok = e.ok && std::isfinite(total);
    const RunFigures& f = e.outcomes[i].figures;
    e.min_clearance = std::min(e.min_clearance, f.min_clearance);
    e.peak_wheel_speed = std::max(e.peak_wheel_speed, f.peak_wheel_speed);
    e.mean_time_to_target += f.time_to_target / static_cast<double>(count);
  }
  for (int t = 0; t < kNumCostTerms; ++t) {
    const double w = weights_.weight(static_cast<CostTerm>(t));
    e.raw_terms[static_cast<std::size_t>(t)] = e.terms[static_cast<std::size_t>(t)] * scales_[static_cast<std::size_t>(t)];
    e.unweighted[static_cast<std::size_t>(t)] = w > 0.0 ? e.raw_terms[static_cast<std::size_t>(t)] / w : 0.0;
    e.raw_cost += e.raw_terms[static_cast<std::size_t>(t)];
  }
  if (!e.ok) e.cost = std::numeric_limits<double>::infinity();
  return e;
}

}  // namespace lcform::tuning
