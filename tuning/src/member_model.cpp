// Preparing one scenario of a tuning set (tuning_problem.hpp): its horizon,
// how each tuned parameter reaches it, its cost model, all decided once at
// the initial values, before the optimisation.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lcform/core/scenario_io.hpp"
#include "lcform/core/simulator.hpp"
#include "member_model.hpp"

namespace lcform::tuning {

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<Override> with_values(std::vector<Override> base, const std::vector<TunedParameter>& parameters,
                                  const double* x) {
  for (std::size_t p = 0; p < parameters.size(); ++p)
    for (const std::string& key : parameters[p].spec.keys) base.push_back(Override{key, number_text(x[p]), ""});
  return base;
}

Scenario load_member(const ScenarioMember& member, const std::vector<Override>& overrides,
                     const StrategyRegistry& registry) {
  LoadOptions o;
  o.overrides = overrides;
  Scenario s = load_scenario_text(member.text, member.file_name, registry, o);
  if (s.teams.size() != 1)
    throw ScenarioError({ScenarioIssue{member.file_name, "teams", ErrorKind::infeasible,
                                       "the tuner takes single-formation scenarios: its cost follows one leader", -1, -1}});
  return s;
}

namespace {

ScenarioError issue(const TuningSpec& spec, const std::string& key, ErrorKind kind, const std::string& reason) {
  return ScenarioError({ScenarioIssue{spec.source, key, kind, reason, -1, -1}});
}

std::string reasons_of(const ScenarioError& e) {
  std::string out;
  for (const ScenarioIssue& i : e.issues()) out += (out.empty() ? "" : "; ") + i.message();
  return out;
}

/// The options that differ between two configs of the same strategy instance.
std::vector<std::string> changed_options(const StrategyConfig& a, const StrategyConfig& b) {
  std::vector<std::string> out;
  for (const auto& [name, va] : a.params) {
    const auto it = b.params.find(name);
    if (it == b.params.end()) {
      out.push_back(name);
    } else if (const double* x = std::get_if<double>(&va); x && std::holds_alternative<double>(it->second)) {
      if (*x != std::get<double>(it->second)) out.push_back(name);
    } else if (format_value(va) != format_value(it->second)) {
      out.push_back(name);
    }
  }
  return out;
}

template <class Registry>
const ParamInfo* declared(const Registry& registry, const std::string& type, const std::string& name) {
  const auto* entry = registry.find(type);
  if (entry == nullptr) return nullptr;
  for (const ParamInfo& p : entry->params)
    if (p.name == name) return &p;
  return nullptr;
}

/// The reference's arrival step at the initial values and the reference's
/// path length up to it (for the time-to-target extrapolation).
class ReferenceArrival final : public StepObserver {
 public:
  void on_step(const Simulator& /*simulator*/, const StepFrame& frame) override {
    const Reference& r = frame.leader().reference;
    if (arrival < 0 && frame.step > 0) length += std::hypot(r.pose.x - last.x, r.pose.y - last.y);
    if (arrival < 0 && r.mode == ReferenceMode::arrived) arrival = frame.step;
    if (frame.step == 0) first_speed = r.v;
    last = {r.pose.x, r.pose.y};
  }
  std::int64_t arrival = -1;
  double length = 0.0;
  double first_speed = 0.0;
  Vec2 last;
};

}  // namespace

Binding bind_parameter(const ScenarioMember& member, const std::vector<Override>& base, const ParameterSpec& p,
                       double a, double b, const StrategyRegistry& registry) {
  Binding out;
  auto at = [&](double v) {
    std::vector<Override> o = base;
    for (const std::string& key : p.keys) o.push_back(Override{key, number_text(v), ""});
    return load_member(member, o, registry);
  };
  const Scenario sa = at(a);
  Scenario sb = at(b);
  if (sa.teams[0].tracking.type != sb.teams[0].tracking.type || sa.teams[0].reference.type != sb.teams[0].reference.type ||
      sa.teams[0].followers.size() != sb.teams[0].followers.size() || sa.faults.size() != sb.faults.size() ||
      sa.robots.size() != sb.robots.size()) {
    out.error = "the keys change which strategies the scenario uses";
    return out;
  }
  struct Changed {
    std::optional<StrategySlot> slot;  // empty: the reference generator
    std::string name;
    const ParamInfo* info = nullptr;
    double value_a = 0.0, value_b = 0.0;
    bool numeric = true;
  };
  std::vector<Changed> changed;
  auto collect = [&](std::optional<StrategySlot> slot, const StrategyConfig& ca, const StrategyConfig& cb,
                     const ParamInfo* (*find)(const StrategyRegistry&, const std::string&, const std::string&)) {
    if (ca.type != cb.type) return false;
    for (const std::string& name : changed_options(ca, cb)) {
      Changed c{slot, name, find(registry, ca.type, name)};
      const auto ia = ca.params.find(name), ib = cb.params.find(name);
      c.numeric = ia != ca.params.end() && ib != cb.params.end() && std::holds_alternative<double>(ia->second) &&
                  std::holds_alternative<double>(ib->second);
      if (c.numeric) {
        c.value_a = std::get<double>(ia->second);
        c.value_b = std::get<double>(ib->second);
      }
      changed.push_back(c);
    }
    return true;
  };
  const TeamConfig& ta = sa.teams[0];
  TeamConfig& tb = sb.teams[0];
  bool same_types = collect(std::nullopt, ta.reference, tb.reference,
                            [](const StrategyRegistry& r, const std::string& t, const std::string& n) {
                              return declared(r.references, t, n);
                            });
  same_types = same_types && collect(StrategySlot{StrategySlot::Kind::tracking, 0}, ta.tracking, tb.tracking,
                                     [](const StrategyRegistry& r, const std::string& t, const std::string& n) {
                                       return declared(r.trackers, t, n);
                                     });
  for (std::size_t f = 0; f < ta.followers.size(); ++f)
    same_types = same_types && ta.followers[f].robot == tb.followers[f].robot &&
                 collect(StrategySlot{StrategySlot::Kind::follower_law, ta.followers[f].robot}, ta.followers[f].law,
                         tb.followers[f].law, [](const StrategyRegistry& r, const std::string& t, const std::string& n) {
                           return declared(r.formations, t, n);
                         });
  for (std::size_t i = 0; i < sa.robots.size(); ++i)
    same_types = same_types && collect(StrategySlot{StrategySlot::Kind::filter, static_cast<int>(i)},
                                       sa.robots[i].safety_filter, sb.robots[i].safety_filter,
                                       [](const StrategyRegistry& r, const std::string& t, const std::string& n) {
                                         return declared(r.filters, t, n);
                                       });
  for (std::size_t f = 0; f < sa.faults.size(); ++f)
    same_types = same_types && collect(StrategySlot{StrategySlot::Kind::fault, static_cast<int>(f)}, sa.faults[f],
                                       sb.faults[f], [](const StrategyRegistry& r, const std::string& t,
                                                        const std::string& n) { return declared(r.faults, t, n); });
  if (!same_types) {
    out.error = "the keys change which strategies the scenario uses";
    return out;
  }
  if (changed.empty()) {
    out.error = "names no tunable option of a strategy (only strategy options declared tunable can be tuned; "
                "`lcform list` shows them)";
    return out;
  }
  out.declared = Range::any();
  for (const Changed& c : changed) {
    const std::string where = c.slot ? c.name : "leader.reference." + c.name;
    if (c.info == nullptr || !c.info->tunable || !c.numeric) {
      out.error = "sets option '" + c.name + "', which its strategy does not declare tunable";
      return out;
    }
    out.declared.min = std::max(out.declared.min, c.info->range.min);
    out.declared.max = std::min(out.declared.max, c.info->range.max);
    out.declared.min_open = out.declared.min_open || (c.info->range.min_open && c.info->range.min == out.declared.min);
    out.declared.max_open = out.declared.max_open || (c.info->range.max_open && c.info->range.max == out.declared.max);
  }
  // Automatic only if the keys set each option to their value and change nothing else.
  bool identity = true, reference = false;
  for (const Changed& c : changed) {
    identity = identity && c.value_a == a && c.value_b == b;
    reference = reference || !c.slot;
  }
  tb.reference = ta.reference;
  tb.tracking = ta.tracking;
  for (std::size_t f = 0; f < ta.followers.size(); ++f) tb.followers[f].law = ta.followers[f].law;
  for (std::size_t i = 0; i < sa.robots.size(); ++i) sb.robots[i].safety_filter = sa.robots[i].safety_filter;
  for (std::size_t f = 0; f < sa.faults.size(); ++f) sb.faults[f] = sa.faults[f];
  const bool only_options = write_scenario_yaml(sa) == write_scenario_yaml(sb);
  if (reference) {
    out.binding.numeric_reason = "a reference generator's option: the reference is computed on values";
  } else if (!identity) {
    out.binding.numeric_reason = "the keys do not set the options to their own value";
  } else if (!only_options) {
    out.binding.numeric_reason = "the keys change more than strategy options (e.g. starts placed on set-points)";
  } else {
    for (const Changed& c : changed) out.binding.options.push_back({*c.slot, c.name});
  }
  return out;
}

MemberModel make_member(const ScenarioMember& member, const std::string& set_key, const TuningSpec& spec,
                        const std::vector<TunedParameter>& parameters, const StrategyRegistry& registry,
                        std::vector<Range>* declared) {
  MemberModel mm;
  mm.member = member;
  std::vector<double> x0;
  for (const TunedParameter& p : parameters) x0.push_back(p.initial);
  const std::vector<Override> initial = with_values(member.overrides, parameters, x0.data());
  Scenario s0;
  try {
    s0 = load_member(member, initial, registry);
  } catch (const ScenarioError& e) {
    throw issue(spec, set_key, e.issues().front().kind, member.label + " at the initial values: " + reasons_of(e));
  }
  // The horizon: the reference's arrival at the initial values plus the tail.
  Scenario probe_run = s0;
  probe_run.simulation.stop_at_target = false;
  probe_run.simulation.stuck_window = 0.0;
  ReferenceArrival arrival;
  {
    Simulator sim(probe_run, registry);
    if (sim.status() != RunStatus::running)
      throw issue(spec, set_key, ErrorKind::infeasible, member.label + ": " + sim.setup_result().message);
    StepObserver* observers[] = {&arrival};
    sim.run(observers);
  }
  const double dt = s0.simulation.dt;
  const std::int64_t max_steps = static_cast<std::int64_t>(std::llround(s0.simulation.duration / dt));
  const std::int64_t steps =
      arrival.arrival < 0 ? max_steps
                          : std::min(max_steps, arrival.arrival + static_cast<std::int64_t>(std::llround(spec.horizon_tail / dt)));
  mm.horizon = {Override{"simulation.duration", number_text(static_cast<double>(steps) * dt), ""},
                Override{"simulation.stop_at_target", "false", ""},
                Override{"simulation.stuck_window", "0", ""},
                Override{"simulation.stop_on_collision", "false", ""},
                Override{"simulation.record_every", "1", ""}};
  std::vector<Override> base = member.overrides;
  base.insert(base.end(), mm.horizon.begin(), mm.horizon.end());
  mm.scenario = load_member(member, with_values(base, parameters, x0.data()), registry);
  mm.jet_blocker = jet_blocker(mm.scenario, registry);

  // How each parameter reaches this scenario (the others at their initial values).
  for (std::size_t p = 0; p < parameters.size(); ++p) {
    const ParameterSpec& ps = parameters[p].spec;
    std::vector<Override> others = base;
    for (std::size_t q = 0; q < parameters.size(); ++q)
      if (q != p)
        for (const std::string& key : parameters[q].spec.keys) others.push_back(Override{key, number_text(x0[q]), ""});
    Binding b;
    try {
      b = bind_parameter(member, others, ps, ps.min + 0.25 * (ps.max - ps.min), ps.min + 0.75 * (ps.max - ps.min),
                         registry);
    } catch (const ScenarioError& e) {
      b.error = "does not load in " + member.label + " within [min, max]: " + reasons_of(e);
    }
    if (!b.error.empty())
      throw issue(spec, "parameters[" + std::to_string(p) + "]", ErrorKind::infeasible,
                  "'" + ps.name() + "' " + b.error + " (" + member.label + ")");
    ParameterBinding binding = b.binding;
    binding.automatic = !binding.options.empty() && mm.jet_blocker.empty();
    if (!binding.options.empty() && !mm.jet_blocker.empty()) binding.numeric_reason = mm.jet_blocker;
    if (binding.options.empty()) mm.rebuild = true;
    mm.bindings.push_back(binding);
    if (declared != nullptr) declared->push_back(b.declared);
  }

  // Constraint labels and the bearing errors' scale: the pair's distance set-point.
  Simulator sim(mm.scenario, registry);
  sim.compute_controls();
  mm.labels = sim.constraint_labels();
  CostModel& c = mm.cost;
  c.dt = dt;
  c.steps = steps;
  c.weights = spec.cost;
  c.bearing_scale.assign(mm.labels.size(), 0.0);
  for (std::size_t k = 0; k < mm.labels.size(); ++k) {
    if (mm.labels[k].kind != ConstraintKind::bearing) continue;
    c.bearing_scale[k] = 1.0;
    for (std::size_t e = 0; e < mm.labels.size(); ++e)
      if (mm.labels[e].kind == ConstraintKind::distance && mm.labels[e].follower == mm.labels[k].follower &&
          mm.labels[e].leader == mm.labels[k].leader)
        c.bearing_scale[k] = sim.frame().constraints[e].setpoint;
  }
  for (const Obstacle& o : mm.scenario.world.obstacles) c.obstacles.push_back(outline_of(o));
  c.target = mm.scenario.world.target;
  c.arrival_radius = mm.scenario.world.arrival_radius;
  if (arrival.arrival > 0) c.nominal_speed = arrival.length / (static_cast<double>(arrival.arrival) * dt);
  else if (arrival.first_speed > 0.0) c.nominal_speed = arrival.first_speed;
  if (!(c.nominal_speed > 1e-6)) c.nominal_speed = 0.2;
  c.layout = make_layout(mm.scenario, spec.cost, mm.labels.size(), steps);
  if (spec.cost.trajectory_fit > 0.0) {
    // The run to fit: the initial values, then the fit's own overrides (which win).
    std::vector<Override> fo = with_values(base, parameters, x0.data());
    fo.insert(fo.end(), spec.cost.fit_set.begin(), spec.cost.fit_set.end());
    Scenario fit;
    try {
      fit = load_member(member, fo, registry);
    } catch (const ScenarioError& e) {
      throw issue(spec, "cost.trajectory_fit.set", ErrorKind::infeasible, member.label + ": " + reasons_of(e));
    }
    c.fit_target = simulator_poses(fit, registry, steps);
  }
  return mm;
}

std::vector<std::vector<Pose>> simulator_poses(const Scenario& scenario, const StrategyRegistry& registry,
                                               std::int64_t steps) {
  class Poses final : public StepObserver {
   public:
    explicit Poses(std::int64_t steps) : steps_(steps) {}
    void on_step(const Simulator& /*simulator*/, const StepFrame& frame) override {
      if (frame.step > steps_) return;
      std::vector<Pose> row;
      for (const RobotFrame& rf : frame.robots) row.push_back(rf.pose);
      out.push_back(std::move(row));
    }
    std::vector<std::vector<Pose>> out;

   private:
    std::int64_t steps_;
  };
  Scenario s = scenario;
  s.simulation.stop_at_target = false;
  s.simulation.stuck_window = 0.0;
  s.simulation.duration = std::max(s.simulation.duration, static_cast<double>(steps) * s.simulation.dt);
  Simulator sim(s, registry);
  Poses poses(steps);
  StepObserver* observers[] = {&poses};
  sim.run(observers);
  while (static_cast<std::int64_t>(poses.out.size()) <= steps)
    poses.out.push_back(poses.out.empty() ? std::vector<Pose>(s.robots.size()) : poses.out.back());
  return poses.out;
}

}  // namespace lcform::tuning
