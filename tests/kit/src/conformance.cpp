// The conformance kit (conformance.hpp).
#include "lcform/testing/conformance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <variant>
#include <vector>

namespace lcform::testing {

namespace {

// Where each check is explained (docs/extending.md, installed as
// share/lcform/docs/extending.md): every failure names its section.
constexpr const char* kDocDeclarations = " (docs/extending.md#kit-declarations)";
constexpr const char* kDocTrackers = " (docs/extending.md#kit-tracking-controllers)";
constexpr const char* kDocFormations = " (docs/extending.md#kit-formation-laws)";
constexpr const char* kDocReferences = " (docs/extending.md#kit-reference-generators)";
constexpr const char* kDocObstacles = " (docs/extending.md#kit-reference-generators-among-obstacles)";
constexpr const char* kDocFaults = " (docs/extending.md#kit-fault-models)";
constexpr const char* kDocJets = " (docs/extending.md#kit-templated-strategies)";

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Pose random_pose(std::mt19937_64& rng) {
  return {uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0), uniform(rng, -kPi, kPi)};
}

template <class T>
Pose_<T> lift(const Pose& p) {
  return {T(p.x), T(p.y), T(p.theta)};
}

void expect_declarations_sound(const std::string& strategy, const std::vector<ParamInfo>& params) {
  SCOPED_TRACE(std::string("declarations") + kDocDeclarations);
  for (const ParamInfo& p : params) {
    EXPECT_FALSE(p.description.empty()) << strategy << "." << p.name << " has no description";
    if (p.kind == ParamKind::real || p.kind == ParamKind::integer) {
      ASSERT_TRUE(std::holds_alternative<double>(p.default_value)) << strategy << "." << p.name;
      EXPECT_TRUE(p.range.contains(std::get<double>(p.default_value)))
          << strategy << "." << p.name << " = " << format_value(p.default_value) << " lies outside its range "
          << p.range.describe();
    }
    if (p.kind == ParamKind::text && !p.choices.empty()) {
      ASSERT_TRUE(std::holds_alternative<std::string>(p.default_value)) << strategy << "." << p.name;
      EXPECT_NE(std::find(p.choices.begin(), p.choices.end(), std::get<std::string>(p.default_value)), p.choices.end())
          << strategy << "." << p.name << "'s default is not one of its choices";
    }
    if (p.tunable) {
      EXPECT_EQ(p.kind, ParamKind::real) << strategy << "." << p.name << ": only reals are tunable";
    }
  }
}

/// The tunable options of a strategy with their default values.
std::vector<std::pair<std::string, double>> tunables(const std::vector<ParamInfo>& params) {
  std::vector<std::pair<std::string, double>> out;
  for (const ParamInfo& p : params)
    if (p.tunable && std::holds_alternative<double>(p.default_value)) out.push_back({p.name, std::get<double>(p.default_value)});
  return out;
}

/// Checks one Jet derivative against a central difference (the step h was taken on the option).
/// The allowance: `tolerance` relative to the derivative, plus the round-off of
/// the difference quotient itself, about eps |f| / h (a few dozen operations'
/// worth of eps), which dominates where the derivative is tiny against the value.
void expect_derivative(const std::string& what, double jet, double plus, double minus, double h, double tolerance) {
  SCOPED_TRACE(std::string("Jet derivatives") + kDocJets);
  const double fd = (plus - minus) / (2.0 * h);
  const double round_off = 64.0 * std::numeric_limits<double>::epsilon() * std::max({std::abs(plus), std::abs(minus), 1.0}) / h;
  EXPECT_NEAR(jet, fd, tolerance * std::max({std::abs(fd), std::abs(jet), 1e-6}) + round_off)
      << what << ": Jet derivative " << jet << ", central difference " << fd;
}

/// The world of the check among obstacles: the leader starts at (0, 0)
/// heading for the target (4, 0), and three discs stand between them, two
/// across the straight line to the target and one beside it. Every disc
/// leaves room for the formation (radius kObstacleFormationRadius) on
/// either side and keeps clear of the start and of the target by more than
/// that, and the discs' limit cycles (r_v = formation radius + r + 0.1 m)
/// do not overlap: a generator that avoids obstacles can avoid all three.
constexpr double kObstacleFormationRadius = 0.2;  // [m]
constexpr int kObstacleSteps = 4000;              // 40 s at dt = 0.01 s: the target is about 4.5 m away at 0.2 m/s

World obstacle_world() {
  World w;
  w.target = Vec2{4.0, 0.0};
  w.obstacles.push_back({"across_1", Circle{{1.2, 0.05}, 0.25}});
  w.obstacles.push_back({"beside", Circle{{2.1, 0.75}, 0.15}});
  w.obstacles.push_back({"across_2", Circle{{3.0, -0.1}, 0.2}});
  return w;
}

/// A generator that declares it decides from the world (reactive, or plans
/// ahead) sets up on obstacle_world() and its reference never enters an
/// obstacle (surface distance <= 0); every generator's reference stays
/// finite with v >= 0 and names only obstacles that exist. Analytic curves
/// (neither flag) are run but not held to avoidance: they ignore obstacles.
void expect_avoids_obstacles(const ReferenceRegistry::Entry& entry, const std::string& name,
                             const ConformanceOptions& o) {
  SCOPED_TRACE("reference generator '" + name + "' among obstacles" + kDocObstacles);
  auto gen = entry.create(default_values(entry.params));
  ASSERT_NE(gen, nullptr);
  const GeneratorSpecs specs = gen->specs();
  const bool avoids = specs.reactive || specs.plans_ahead;
  const World world = obstacle_world();
  PlanningProblem problem;
  problem.world = &world;
  problem.leader_start = Pose{0.0, 0.0, 0.0};
  problem.formation_radius = kObstacleFormationRadius;
  problem.dt = 0.01;
  problem.seed = o.seed;
  const SetupResult setup = gen->setup(problem);
  ASSERT_TRUE(setup.ok) << "set-up failed on a world with room to pass every obstacle: " << setup.message;
  EXPECT_TRUE(setup.avoidance_radius.empty() || setup.avoidance_radius.size() == world.obstacles.size())
      << "avoidance_radius has " << setup.avoidance_radius.size() << " entries for " << world.obstacles.size()
      << " obstacles";
  for (const AvoidanceCircle& c : setup.avoidance_circles) {
    EXPECT_GE(c.obstacle, 0) << "an avoidance circle names no obstacle";
    EXPECT_LT(c.obstacle, static_cast<int>(world.obstacles.size())) << "an avoidance circle names no obstacle";
  }
  const int n = static_cast<int>(world.obstacles.size());
  int inside_steps = 0, first_inside = -1, first_obstacle = -1;
  double deepest = 0.0;
  Pose first_pose;
  int next_replan = 1;
  Pose leader = problem.leader_start;
  for (int k = 0; k < kObstacleSteps; ++k) {
    const double t = k * problem.dt;
    const Reference r = gen->reference(t, leader);
    ASSERT_TRUE(std::isfinite(r.pose.x) && std::isfinite(r.pose.y) && std::isfinite(r.pose.theta)) << "step " << k;
    ASSERT_TRUE(std::isfinite(r.v) && std::isfinite(r.omega)) << "step " << k;
    EXPECT_GE(r.v, 0.0) << "step " << k;
    EXPECT_GE(r.obstacle, -1) << "step " << k << ": Reference::obstacle is no index of World::obstacles";
    EXPECT_LT(r.obstacle, n) << "step " << k << ": Reference::obstacle is no index of World::obstacles";
    if (avoids) {
      for (int i = 0; i < n; ++i) {
        const double d = surface_distance(world.obstacles[static_cast<std::size_t>(i)], Vec2{r.pose.x, r.pose.y});
        if (d > 0.0) continue;
        if (inside_steps++ == 0) {
          first_inside = k;
          first_obstacle = i;
          first_pose = r.pose;
        }
        deepest = std::min(deepest, d);
      }
    }
    leader = r.pose;  // a perfect tracker
    gen->advance(t, problem.dt);
    // Between steps, as the simulator's between_steps(): replan at every multiple of the declared period.
    const double now = (k + 1) * problem.dt;
    if (specs.replan_period > 0.0 && now + 1e-9 >= next_replan * specs.replan_period) {
      ReplanProblem again;
      again.world = &world;
      again.t = now;
      again.leader = leader;
      again.formation_radius = problem.formation_radius;
      again.seed = problem.seed;
      again.index = next_replan++;
      gen->replan(again);
    }
  }
  EXPECT_EQ(inside_steps, 0) << "the reference entered an obstacle it declares it avoids (specs: "
                             << (specs.reactive ? "reactive" : "plans_ahead") << "): first at step " << first_inside
                             << " (t = " << first_inside * problem.dt << " s), pose (" << first_pose.x << ", "
                             << first_pose.y << ") inside '"
                             << (first_obstacle >= 0 ? world.obstacles[static_cast<std::size_t>(first_obstacle)].name : "")
                             << "', deepest " << -deepest << " m";
}

}  // namespace

void expect_tracker_conforms(const StrategyRegistry& registry, const std::string& name, const ConformanceOptions& o) {
  SCOPED_TRACE("tracking controller '" + name + "'" + kDocTrackers);
  const auto* entry = registry.trackers.find(name);
  ASSERT_NE(entry, nullptr);
  expect_declarations_sound(name, entry->params);
  const ParamValues defaults = default_values(entry->params);
  ASSERT_NE(entry->create(ParamValues{}), nullptr);
  const auto controller = entry->create(defaults);
  ASSERT_NE(controller, nullptr);
  std::mt19937_64 rng(o.seed);
  for (int trial = 0; trial < o.trials; ++trial) {
    Reference ref;
    ref.pose = random_pose(rng);
    ref.v = uniform(rng, -1.0, 1.0);
    ref.omega = uniform(rng, -3.0, 3.0);
    const Pose q = trial % 10 == 0 ? ref.pose : random_pose(rng);  // every tenth: on the reference
    const TrackingOutput out = controller->command(q, ref);
    ASSERT_TRUE(std::isfinite(out.command.v) && std::isfinite(out.command.omega)) << "trial " << trial;
    ASSERT_TRUE(std::isfinite(out.error.e1) && std::isfinite(out.error.e2)) << "trial " << trial;
    EXPECT_GT(out.error.e3, -kPi);
    EXPECT_LE(out.error.e3, kPi);
  }
  if (!entry->templated()) return;
  // On Jets: the same values, and the derivative of every tunable option.
  const auto options = tunables(entry->params);
  for (std::size_t first = 0; first < options.size(); first += kJetSize) {
    JetSeeds seeds;
    for (std::size_t i = first; i < std::min(options.size(), first + kJetSize); ++i)
      seeds.push_back({options[i].first, Jet(options[i].second, static_cast<int>(i - first))});
    const auto jet = entry->create_jet(defaults, seeds);
    for (int trial = 0; trial < std::min(o.trials, 50); ++trial) {
      Reference ref;
      ref.pose = random_pose(rng);
      ref.v = uniform(rng, 0.05, 0.5);
      ref.omega = uniform(rng, -1.0, 1.0);
      const Pose q = random_pose(rng);
      const TrackingOutput d = controller->command(q, ref);
      const TrackingOutput_<Jet> j = jet->command(lift<Jet>(q), lift_reference<Jet>(ref));
      EXPECT_NEAR(j.command.v.a, d.command.v, 1e-12 * (1.0 + std::abs(d.command.v)));
      EXPECT_NEAR(j.command.omega.a, d.command.omega, 1e-12 * (1.0 + std::abs(d.command.omega)));
      for (std::size_t i = first; i < std::min(options.size(), first + kJetSize); ++i) {
        const double h = 1e-6 * std::max(1.0, std::abs(options[i].second));
        ParamValues plus = defaults, minus = defaults;
        plus[options[i].first] = options[i].second + h;
        minus[options[i].first] = options[i].second - h;
        const TrackingOutput p = entry->create(plus)->command(q, ref), m = entry->create(minus)->command(q, ref);
        const int slot = static_cast<int>(i - first);
        expect_derivative(name + " d v / d " + options[i].first, j.command.v.v[slot], p.command.v, m.command.v, h,
                          o.derivative_tolerance);
        expect_derivative(name + " d omega / d " + options[i].first, j.command.omega.v[slot], p.command.omega,
                          m.command.omega, h, o.derivative_tolerance);
      }
    }
  }
}

void expect_formation_law_conforms(const StrategyRegistry& registry, const std::string& name,
                                   const ConformanceOptions& o) {
  SCOPED_TRACE("formation law '" + name + "'" + kDocFormations);
  const auto* entry = registry.formations.find(name);
  ASSERT_NE(entry, nullptr);
  expect_declarations_sound(name, entry->params);
  ASSERT_NE(entry->create(ParamValues{}), nullptr);
  const ParamValues defaults = default_values(entry->params);
  auto make = [&](const ParamValues& values) {
    auto law = entry->create(values);
    law->setup(FollowerGeometry{o.head_offset});
    return law;
  };
  const auto law = make(defaults);
  ASSERT_GE(law->num_leaders(), 1);
  ASSERT_GE(law->num_constraints(), 1);
  for (int i = 0; i < law->num_constraints(); ++i) {
    EXPECT_GE(law->constraint(i).leader_slot, 0);
    EXPECT_LT(law->constraint(i).leader_slot, law->num_leaders());
  }
  std::mt19937_64 rng(o.seed);
  std::vector<LeaderState> leaders(static_cast<std::size_t>(law->num_leaders()));
  std::vector<ConstraintSample> samples(static_cast<std::size_t>(law->num_constraints()));
  for (int trial = 0; trial < o.trials; ++trial) {
    for (LeaderState& l : leaders) {
      l.pose = random_pose(rng);
      l.applied = {uniform(rng, -0.5, 0.5), uniform(rng, -2.0, 2.0)};
    }
    Pose self = random_pose(rng);
    if (trial % 10 == 1) {  // head exactly on the first leader's centre: l = 0
      self = {leaders[0].pose.x - o.head_offset * std::cos(self.theta),
              leaders[0].pose.y - o.head_offset * std::sin(self.theta), self.theta};
    }
    if (trial % 10 == 2) {  // all leaders at one place, the follower on top
      for (LeaderState& l : leaders) l.pose = leaders[0].pose;
      self = leaders[0].pose;
    }
    const FormationOutput out = law->command(self, leaders, samples);
    ASSERT_TRUE(std::isfinite(out.command.v) && std::isfinite(out.command.omega)) << "trial " << trial;
    for (int i = 0; i < law->num_constraints(); ++i) {
      const ConstraintSample& s = samples[static_cast<std::size_t>(i)];
      ASSERT_TRUE(std::isfinite(s.value) && std::isfinite(s.setpoint)) << "trial " << trial;
      if (law->constraint(i).kind == ConstraintKind::bearing) {
        EXPECT_GT(s.value, -kPi);
        EXPECT_LE(s.value, kPi);
        EXPECT_GT(s.setpoint, -kPi);
        EXPECT_LE(s.setpoint, kPi);
      } else if (law->constraint(i).kind == ConstraintKind::distance) {
        EXPECT_GE(s.value, 0.0);  // dx, dy (displacements) have either sign
      }
    }
  }
  // Placed on its set-points, it measures exactly its set-points.
  std::vector<Pose> leader_poses(leaders.size());
  int placed = 0;
  for (int trial = 0; trial < std::max(1, o.trials / 2); ++trial) {
    // Leaders near each other, as in a formation (within 0.05..0.35 m of the first).
    leader_poses[0] = random_pose(rng);
    for (std::size_t i = 1; i < leader_poses.size(); ++i) {
      const double r = uniform(rng, 0.05, 0.35), a = uniform(rng, -kPi, kPi);
      leader_poses[i] = {leader_poses[0].x + r * std::cos(a), leader_poses[0].y + r * std::sin(a),
                         uniform(rng, -kPi, kPi)};
    }
    for (std::size_t i = 0; i < leaders.size(); ++i) leaders[i] = {leader_poses[i], Twist{0.2, 0.1}};
    const double theta = uniform(rng, -kPi, kPi);
    for (const bool mirror : {false, true}) {
      const std::optional<Pose> pose = law->place_on_setpoints(leader_poses, theta, mirror);
      if (!pose) continue;
      ++placed;
      EXPECT_NEAR(wrap_angle(pose->theta - theta), 0.0, 1e-15);
      law->command(*pose, leaders, samples);
      for (int i = 0; i < law->num_constraints(); ++i) {
        const ConstraintSample& s = samples[static_cast<std::size_t>(i)];
        const double miss =
            law->constraint(i).kind == ConstraintKind::bearing ? wrap_angle(s.value - s.setpoint) : s.value - s.setpoint;
        EXPECT_NEAR(miss, 0.0, 1e-12) << "placed on its set-points, trial " << trial << ", constraint " << i;
      }
    }
  }
  EXPECT_GT(placed, 0) << "place_on_setpoints never found a pose";
  if (!entry->templated()) return;
  // On Jets: the same values, and the derivative of every tunable option,
  // on regular geometry (followers about l behind their leaders).
  const auto options = tunables(entry->params);
  for (std::size_t first = 0; first < options.size(); first += kJetSize) {
    const std::size_t last = std::min(options.size(), first + kJetSize);
    JetSeeds seeds;
    for (std::size_t i = first; i < last; ++i) seeds.push_back({options[i].first, Jet(options[i].second, static_cast<int>(i - first))});
    auto jet = entry->create_jet(defaults, seeds);
    jet->setup(FollowerGeometry{o.head_offset});
    std::vector<LeaderState_<Jet>> jet_leaders(leaders.size());
    std::vector<ConstraintSample_<Jet>> jet_samples(samples.size());
    for (int trial = 0; trial < std::min(o.trials, 50); ++trial) {
      const Pose self = random_pose(rng);
      for (std::size_t i = 0; i < leaders.size(); ++i) {
        const double a = uniform(rng, -kPi, kPi), r = uniform(rng, 0.15, 0.5);
        leaders[i] = {Pose{self.x + r * std::cos(a), self.y + r * std::sin(a), uniform(rng, -kPi, kPi)},
                      Twist{uniform(rng, 0.0, 0.3), uniform(rng, -0.5, 0.5)}};
        jet_leaders[i] = {lift<Jet>(leaders[i].pose), Twist_<Jet>{Jet(leaders[i].applied.v), Jet(leaders[i].applied.omega)}};
      }
      const FormationOutput d = law->command(self, leaders, samples);
      const FormationOutput_<Jet> j = jet->command(lift<Jet>(self), jet_leaders, jet_samples);
      EXPECT_EQ(j.singular, d.singular);
      EXPECT_NEAR(j.command.v.a, d.command.v, 1e-12 * (1.0 + std::abs(d.command.v)));
      EXPECT_NEAR(j.command.omega.a, d.command.omega, 1e-12 * (1.0 + std::abs(d.command.omega)));
      for (std::size_t i = first; i < last; ++i) {
        const double h = 1e-6 * std::max(1.0, std::abs(options[i].second));
        ParamValues plus = defaults, minus = defaults;
        plus[options[i].first] = options[i].second + h;
        minus[options[i].first] = options[i].second - h;
        std::vector<ConstraintSample> sp(samples.size()), sm(samples.size());
        const FormationOutput p = make(plus)->command(self, leaders, sp);
        const FormationOutput m = make(minus)->command(self, leaders, sm);
        if (p.singular != d.singular || m.singular != d.singular) continue;  // a branch switch inside the step
        const int slot = static_cast<int>(i - first);
        expect_derivative(name + " d v / d " + options[i].first, j.command.v.v[slot], p.command.v, m.command.v, h,
                          o.derivative_tolerance);
        expect_derivative(name + " d omega / d " + options[i].first, j.command.omega.v[slot], p.command.omega,
                          m.command.omega, h, o.derivative_tolerance);
      }
    }
  }
}

void expect_reference_conforms(const StrategyRegistry& registry, const std::string& name, const ConformanceOptions& o) {
  SCOPED_TRACE("reference generator '" + name + "'" + kDocReferences);
  const auto* entry = registry.references.find(name);
  ASSERT_NE(entry, nullptr);
  expect_declarations_sound(name, entry->params);
  auto gen = entry->create(default_values(entry->params));
  ASSERT_NE(gen, nullptr);
  World world;
  world.target = Vec2{3.0, 1.0};
  PlanningProblem problem;
  problem.world = &world;
  problem.leader_start = Pose{0.0, 0.0, 0.3};
  problem.formation_radius = 0.3;
  problem.dt = 0.01;
  problem.seed = o.seed;
  const SetupResult setup = gen->setup(problem);
  ASSERT_TRUE(setup.ok) << setup.message;
  EXPECT_TRUE(setup.avoidance_radius.empty() || setup.avoidance_radius.size() == world.obstacles.size());
  Pose leader = problem.leader_start;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * problem.dt;
    const Reference r = gen->reference(t, leader);
    ASSERT_TRUE(std::isfinite(r.pose.x) && std::isfinite(r.pose.y) && std::isfinite(r.pose.theta)) << "step " << k;
    ASSERT_TRUE(std::isfinite(r.v) && std::isfinite(r.omega)) << "step " << k;
    EXPECT_GE(r.v, 0.0) << "step " << k;
    EXPECT_EQ(r.obstacle, -1) << "step " << k;  // no obstacles in this world
    leader = r.pose;                            // a perfect tracker
    gen->advance(t, problem.dt);
  }
  // clear() then setup() again gives the same start.
  gen->clear();
  EXPECT_TRUE(gen->setup(problem).ok);
  const Reference first = gen->reference(0.0, problem.leader_start);
  EXPECT_NEAR(first.pose.x, problem.leader_start.x, 1e-12);
  EXPECT_NEAR(first.pose.y, problem.leader_start.y, 1e-12);
  // A generator that does not need a target sets up without one; one that does refuses.
  auto fresh = entry->create(default_values(entry->params));
  World no_target;
  PlanningProblem bare;
  bare.world = &no_target;
  EXPECT_EQ(fresh->setup(bare).ok, !fresh->specs().needs_target)
      << (fresh->specs().needs_target ? "declares needs_target but sets up without a target"
                                      : "declares no needs_target but refuses a world without a target");
  expect_avoids_obstacles(*entry, name, o);
}

void expect_fault_conforms(const StrategyRegistry& registry, const std::string& name, const ConformanceOptions& o) {
  SCOPED_TRACE("fault '" + name + "'" + kDocFaults);
  const auto* entry = registry.faults.find(name);
  ASSERT_NE(entry, nullptr);
  expect_declarations_sound(name, entry->params);
  auto fault = entry->create(default_values(entry->params));
  ASSERT_NE(fault, nullptr);
  std::mt19937_64 rng(o.seed);
  std::vector<RobotSpec> robots(3);
  std::vector<std::string> names = {"r1", "r2", "r3"};
  for (std::size_t i = 0; i < robots.size(); ++i) {
    robots[i].name = names[i];
    robots[i].initial_pose = random_pose(rng);
  }
  FaultContext context;
  context.seed = o.seed;
  context.dt = 0.01;
  context.robots = robots;
  context.robot_names = names;
  fault->setup(context);
  std::vector<Pose> last(3), previous(3);
  std::vector<std::int64_t> last_step(3, -1), previous_step(3, -1);
  std::vector<char> out(3, 0);
  for (std::int64_t k = 0; k < 500; ++k) {
    fault->begin_step(k);
    for (std::size_t i = 0; i < 3; ++i) {
      const Availability a = fault->availability(i, k);
      if (out[i]) {
        EXPECT_NE(a, Availability::active) << "robot " << i << " came back at step " << k;
      }
      out[i] = out[i] || a != Availability::active;
      const Pose truth = random_pose(rng);
      Pose seen = truth;
      SenseResult result{kFaultNone, k};
      fault->sense(i, k, truth, seen, result);
      ASSERT_TRUE(std::isfinite(seen.x) && std::isfinite(seen.y) && std::isfinite(seen.theta)) << "step " << k;
      EXPECT_LE(result.captured, k);
      if (result.captured >= 0) {
        previous[i] = last[i];
        previous_step[i] = last_step[i];
        last[i] = seen;
        last_step[i] = result.captured;
      }
      fault->sent(i, k, Twist{uniform(rng, -0.5, 0.5), uniform(rng, -2, 2)});
    }
    const SensedHistory_<double> history{last, previous, last_step, previous_step};
    for (std::size_t f = 1; f < 3; ++f) {
      Twist heard{0.1, 0.2};
      fault->hear(f, 0, k, history, heard);
      ASSERT_TRUE(std::isfinite(heard.v) && std::isfinite(heard.omega)) << "step " << k;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      WheelSpeeds w{uniform(rng, -0.6, 0.6), uniform(rng, -0.6, 0.6)};
      fault->actuate(i, k, w);
      ASSERT_TRUE(std::isfinite(w.left) && std::isfinite(w.right)) << "step " << k;
    }
  }
}

int expect_registry_conforms(const StrategyRegistry& registry, const std::string& origin, const ConformanceOptions& o) {
  int checked = 0;
  auto mine = [&](const std::string& of) { return origin.empty() || of == origin; };
  for (const auto& [name, e] : registry.trackers.entries())
    if (mine(e.origin)) {
      expect_tracker_conforms(registry, name, o);
      ++checked;
    }
  for (const auto& [name, e] : registry.formations.entries())
    if (mine(e.origin)) {
      expect_formation_law_conforms(registry, name, o);
      ++checked;
    }
  for (const auto& [name, e] : registry.references.entries())
    if (mine(e.origin)) {
      expect_reference_conforms(registry, name, o);
      ++checked;
    }
  for (const auto& [name, e] : registry.faults.entries())
    if (mine(e.origin)) {
      expect_fault_conforms(registry, name, o);
      ++checked;
    }
  return checked;
}

}  // namespace lcform::testing
