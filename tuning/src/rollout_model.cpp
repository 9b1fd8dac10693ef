// Building the rollout model of a scenario: its robots and laws as the
// strategies build them (so the values are bit for bit those the Simulator
// uses), the replayed reference, the residual layout, and which gains a
// tuned key drives (by comparing two resolved scenarios).
#include <cmath>

#include "lcform/controllers/kanayama_controller.hpp"
#include "lcform/controllers/separation_bearing_controller.hpp"
#include "lcform/controllers/separation_separation_controller.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/tuning/rollout_model.hpp"

namespace lcform::tuning {

PrecomputedReference precompute_reference(const Scenario& scenario, const StrategyRegistry& registry,
                                          std::int64_t steps) {
  PrecomputedReference out;
  const double dt = scenario.simulation.dt;
  const std::int64_t max_steps = static_cast<std::int64_t>(std::llround(scenario.simulation.duration / dt));
  auto generator = registry.references.find(scenario.reference.type)->create(scenario.reference.params);
  // The set-up of lcform::Simulator's constructor (core/src/simulator.cpp):
  // r_r of seed eq. 15 is a disc about the leader covering every footprint at the start.
  const Pose& p0 = scenario.robots[0].initial_pose;
  double formation_radius = scenario.robots[0].radius;
  for (std::size_t i = 1; i < scenario.robots.size(); ++i) {
    const Pose& p = scenario.robots[i].initial_pose;
    formation_radius = std::max(formation_radius, std::hypot(p.x - p0.x, p.y - p0.y) + scenario.robots[i].radius);
  }
  PlanningProblem problem;
  problem.world = &scenario.world;
  problem.leader_start = p0;
  problem.formation_radius = formation_radius;
  problem.dt = dt;
  problem.seed = scenario.seed;
  const SetupResult setup = generator->setup(problem);
  if (!setup.ok) {
    out.ok = false;
    out.message = setup.message;
    return out;
  }
  for (std::int64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    out.at.push_back(generator->reference(t, p0));
    const Reference& r = out.at.back();
    if (r.mode == ReferenceMode::arrived && out.arrival_step < 0) out.arrival_step = k;
    if (out.arrival_step < 0 && k > 0) {
      const Pose& q = out.at[static_cast<std::size_t>(k - 1)].pose;
      out.path_length += std::hypot(r.pose.x - q.x, r.pose.y - q.y);
    }
    if (steps >= 0 ? k >= steps : (out.arrival_step >= 0 || k >= max_steps)) break;
    generator->advance(t, dt);
  }
  return out;
}

std::int64_t horizon_steps(const Scenario& scenario, const PrecomputedReference& reference, double tail) {
  const double dt = scenario.simulation.dt;
  const std::int64_t max_steps = static_cast<std::int64_t>(std::llround(scenario.simulation.duration / dt));
  if (reference.arrival_step < 0) return max_steps;
  return std::min(max_steps, reference.arrival_step + static_cast<std::int64_t>(std::llround(tail / dt)));
}

namespace {

ResidualLayout make_layout(const RolloutModel& m) {
  ResidualLayout layout;
  const int n = static_cast<int>(m.robots.size());
  for (const RobotModel& r : m.robots) {
    const std::array<bool, 3> used = {std::isfinite(r.limits.wheel_speed_max), std::isfinite(r.limits.v_max),
                                      std::isfinite(r.limits.omega_max)};
    layout.limit_used.push_back(used);
    for (bool u : used) layout.limits_per_step += u ? 1 : 0;
  }
  auto per_step = [&](CostTerm t) {
    switch (t) {
      case CostTerm::tracking: return 2;
      case CostTerm::formation: return static_cast<int>(m.constraints.size());
      case CostTerm::effort: return 2 * n;
      case CostTerm::limit_violation: return layout.limits_per_step;
      case CostTerm::clearance_barrier: return n * static_cast<int>(m.obstacles.size());
      case CostTerm::trajectory_fit: return 2 * n;
      case CostTerm::time_to_target: return 0;
    }
    return 0;
  };
  for (int t = 0; t < kNumCostTerms; ++t) {
    const CostTerm term = static_cast<CostTerm>(t);
    if (!(m.weights.weight(term) > 0.0)) continue;
    ResidualLayout::Block b;
    b.term = term;
    b.offset = layout.total;
    b.per_step = per_step(term);
    if (term == CostTerm::time_to_target) {
      if (!m.target) continue;
      b.count = 1;
    } else {
      if (b.per_step == 0) continue;
      b.count = b.per_step * static_cast<int>(m.steps);
    }
    layout.total += b.count;
    layout.blocks.push_back(b);
  }
  return layout;
}

}  // namespace

RolloutModel build_rollout_model(const Scenario& scenario, const StrategyRegistry& registry,
                                 const CostWeights& weights, std::int64_t steps, const ResidualLayout* layout_from) {
  using namespace controllers;
  RolloutModel m;
  m.dt = scenario.simulation.dt;
  m.integrator = scenario.simulation.integrator;
  m.steps = steps;
  m.weights = weights;
  for (const RobotSpec& r : scenario.robots)
    m.robots.push_back({r.initial_pose, r.head_offset, r.radius, r.half_wheel_separation(), r.limits});
  if (scenario.tracking.type == "kanayama") {
    const auto o = KanayamaController::param_table().build(scenario.tracking.params);
    m.tracking = KanayamaGains{o.k1, o.k2, o.k3};
  } else {
    m.templated = false;
  }
  std::vector<Pose> starts;
  for (const RobotModel& r : m.robots) starts.push_back(r.start);
  for (const FollowerConfig& f : scenario.followers) {
    FollowerModel fm;
    fm.robot = f.robot;
    fm.leader_a = f.leaders.empty() ? -1 : f.leaders[0];
    fm.leader_b = f.leaders.size() > 1 ? f.leaders[1] : -1;
    if (f.law.type == "separation_bearing") {
      fm.kind = LawKind::separation_bearing;
      fm.bearing = SeparationBearingController(SeparationBearingController::param_table().build(f.law.params)).law();
    } else if (f.law.type == "separation_separation") {
      fm.kind = LawKind::separation_separation;
      fm.distance =
          SeparationSeparationController(SeparationSeparationController::param_table().build(f.law.params)).law();
    } else {
      m.templated = false;
    }
    m.followers.push_back(fm);
    // Constraint labels and set-points as the strategy reports them (one call at the start poses).
    auto law = registry.formations.find(f.law.type)->create(f.law.params);
    law->setup(FollowerGeometry{scenario.robots[static_cast<std::size_t>(f.robot)].head_offset});
    std::vector<LeaderState> leaders;
    for (int l : f.leaders) leaders.push_back({starts[static_cast<std::size_t>(l)], Twist{}});
    std::vector<ConstraintSample> samples(static_cast<std::size_t>(law->num_constraints()));
    law->command(starts[static_cast<std::size_t>(f.robot)], leaders, samples);
    if (law->num_constraints() != 2) m.templated = false;
    const std::size_t first = m.constraints.size();
    for (int c = 0; c < law->num_constraints(); ++c) {
      const ConstraintInfo info = law->constraint(c);
      ConstraintModel cm{f.robot, f.leaders[static_cast<std::size_t>(info.leader_slot)], info.kind, 1.0};
      m.constraints.push_back(cm);
    }
    // A bearing error [rad] counts as the arc it moves the head by at the pair's distance set-point [m].
    for (std::size_t c = first; c < m.constraints.size(); ++c) {
      if (m.constraints[c].kind != ConstraintKind::bearing) continue;
      for (std::size_t e = first; e < m.constraints.size(); ++e)
        if (m.constraints[e].kind == ConstraintKind::distance && m.constraints[e].leader_robot == m.constraints[c].leader_robot)
          m.constraints[c].scale = samples[e - first].setpoint;
    }
  }
  for (const Obstacle& o : scenario.world.obstacles) {
    ClearanceShape s;
    if (const auto* c = std::get_if<Circle>(&o.shape)) {
      s.center = c->center;
      s.radius = c->radius;
    } else if (const auto* b = std::get_if<Box>(&o.shape)) {
      s.is_circle = false;
      s.vertices = box_corners(*b);
    } else {
      s.is_circle = false;
      s.vertices = std::get<ConvexPolygon>(o.shape).vertices;
    }
    m.obstacles.push_back(s);
  }
  m.target = scenario.world.target;
  m.arrival_radius = scenario.world.arrival_radius;
  m.reference = precompute_reference(scenario, registry, steps);
  if (m.reference.arrival_step > 0)
    m.nominal_speed = m.reference.path_length / (static_cast<double>(m.reference.arrival_step) * m.dt);
  else if (!m.reference.at.empty() && m.reference.at.front().v > 0.0)
    m.nominal_speed = m.reference.at.front().v;
  if (!(m.nominal_speed > 1e-6)) m.nominal_speed = 0.2;
  m.layout = layout_from != nullptr ? *layout_from : make_layout(m);
  return m;
}

double gain_value(const RolloutModel& m, const GainTarget& t) {
  if (t.follower < 0) return t.gain == 0 ? m.tracking.k1 : t.gain == 1 ? m.tracking.k2 : m.tracking.k3;
  const FollowerModel& f = m.followers[static_cast<std::size_t>(t.follower)];
  if (f.kind == LawKind::separation_bearing) return t.gain == 0 ? f.bearing.k_l : f.bearing.k_psi;
  return t.gain == 0 ? f.distance.k_a : f.distance.k_b;
}

namespace {

/// Names of the double parameters that differ between two strategy configs.
std::vector<std::string> changed(const StrategyConfig& a, const StrategyConfig& b) {
  std::vector<std::string> out;
  for (const auto& [name, va] : a.params) {
    const auto it = b.params.find(name);
    if (it == b.params.end() || format_value(va) != format_value(it->second)) out.push_back(name);
    else if (const double* x = std::get_if<double>(&va); x && *x != std::get<double>(it->second)) out.push_back(name);
  }
  return out;
}

double param(const StrategyConfig& c, const std::string& name) { return std::get<double>(c.params.at(name)); }

}  // namespace

std::vector<GainTarget> find_gain_targets(const std::string& text, const std::string& file_name,
                                          const std::vector<Override>& base_overrides, const std::string& key,
                                          double value_a, double value_b, const StrategyRegistry& registry) {
  auto load = [&](double v) {
    LoadOptions o;
    o.overrides = base_overrides;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    o.overrides.push_back(Override{key, buf});
    return load_scenario_text(text, file_name, registry, o);
  };
  const Scenario a = load(value_a);
  Scenario b = load(value_b);
  std::vector<GainTarget> targets;
  // A gain the rollout differentiates takes the key's value exactly.
  auto identity = [&](const StrategyConfig& ca, const StrategyConfig& cb, const std::string& name) {
    return param(ca, name) == value_a && param(cb, name) == value_b;
  };
  if (a.tracking.type != b.tracking.type || a.followers.size() != b.followers.size()) return {};
  for (const std::string& name : changed(a.tracking, b.tracking)) {
    const int gain = name == "k1" ? 0 : name == "k2" ? 1 : name == "k3" ? 2 : -1;
    if (a.tracking.type != "kanayama" || gain < 0 || !identity(a.tracking, b.tracking, name)) return {};
    targets.push_back({-1, gain});
  }
  for (std::size_t f = 0; f < a.followers.size(); ++f) {
    const StrategyConfig& la = a.followers[f].law;
    const StrategyConfig& lb = b.followers[f].law;
    if (la.type != lb.type) return {};
    for (const std::string& name : changed(la, lb)) {
      int gain = -1;
      if (la.type == "separation_bearing") gain = name == "k_l" ? 0 : name == "k_psi" ? 1 : -1;
      if (la.type == "separation_separation") gain = name == "k_a" ? 0 : name == "k_b" ? 1 : -1;
      if (gain < 0 || !identity(la, lb, name)) return {};
      targets.push_back({static_cast<int>(f), gain});
    }
  }
  // Nothing else may change (a set-point moving a start placement, say).
  b.tracking = a.tracking;
  for (std::size_t f = 0; f < a.followers.size(); ++f) b.followers[f].law = a.followers[f].law;
  if (write_scenario_yaml(a) != write_scenario_yaml(b)) return {};
  return targets;
}

}  // namespace lcform::tuning
