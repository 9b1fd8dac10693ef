// Writing the outputs of `lcform tune`, all or nothing (output_folder.hpp):
// tuned.yaml, report.json, history.csv and cost.png.
#include "tune_output.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "lcform/experiments/output_folder.hpp"

namespace lcform::experiments {

namespace fs = std::filesystem;
using namespace lcform::tuning;

namespace {

std::string number_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

nlohmann::json set_json(const TuningProblem& problem, const SetSummary& s, const SetEvaluator& set) {
  nlohmann::json j;
  j["cost"] = s.cost;
  nlohmann::json terms = nlohmann::json::object();
  for (int t = 0; t < kNumCostTerms; ++t)
    if (problem.spec.cost.weight(static_cast<CostTerm>(t)) > 0.0) terms[to_string(static_cast<CostTerm>(t))] = s.terms[static_cast<std::size_t>(t)];
  j["terms"] = terms;
  j["min_clearance_m"] = s.min_clearance;
  j["peak_commanded_wheel_speed_mps"] = s.peak_wheel_speed;
  j["mean_time_to_target_s"] = s.mean_time_to_target;
  nlohmann::json scenarios = nlohmann::json::array();
  for (std::size_t i = 0; i < s.scenario_cost.size(); ++i) {
    nlohmann::json sc;
    const MemberModel& mm = set.members()[i];
    sc["scenario"] = mm.member.label;
    sc["cost"] = s.scenario_cost[i];
    sc["steps"] = mm.model.steps;
    if (i < s.constraint_cost.size()) {
      nlohmann::json per = nlohmann::json::array();
      for (std::size_t c = 0; c < s.constraint_cost[i].size(); ++c) {
        const ConstraintModel& cm = mm.model.constraints[c];
        per.push_back({{"follower", cm.follower_robot}, {"leader", cm.leader_robot},
                       {"kind", cm.kind == ConstraintKind::distance ? "distance" : "bearing"}, {"cost", s.constraint_cost[i][c]}});
      }
      sc["formation_per_constraint"] = per;
    }
    scenarios.push_back(sc);
  }
  j["scenarios"] = scenarios;
  return j;
}

}  // namespace

std::string tuned_yaml(const TuningProblem& problem, const TuningResult& r) {
  std::ostringstream s;
  s << "# lcform tune: " << problem.spec.name << " (" << r.backend << " " << r.algorithm << ")\n"
    << "# held-out cost " << r.test_initial.cost << " -> " << r.test_final.cost << "; training cost "
    << r.train_initial.cost << " -> " << r.train_final.cost << "\n"
    << "# Apply with one --set per line of `set`, e.g. lcform run SCENARIO --set " << problem.parameters[0].spec.key << "=...\n"
    << "set:\n";
  for (std::size_t i = 0; i < problem.parameters.size(); ++i)
    s << "  - \"" << problem.parameters[i].spec.key << "=" << number_text(r.final[i]) << "\"\n";
  s << "values:\n";
  for (std::size_t i = 0; i < problem.parameters.size(); ++i)
    s << "  " << problem.parameters[i].spec.key << ": " << number_text(r.final[i]) << "\n";
  return s.str();
}

std::string tuning_report_json(const TuningProblem& problem, const TuningResult& r) {
  nlohmann::json j;
  j["name"] = problem.spec.name;
  j["tuning_file"] = problem.spec.source;
  j["seed"] = problem.spec.seed;
  j["backend"] = r.backend;
  j["algorithm"] = r.algorithm;
  j["termination"] = r.termination;
  j["solver_report"] = r.solver_report;
  j["evaluations"] = r.evaluations;
  j["jacobian_evaluations"] = r.jacobian_evaluations;
  j["rollouts"] = r.rollouts;
  j["wall_time_s"] = r.wall_time;
  j["cost_definition"] = "sum over the set's scenarios of squared residuals; per-step terms are time averages";
  nlohmann::json params = nlohmann::json::array();
  std::vector<std::string> on_bound;
  for (std::size_t i = 0; i < problem.parameters.size(); ++i) {
    const TunedParameter& p = problem.parameters[i];
    const int side = r.on_bound[i];
    params.push_back({{"key", p.spec.key}, {"min", p.spec.min}, {"max", p.spec.max}, {"initial", r.initial[i]},
                      {"final", r.final[i]}, {"differentiation", p.automatic ? "automatic" : "numeric"},
                      {"on_bound", side < 0 ? "lower" : side > 0 ? "upper" : "none"}});
    if (side != 0) on_bound.push_back(p.spec.key + (side < 0 ? " (lower)" : " (upper)"));
  }
  j["parameters"] = params;
  j["parameters_on_bound"] = on_bound;
  if (!on_bound.empty())
    j["note"] = "parameters ended on a bound: the optimum lies at or beyond it. Exact formation laws reward ever "
                "larger gains until drive limits or sampling bite, so a gain on its upper bound usually means the "
                "bound, not the cost, chose it";
  j["train"] = {{"initial", set_json(problem, r.train_initial, *problem.train)},
                {"final", set_json(problem, r.train_final, *problem.train)}};
  j["test"] = {{"initial", set_json(problem, r.test_initial, *problem.test)},
               {"final", set_json(problem, r.test_final, *problem.test)}};
  j["test_improvement"] = r.test_initial.cost > 0.0 ? 1.0 - r.test_final.cost / r.test_initial.cost : 0.0;
  return j.dump(2) + "\n";
}

std::string tuning_history_csv(const TuningResult& r) {
  std::ostringstream s;
  s << "evaluation,train_cost,best_train_cost,test_cost\n";
  for (const HistoryPoint& h : r.history) {
    s << h.evaluation << "," << number_text(h.train_cost) << "," << number_text(h.best_train_cost) << ",";
    if (h.test_cost >= 0.0) s << number_text(h.test_cost);
    s << "\n";
  }
  return s.str();
}

std::string tuning_brief_report(const TuningProblem& problem, const TuningResult& r) {
  std::ostringstream s;
  s << "tune " << problem.spec.name << ": " << r.backend << " " << r.algorithm << ", " << r.evaluations
    << " evaluations (" << r.jacobian_evaluations << " with derivatives), " << r.wall_time << " s\n"
    << "  " << r.termination << "\n"
    << "  training cost " << r.train_initial.cost << " -> " << r.train_final.cost << "; held-out cost "
    << r.test_initial.cost << " -> " << r.test_final.cost << "\n";
  for (std::size_t i = 0; i < problem.parameters.size(); ++i)
    s << "  " << problem.parameters[i].spec.key << ": " << r.initial[i] << " -> " << r.final[i]
      << (r.on_bound[i] < 0 ? "  (on its lower bound)" : r.on_bound[i] > 0 ? "  (on its upper bound)" : "") << "\n";
  return s.str();
}

void write_tuning_outputs(const fs::path& dir, const TuningProblem& problem, const TuningResult& result, bool figures) {
  write_folder_atomically(dir, [&](const fs::path& staging) {
    write_text_file(staging / "tuned.yaml", tuned_yaml(problem, result));
    write_text_file(staging / "report.json", tuning_report_json(problem, result));
    write_text_file(staging / "history.csv", tuning_history_csv(result));
    if (figures) run_figure_script("plot_tuning.py", "LCFORM_TUNING_PLOT_SCRIPT", staging);
  });
}

}  // namespace lcform::experiments
