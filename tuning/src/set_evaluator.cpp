// Evaluating a set of scenarios at a parameter vector: residuals by the
// double rollout, Jacobian columns by automatic differentiation (Jets of
// kJetSize parameters, in chunks) or central differences (rebuilding the
// scenario), scenarios in parallel on a few std::threads, sums in a fixed order.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>

#include "lcform/core/scenario_io.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/tuning/tuning_problem.hpp"

namespace lcform::tuning {

namespace {

constexpr int kJetSize = 4;
using Jet = ceres::Jet<double, kJetSize>;

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// Runs fn(i) for i in [0, count) on up to `threads` threads.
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

/// The Simulator-driven evaluation for strategies without a templated law here.
RolloutSummary simulate_with_simulator(const Scenario& scenario, const RolloutModel& m, const StrategyRegistry& registry,
                                       double* residuals) {
  Simulator sim(scenario, registry);
  ResidualWriter<double> out(m, residuals);
  out.init_limit_slots();
  RolloutSummary summary;
  const std::size_t n = m.robots.size();
  std::vector<Pose> pose(n);
  std::vector<Twist> command(n), applied(n);
  for (std::int64_t k = 0; k <= m.steps; ++k) {
    sim.compute_commands();
    const StepFrame& f = sim.frame();
    for (std::size_t i = 0; i < n; ++i) {
      pose[i] = f.robots[i].pose;
      command[i] = f.robots[i].command;
      applied[i] = f.robots[i].applied;
    }
    out.leader_distance(k, pose[0]);
    if (k == m.steps) break;
    if (out.wants(CostTerm::tracking)) {
      out.put(CostTerm::tracking, k, 0, f.leader.error.e1);
      out.put(CostTerm::tracking, k, 1, f.leader.error.e2);
    }
    if (out.wants(CostTerm::formation)) {
      for (std::size_t c = 0; c < m.constraints.size(); ++c) {
        const ConstraintSample& s = f.constraints[c];
        const bool bearing = m.constraints[c].kind == ConstraintKind::bearing;
        out.put(CostTerm::formation, k, static_cast<int>(c),
                bearing ? m.constraints[c].scale * wrap_angle(s.value - s.setpoint) : s.value - s.setpoint);
      }
    }
    out.robot_terms(k, pose.data(), command.data(), applied.data(), &summary);
    sim.integrate();
  }
  out.finish(&summary);
  return summary;
}

}  // namespace

SetEvaluator::SetEvaluator(const StrategyRegistry& registry, std::vector<MemberModel> members,
                           const std::vector<TunedParameter>& parameters, const BackendOptions& options)
    : registry_(registry), members_(std::move(members)), parameters_(parameters), options_(options) {}

RolloutModel SetEvaluator::model_at(const MemberModel& mm, const double* x) const {
  if (!mm.rebuild) return mm.model;
  LoadOptions o;
  o.overrides = mm.member.overrides;
  for (std::size_t p = 0; p < parameters_.size(); ++p)
    o.overrides.push_back(Override{parameters_[p].spec.key, number_text(x[p])});
  const Scenario s = load_scenario_text(mm.member.text, mm.member.file_name, registry_, o);
  RolloutModel m = build_rollout_model(s, registry_, mm.model.weights, mm.model.steps, &mm.model.layout);
  m.fit_target = mm.model.fit_target;
  if (static_cast<int>(m.robots.size()) != static_cast<int>(mm.model.robots.size()) ||
      m.constraints.size() != mm.model.constraints.size() || m.obstacles.size() != mm.model.obstacles.size())
    throw std::runtime_error(mm.member.label + ": a tuned parameter changes the scenario's structure");
  return m;
}

void SetEvaluator::residuals_at(const MemberModel& mm, const RolloutModel& model, const double* x, double* r,
                                RolloutSummary* summary) const {
  ++rollouts_;
  if (!model.templated) {
    LoadOptions o;
    o.overrides = mm.member.overrides;
    for (std::size_t p = 0; p < parameters_.size(); ++p)
      o.overrides.push_back(Override{parameters_[p].spec.key, number_text(x[p])});
    const Scenario s = load_scenario_text(mm.member.text, mm.member.file_name, registry_, o);
    *summary = simulate_with_simulator(s, model, registry_, r);
    return;
  }
  RolloutGains<double> g = gains_from_model<double>(model);
  for (std::size_t p = 0; p < parameters_.size(); ++p)
    for (const GainTarget& t : mm.targets[p]) set_gain(g, model, t, x[p]);
  *summary = simulate_rollout(model, g, r);
}

void SetEvaluator::evaluate_member(std::size_t i, const double* x, std::vector<double>* residuals,
                                   std::vector<double>* jacobian, RolloutSummary* summary) const {
  const MemberModel& mm = members_[i];
  const int m = mm.model.layout.total;
  const int n = num_parameters();
  const RolloutModel model = model_at(mm, x);
  residuals->assign(static_cast<std::size_t>(m), 0.0);
  residuals_at(mm, model, x, residuals->data(), summary);
  if (jacobian == nullptr) return;
  jacobian->assign(static_cast<std::size_t>(m) * static_cast<std::size_t>(n), 0.0);

  // Automatic differentiation: the parameters that drive templated gains, kJetSize at a time.
  std::vector<int> automatic, numeric;
  for (int p = 0; p < n; ++p) (model.templated && !mm.targets[static_cast<std::size_t>(p)].empty() ? automatic : numeric).push_back(p);
  std::vector<Jet> rj(static_cast<std::size_t>(m));
  for (std::size_t first = 0; first < automatic.size(); first += kJetSize) {
    RolloutGains<Jet> g = gains_from_model<Jet>(model);
    for (int p = 0; p < n; ++p) {
      const auto pos = std::find(automatic.begin(), automatic.end(), p) - automatic.begin();
      const bool in_chunk = pos >= static_cast<long>(first) && pos < static_cast<long>(first + kJetSize);
      const Jet value = in_chunk ? Jet(x[p], static_cast<int>(pos - static_cast<long>(first))) : Jet(x[p]);
      for (const GainTarget& t : mm.targets[static_cast<std::size_t>(p)]) set_gain(g, model, t, value);
    }
    ++rollouts_;
    simulate_rollout(model, g, rj.data());
    for (std::size_t c = first; c < std::min(automatic.size(), first + kJetSize); ++c)
      for (int row = 0; row < m; ++row)
        (*jacobian)[static_cast<std::size_t>(row) * n + automatic[c]] = rj[static_cast<std::size_t>(row)].v[c - first];
  }
  // Central differences for the rest, one-sided at a bound.
  std::vector<double> xp(x, x + n), rp(static_cast<std::size_t>(m)), rm(static_cast<std::size_t>(m));
  for (int p : numeric) {
    const ParameterSpec& ps = parameters_[static_cast<std::size_t>(p)].spec;
    const double h = options_.numeric_step * std::max(1.0, std::abs(x[p]));
    const double hi = std::min(ps.max, x[p] + h), lo = std::max(ps.min, x[p] - h);
    RolloutSummary ignored;
    xp[static_cast<std::size_t>(p)] = hi;
    residuals_at(mm, model_at(mm, xp.data()), xp.data(), rp.data(), &ignored);
    xp[static_cast<std::size_t>(p)] = lo;
    residuals_at(mm, model_at(mm, xp.data()), xp.data(), rm.data(), &ignored);
    xp[static_cast<std::size_t>(p)] = x[p];
    for (int row = 0; row < m; ++row)
      (*jacobian)[static_cast<std::size_t>(row) * n + p] = (rp[static_cast<std::size_t>(row)] - rm[static_cast<std::size_t>(row)]) / (hi - lo);
  }
}

SetEvaluation SetEvaluator::evaluate(const double* x, bool jacobians) const {
  SetEvaluation e;
  const std::size_t count = members_.size();
  e.residuals.resize(count);
  if (jacobians) e.jacobians.resize(count);
  std::vector<RolloutSummary> summaries(count);
  const int threads = options_.threads > 0 ? options_.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  parallel_for(count, threads, [&](std::size_t i) {
    evaluate_member(i, x, &e.residuals[i], jacobians ? &e.jacobians[i] : nullptr, &summaries[i]);
  });
  // Sums in scenario order, whatever thread computed what.
  e.min_clearance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    const RolloutModel& m = members_[i].model;
    const std::vector<double>& r = e.residuals[i];
    double total = 0.0;
    for (const ResidualLayout::Block& b : m.layout.blocks) {
      double s = 0.0;
      for (int k = b.offset; k < b.offset + b.count; ++k) s += r[static_cast<std::size_t>(k)] * r[static_cast<std::size_t>(k)];
      e.terms[static_cast<int>(b.term)] += s;
      total += s;
      if (b.term == CostTerm::formation) {
        std::vector<double> per(static_cast<std::size_t>(b.per_step), 0.0);
        for (int k = 0; k < b.count; ++k) per[static_cast<std::size_t>(k % b.per_step)] += r[static_cast<std::size_t>(b.offset + k)] * r[static_cast<std::size_t>(b.offset + k)];
        e.constraint_cost.push_back(per);
      }
    }
    e.scenario_cost.push_back(total);
    e.cost += total;
    e.min_clearance = std::min(e.min_clearance, summaries[i].min_clearance);
    e.peak_wheel_speed = std::max(e.peak_wheel_speed, summaries[i].peak_wheel_speed);
    e.mean_time_to_target += summaries[i].time_to_target / static_cast<double>(count);
  }
  return e;
}

std::vector<std::vector<Pose>> simulator_poses(const Scenario& scenario, const StrategyRegistry& registry,
                                               std::int64_t steps) {
  Simulator sim(scenario, registry);
  std::vector<std::vector<Pose>> out;
  for (std::int64_t k = 0; k <= steps; ++k) {
    out.emplace_back(sim.poses().begin(), sim.poses().end());
    if (k == steps) break;
    sim.compute_commands();
    sim.integrate();
  }
  return out;
}

}  // namespace lcform::tuning
