// Resolving a tuning spec into a problem: members of both sets, every key
// checked against every scenario, initial values, the differentiation of
// each parameter, the horizon and the fit targets of each scenario.
#include "lcform/tuning/tuning_problem.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "lcform/core/scenario_io.hpp"

namespace lcform::tuning {

namespace {

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

ScenarioError issue(const TuningSpec& spec, const std::string& key, ErrorKind kind, const std::string& reason) {
  return ScenarioError({ScenarioIssue{spec.source, key, kind, reason, -1, -1}});
}

/// The number at a key path in a scenario's YAML tree, if it is written there.
std::optional<double> value_in_tree(const std::string& text, const std::vector<Override>& overrides, const std::string& path) {
  YAML::Node node = YAML::Load(text);
  apply_overrides(node, overrides, "scenario");
  std::size_t i = 0;
  while (i < path.size() && node) {
    std::size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    if (j > i) {
      const YAML::Node next = node.IsMap() ? node[path.substr(i, j - i)] : YAML::Node();
      node.reset(next);
    }
    i = j;
    while (i < path.size() && path[i] == '[' && node) {
      const std::size_t close = path.find(']', i);
      const long index = std::stol(path.substr(i + 1, close - i - 1));
      const YAML::Node next = node.IsSequence() && index < static_cast<long>(node.size()) ? node[index] : YAML::Node();
      node.reset(next);
      i = close + 1;
    }
    if (i < path.size() && path[i] == '.') ++i;
  }
  double v = 0.0;
  if (node && node.IsScalar() && YAML::convert<double>::decode(node, v)) return v;
  return std::nullopt;
}

MemberModel make_member(const ScenarioMember& member, const std::string& set_key, const TuningSpec& spec,
                        const StrategyRegistry& registry) {
  MemberModel mm;
  mm.member = member;
  LoadOptions o;
  o.overrides = member.overrides;
  const Scenario s = load_scenario_text(member.text, member.file_name, registry, o);
  const PrecomputedReference probe = precompute_reference(s, registry, -1);
  if (!probe.ok) throw issue(spec, set_key, ErrorKind::infeasible, member.label + ": " + probe.message);
  const std::int64_t steps = horizon_steps(s, probe, spec.horizon_tail);
  mm.model = build_rollout_model(s, registry, spec.cost, steps);
  if (spec.cost.trajectory_fit > 0.0) {
    LoadOptions fo = o;
    fo.overrides.insert(fo.overrides.end(), spec.cost.fit_set.begin(), spec.cost.fit_set.end());
    Scenario fit;
    try {
      fit = load_scenario_text(member.text, member.file_name, registry, fo);
    } catch (const ScenarioError& e) {
      throw issue(spec, "cost.trajectory_fit.set", ErrorKind::infeasible, member.label + ": " + e.what());
    }
    mm.model.fit_target = simulator_poses(fit, registry, steps);
  }
  for (std::size_t p = 0; p < spec.parameters.size(); ++p) {
    const ParameterSpec& ps = spec.parameters[p];
    const std::string key = "parameters[" + std::to_string(p) + "].key";
    try {
      mm.targets.push_back(find_gain_targets(member.text, member.file_name, member.overrides, ps.key,
                                             ps.min + 0.25 * (ps.max - ps.min), ps.min + 0.75 * (ps.max - ps.min), registry));
    } catch (const ScenarioError& e) {
      std::string reasons;
      for (const ScenarioIssue& i : e.issues()) reasons += (reasons.empty() ? "" : "; ") + i.message();
      throw issue(spec, key, e.issues().front().kind,
                  "'" + ps.key + "' does not load in " + member.label + " within [min, max]: " + reasons);
    }
    if (mm.targets.back().empty() || !mm.model.templated) mm.rebuild = true;
  }
  return mm;
}

}  // namespace

TuningProblem build_problem(const TuningSpec& spec, const StrategyRegistry& registry) {
  TuningProblem problem;
  problem.spec = spec;
  const std::vector<ScenarioMember> train = build_members(spec.train, "train", spec, registry);
  const std::vector<ScenarioMember> test = build_members(spec.test, "test", spec, registry);
  if (spec.train.family && spec.test.family && spec.train.family->base == spec.test.family->base) {
    const std::set<std::uint64_t> a(spec.train.family->seeds.begin(), spec.train.family->seeds.end());
    for (std::uint64_t s : spec.test.family->seeds)
      if (a.count(s)) throw issue(spec, "test.family.seeds", ErrorKind::infeasible,
                                  "seed " + std::to_string(s) + " is also a training seed: the test set would not be held out");
  }
  std::vector<MemberModel> train_models, test_models;
  for (const ScenarioMember& m : train) train_models.push_back(make_member(m, "train", spec, registry));
  for (const ScenarioMember& m : test) test_models.push_back(make_member(m, "test", spec, registry));

  for (std::size_t p = 0; p < spec.parameters.size(); ++p) {
    const ParameterSpec& ps = spec.parameters[p];
    TunedParameter tp;
    tp.spec = ps;
    const MemberModel& first = train_models.front();
    if (ps.initial) {
      tp.initial = *ps.initial;
    } else if (!first.targets[p].empty()) {
      tp.initial = gain_value(first.model, first.targets[p].front());
    } else if (const auto v = value_in_tree(first.member.text, first.member.overrides, ps.key)) {
      tp.initial = *v;
    } else {
      throw issue(spec, "parameters[" + std::to_string(p) + "].initial", ErrorKind::missing_key,
                  "'" + ps.key + "' is not written in " + first.member.label + ": give initial:");
    }
    if (!(tp.initial >= ps.min && tp.initial <= ps.max))
      throw issue(spec, "parameters[" + std::to_string(p) + "]", ErrorKind::out_of_range,
                  "the scenario's value " + number_text(tp.initial) + " of '" + ps.key + "' lies outside [min, max]; give initial:");
    tp.automatic = true;
    for (const auto* set : {&train_models, &test_models})
      for (const MemberModel& mm : *set) tp.automatic = tp.automatic && !mm.targets[p].empty() && mm.model.templated;
    problem.parameters.push_back(tp);
  }
  problem.train = std::make_unique<SetEvaluator>(registry, std::move(train_models), problem.parameters, spec.backend);
  problem.test = std::make_unique<SetEvaluator>(registry, std::move(test_models), problem.parameters, spec.backend);
  return problem;
}

}  // namespace lcform::tuning
