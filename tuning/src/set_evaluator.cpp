// Evaluating a set of scenarios at a parameter vector (tuning_problem.hpp):
// residuals from the simulator's run on double, Jacobian columns from the
// same run on Jets (kJetSize parameters per run) or central differences,
// every run of every scenario in parallel on the --jobs threads, sums in a
// fixed order.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "lcform/collision/collision_world.hpp"
#include "lcform/collision/safety_monitor.hpp"
#include "lcform/core/trajectory_hash.hpp"
#include "least_squares_block.hpp"
#include "member_model.hpp"
#include "parallel.hpp"

namespace lcform::tuning {

namespace {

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

/// What the runs of one member write into: the Jacobian's columns of each
/// run after the double one, each Jet run's residuals, the full Jacobian
/// and the reduction's factorisation. Kept from one evaluation to the next
/// (capacity only: every run overwrites what it uses), because a training
/// scenario's buffers are megabytes and fresh ones cost page faults: about
/// a tenth of a tuning run's CPU time (perf) before they were kept.
struct SetEvaluator::Buffers {
  struct Member {
    std::vector<std::vector<double>> columns;        // per run after the first: m x (its parameters), row-major
    std::vector<std::vector<Jet>> jet_residuals;     // per Jet run: m
    std::vector<double> jacobian;                    // m x n, row-major (when the caller does not keep it)
    BlockReduction reduction;
  };
  std::vector<Member> members;
};

SetEvaluator::SetEvaluator(const StrategyRegistry& registry, std::vector<MemberModel> members,
                           const std::vector<TunedParameter>& parameters, const BackendOptions& options)
    : registry_(registry), members_(std::move(members)), parameters_(parameters), options_(options) {}

SetEvaluator::SetEvaluator(const SetEvaluator& other)
    : registry_(other.registry_), members_(other.members_), parameters_(other.parameters_), options_(other.options_),
      weights_(other.weights_), scales_(other.scales_) {}

SetEvaluator::~SetEvaluator() = default;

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
  sim.set_step_timing(false);  // the tuner reports no step times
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

/// One member's runs at one point: the double run (values and outcome),
/// then the Jet runs (up to kJetSize automatic parameters each), then a
/// central difference per numeric parameter. Each run writes only its own
/// slot; finish() puts them together once all have ended.
struct SetEvaluator::MemberRuns {
  std::size_t member = 0;
  bool jacobian = false;
  std::vector<int> automatic, numeric;  // parameter indices
  int jet_runs = 0;
  int count = 1;                        // 1 + jet_runs + numeric.size()
  std::vector<double>* residuals = nullptr;
  MemberOutcome* outcome = nullptr;
  bool ok = false;                      // the double run finished with finite residuals
  Buffers::Member* buffers = nullptr;   // where the runs write (their columns) and finish() works
  std::atomic<int> remaining{0};        // runs not ended yet (the last one to end finishes the member)
};

void SetEvaluator::plan_runs(MemberRuns& runs, std::size_t i, bool jacobian, std::vector<double>* residuals,
                             MemberOutcome* outcome) const {
  const MemberModel& mm = members_[i];
  runs.member = i;
  runs.jacobian = jacobian;
  runs.residuals = residuals;
  runs.outcome = outcome;
  if (jacobian)
    for (int p = 0; p < num_parameters(); ++p)
      (mm.bindings[static_cast<std::size_t>(p)].automatic ? runs.automatic : runs.numeric).push_back(p);
  runs.jet_runs = static_cast<int>((runs.automatic.size() + kJetSize - 1) / kJetSize);
  runs.count = 1 + runs.jet_runs + static_cast<int>(runs.numeric.size());
  runs.buffers->columns.resize(static_cast<std::size_t>(runs.count - 1));
  runs.buffers->jet_residuals.resize(static_cast<std::size_t>(runs.jet_runs));
  runs.remaining = runs.count;
}

void SetEvaluator::run(MemberRuns& runs, int k, const double* x, bool report) const {
  const MemberModel& mm = members_[runs.member];
  const int m = mm.cost.layout.total;
  const auto um = static_cast<std::size_t>(m);
  if (k == 0) {
    runs.residuals->assign(um, 0.0);
    try {
      runs.ok = residuals_at(mm, scenario_at(mm, x), runs.residuals->data(), runs.outcome, report);
    } catch (const ScenarioError&) {
      runs.ok = false;  // a scenario that no longer loads at x
    }
    return;
  }
  std::vector<double>& out = runs.buffers->columns[static_cast<std::size_t>(k - 1)];
  if (k <= runs.jet_runs) {
    // Exact derivatives: these parameters' options run on Jets.
    const std::size_t first = static_cast<std::size_t>(k - 1) * kJetSize;
    const std::size_t last = std::min(runs.automatic.size(), first + kJetSize);
    Scenario s;
    try {
      s = scenario_at(mm, x);
    } catch (const ScenarioError&) {
      return;  // the double run fails as well
    }
    ScalarSeeds seeds;
    for (std::size_t c = first; c < last; ++c) {
      const int p = runs.automatic[c];
      for (const auto& [slot, name] : mm.bindings[static_cast<std::size_t>(p)].options)
        seeds[slot].push_back({name, Jet(x[p], static_cast<int>(c - first))});
    }
    std::vector<Jet>& rj = runs.buffers->jet_residuals[static_cast<std::size_t>(k - 1)];
    rj.assign(um, Jet(0.0));
    BasicSimulator<Jet> sim(s, registry_, seeds);
    sim.set_step_timing(false);
    CostObserver<Jet> cost(mm.cost, s, rj.data());
    BasicStepObserver<Jet>* observers[] = {&cost};
    ++rollouts_;
    sim.run(observers);
    const std::size_t width = last - first;
    out.resize(um * width);
    for (std::size_t row = 0; row < um; ++row)
      for (std::size_t c = 0; c < width; ++c) out[row * width + c] = rj[row].v[static_cast<int>(c)];
    return;
  }
  // A central difference, one-sided at a bound.
  const int p = runs.numeric[static_cast<std::size_t>(k - 1 - runs.jet_runs)];
  const int n = num_parameters();
  const ParameterSpec& ps = parameters_[static_cast<std::size_t>(p)].spec;
  const double h = options_.numeric_step * std::max(1.0, std::abs(x[p]));
  const double hi = std::min(ps.max, x[p] + h), lo = std::max(ps.min, x[p] - h);
  std::vector<double> xp(x, x + n), rp(um), rm(um);
  MemberOutcome ignored;
  bool ok = true;
  for (auto [value, r] : {std::pair{hi, &rp}, std::pair{lo, &rm}}) {
    xp[static_cast<std::size_t>(p)] = value;
    try {
      ok = ok && residuals_at(mm, scenario_at(mm, xp.data()), r->data(), &ignored, false);
    } catch (const ScenarioError&) {
      ok = false;
    }
  }
  out.resize(um);
  for (std::size_t row = 0; row < um; ++row)
    out[row] = ok ? (rp[row] - rm[row]) / (hi - lo) : std::numeric_limits<double>::quiet_NaN();
}

void SetEvaluator::finish(MemberRuns& runs, std::vector<double>* jacobian, std::vector<double>* reduced_residuals,
                          std::vector<double>* reduced_jacobian) const {
  const int m = members_[runs.member].cost.layout.total;
  const int n = num_parameters();
  const auto um = static_cast<std::size_t>(m), un = static_cast<std::size_t>(n);
  if (!runs.ok) {
    // A run that does not finish (a scenario that no longer loads, a run that
    // diverged): non-finite residuals, which every backend treats as a failed step.
    std::fill(runs.residuals->begin(), runs.residuals->end(), std::numeric_limits<double>::quiet_NaN());
  }
  if (!runs.jacobian) return;
  std::vector<double>& j = jacobian != nullptr ? *jacobian : runs.buffers->jacobian;
  j.assign(um * un, 0.0);
  if (runs.ok) {
    for (int k = 1; k < runs.count; ++k) {
      const std::vector<double>& col = runs.buffers->columns[static_cast<std::size_t>(k - 1)];
      std::vector<int> params;
      if (k <= runs.jet_runs) {
        const std::size_t first = static_cast<std::size_t>(k - 1) * kJetSize;
        params.assign(runs.automatic.begin() + static_cast<std::ptrdiff_t>(first),
                      runs.automatic.begin() + static_cast<std::ptrdiff_t>(std::min(runs.automatic.size(), first + kJetSize)));
      } else {
        params = {runs.numeric[static_cast<std::size_t>(k - 1 - runs.jet_runs)]};
      }
      const std::size_t width = params.size();
      if (col.size() != um * width) continue;  // not run (cannot happen when the double run finished)
      for (std::size_t row = 0; row < um; ++row)
        for (std::size_t c = 0; c < width; ++c) j[row * un + static_cast<std::size_t>(params[c])] = col[row * width + c];
    }
  }
  if (reduced_residuals == nullptr) return;
  if (reducible(m, n)) {
    reduce_block(*runs.residuals, j, n, reduced_residuals, reduced_jacobian, &runs.buffers->reduction);
    if (jacobian != nullptr) jacobian->clear();  // the reduced block replaces it
  } else {
    *reduced_residuals = *runs.residuals;
    *reduced_jacobian = j;
  }
}

void SetEvaluator::evaluate_member(std::size_t i, const double* x, std::vector<double>* residuals,
                                   std::vector<double>* jacobian, MemberOutcome* outcome, bool report) const {
  // Its own buffers: this may run while nothing else of the evaluator does
  // (Ceres' cost function when its cache misses) or beside another member's.
  Buffers::Member buffers;
  MemberRuns runs;
  runs.buffers = &buffers;
  plan_runs(runs, i, jacobian != nullptr, residuals, outcome);
  for (int k = 0; k < runs.count; ++k) run(runs, k, x, report);
  finish(runs, jacobian, nullptr, nullptr);
}

void SetEvaluator::member_sums(std::size_t i, const std::vector<double>& r, double* total,
                               std::array<double, kNumCostTerms>* own, std::vector<double>* per_constraint) const {
  const CostModel& m = members_[i].cost;
  *total = 0.0;
  *own = {};
  per_constraint->clear();
  for (const ResidualLayout::Block& b : m.layout.blocks) {
    double sum = 0.0;
    for (int k = b.offset; k < b.offset + b.count; ++k) sum += r[static_cast<std::size_t>(k)] * r[static_cast<std::size_t>(k)];
    (*own)[static_cast<std::size_t>(b.term)] = sum;  // one block per term
    *total += sum;
    if (b.term == CostTerm::formation) {
      per_constraint->assign(static_cast<std::size_t>(b.per_step), 0.0);
      for (int k = 0; k < b.count; ++k)
        (*per_constraint)[static_cast<std::size_t>(k % b.per_step)] +=
            r[static_cast<std::size_t>(b.offset + k)] * r[static_cast<std::size_t>(b.offset + k)];
    }
  }
}

SetEvaluation SetEvaluator::evaluate(const double* x, bool jacobians, bool report, bool reduce) const {
  SetEvaluation e;
  evaluate_into(e, x, jacobians, report, reduce);
  return e;
}

void SetEvaluator::evaluate_into(SetEvaluation& e, const double* x, bool jacobians, bool report, bool reduce) const {
  if (evaluating_.exchange(true)) throw std::logic_error("SetEvaluator::evaluate: called again while it runs (copy the evaluator)");
  struct Release {
    std::atomic<bool>& flag;
    ~Release() { flag = false; }
  } release{evaluating_};
  const std::size_t count = members_.size();
  if (!buffers_) buffers_ = std::make_unique<Buffers>();
  buffers_->members.resize(count);
  // Every figure from scratch; the vectors keep their memory.
  e.ok = true;
  e.cost = e.raw_cost = 0.0;
  e.terms = e.raw_terms = e.unweighted = {};
  e.scenario_cost.assign(count, 0.0);
  e.scenario_terms.assign(count, {});
  e.constraint_cost.resize(count);
  e.min_clearance = e.peak_wheel_speed = e.mean_time_to_target = 0.0;
  e.residuals.resize(count);
  e.outcomes.assign(count, MemberOutcome{});
  reduce = reduce && jacobians;
  e.jacobians.resize(jacobians && !reduce ? count : 0);
  e.reduced_residuals.resize(reduce ? count : 0);
  e.reduced_jacobians.resize(reduce ? count : 0);
  // Every run of every member is one task: the longest first (Jet runs, then
  // central differences, then double runs; within each, the members with the
  // longest horizons first), so that the threads end together.
  std::vector<MemberRuns> runs(count);
  std::vector<std::pair<std::size_t, int>> tasks;
  for (std::size_t i = 0; i < count; ++i) {
    runs[i].buffers = &buffers_->members[i];
    plan_runs(runs[i], i, jacobians, &e.residuals[i], &e.outcomes[i]);
  }
  std::vector<std::size_t> longest(count);
  for (std::size_t i = 0; i < count; ++i) longest[i] = i;
  std::stable_sort(longest.begin(), longest.end(),
                   [&](std::size_t a, std::size_t b) { return members_[a].cost.steps > members_[b].cost.steps; });
  for (int kind = 0; kind < 3; ++kind)
    for (std::size_t i : longest)
      for (int k = 0; k < runs[i].count; ++k)
        if ((kind == 0 && k >= 1 && k <= runs[i].jet_runs) || (kind == 1 && k > runs[i].jet_runs) || (kind == 2 && k == 0))
          tasks.push_back({i, k});
  parallel_for(tasks.size(), threads(), [&](std::size_t t) {
    const auto [i, k] = tasks[t];
    MemberRuns& r = runs[i];
    try {
      run(r, k, x, report);
    } catch (...) {
      --r.remaining;  // the exception ends the evaluation; nothing is finished
      throw;
    }
    if (--r.remaining == 0) {
      // The member's last run: put its runs together and sum its terms here,
      // on the evaluation's threads (each sum in a fixed order).
      finish(r, jacobians && !reduce ? &e.jacobians[i] : nullptr, reduce ? &e.reduced_residuals[i] : nullptr,
             reduce ? &e.reduced_jacobians[i] : nullptr);
      member_sums(i, e.residuals[i], &e.scenario_cost[i], &e.scenario_terms[i], &e.constraint_cost[i]);
    }
  });
  // Sums in scenario order, whatever thread computed what.
  e.min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    for (int t = 0; t < kNumCostTerms; ++t) e.terms[static_cast<std::size_t>(t)] += e.scenario_terms[i][static_cast<std::size_t>(t)];
    const double total = e.scenario_cost[i];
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
}

}  // namespace lcform::tuning
