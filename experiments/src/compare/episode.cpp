// One episode of a suite: the scenario it runs (built only from overrides on
// the base scenario, so it is checked exactly as a scenario file is) and the
// figures taken from its run.
#include <algorithm>
#include <cmath>

#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/run.hpp"

namespace lcform::experiments {

namespace {

/// leader.reference as one YAML flow map: the method's type and options, and
/// in reproducible mode `reproducible: true` for generators that declare it
/// (OMPL's planners: an iteration budget and seeded generators).
std::string reference_yaml(const Suite& suite, const MethodSpec& method, const StrategyRegistry& registry) {
  std::string text = "{type: " + method.reference_type;
  bool has_reproducible = false;
  for (const auto& [name, value] : method.reference_options) {
    text += ", " + name + ": " + value;
    has_reproducible |= name == "reproducible";
  }
  if (suite.reproducible && !has_reproducible) {
    if (const auto* entry = registry.references.find(method.reference_type)) {
      for (const ParamInfo& p : entry->params)
        if (p.name == "reproducible" && p.kind == ParamKind::boolean) text += ", reproducible: true";
    }
  }
  return text + "}";
}

/// The leader's and followers' positions every `every` seconds of the run, and the last.
std::vector<PathSample> sample_path(const Recorder& recorder, double every) {
  std::vector<PathSample> out;
  const auto& rows = recorder.robots();
  if (rows.empty()) return out;
  const double last_t = rows.back().t;
  std::vector<double> next;  // per robot: the time of its next sample [s]
  for (const RobotRow& row : rows) {
    if (static_cast<std::size_t>(row.robot) >= next.size()) next.resize(static_cast<std::size_t>(row.robot) + 1, 0.0);
    double& due = next[static_cast<std::size_t>(row.robot)];
    // A small tolerance so that t = k * every is not missed by round-off.
    if (row.t + 1e-9 >= due || row.t == last_t) {
      out.push_back({row.t, row.robot, row.frame.pose.x, row.frame.pose.y});
      due = row.t + every;
    }
  }
  return out;
}

}  // namespace

Scenario episode_scenario(const Suite& suite, int method, const FamilyWorld& world, std::uint64_t seed,
                          const StrategyRegistry& registry, const std::string& label) {
  const MethodSpec& m = suite.methods.at(static_cast<std::size_t>(method));
  LoadOptions options;
  options.overrides = suite.sets;
  for (Override& o : world_overrides(world)) options.overrides.push_back(std::move(o));
  options.overrides.push_back({"leader.reference", reference_yaml(suite, m, registry)});
  options.overrides.insert(options.overrides.end(), m.sets.begin(), m.sets.end());
  // The scenario seed is the planner's seed (PlanningProblem::seed).
  options.seed = seed;
  return load_scenario_text(suite.base_yaml, label, registry, options);
}

EpisodeResult run_episode(const Suite& suite, int method, int family, int seed_index, const FamilyWorld& world,
                          const StrategyRegistry& registry) {
  const FamilySpec& f = suite.families.at(static_cast<std::size_t>(family));
  EpisodeResult e;
  e.method = method;
  e.family = family;
  e.seed_index = seed_index;
  e.seed = episode_seed(suite.seed, f.name, seed_index);
  e.obstacles = static_cast<int>(world.obstacles.size());
  Scenario scenario;
  try {
    scenario = episode_scenario(suite, method, world, e.seed, registry,
                                suite.base_source + " [" + f.name + " seed " + std::to_string(seed_index) + "]");
  } catch (const ScenarioError& err) {
    e.status = RunStatus::invalid;
    e.reason = err.what();
    return e;
  }
  const RunResult run = simulate(scenario, registry);
  const RunSummary& s = run.summary;
  e.status = s.status;
  e.reason = s.reason;
  e.time_to_target = s.time_to_target;
  e.end_time = s.end_time;
  e.steps = s.steps;
  if (!s.robots.empty()) e.path_length = s.robots[0].path_length;
  e.safety_from_probe = s.safety.measured;
  if (s.safety.measured) {
    e.min_obstacle_clearance = s.safety.min_obstacle_clearance;
    e.min_robot_clearance = s.safety.min_robot_clearance;
    e.collision_steps = s.safety.collision_steps;
  } else {
    e.min_obstacle_clearance = e.min_robot_clearance = std::numeric_limits<double>::infinity();
    for (const RobotMetrics& r : s.robots) {
      e.min_obstacle_clearance = std::min(e.min_obstacle_clearance, r.min_obstacle_clearance);
      e.min_robot_clearance = std::min(e.min_robot_clearance, r.min_robot_clearance);
    }
  }
  // Formation error: distance constraints in metres (RMS over all of them
  // together), bearing constraints apart, in degrees.
  double sum_sq = 0.0;
  int distance_constraints = 0;
  for (const ConstraintMetrics& c : s.constraints) {
    if (c.label.kind == ConstraintKind::distance) {
      sum_sq += c.rms_error * c.rms_error;
      ++distance_constraints;
      e.max_formation_error = std::max(e.max_formation_error, c.max_error);
    } else {
      e.max_bearing_error = std::max(e.max_bearing_error, rad_to_deg(c.max_error));
    }
  }
  if (distance_constraints > 0) e.rms_formation_error = std::sqrt(sum_sq / distance_constraints);
  e.rms_tracking_error = s.tracking.rms_position_error;
  e.planning_time = s.planning_time;
  e.mean_step_time = s.mean_step_time;
  e.max_step_time = s.max_step_time;
  e.wall_time = s.wall_time;
  e.trajectory_hash = run.trajectory_hash;
  if (seed_index < suite.plot_seeds) e.path = sample_path(*run.recorder, suite.path_every);
  return e;
}

}  // namespace lcform::experiments
