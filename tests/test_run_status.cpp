// Every run ends with exactly one status, each produced here by a scenario
// built for it: reached, completed, timeout, collision (with and without
// stop_on_collision), stuck (no progress within the window, and a generator
// that says so), no_path (the waypoint generator; the OMPL planner's no_path
// is tested with the planner) and invalid (with its reason). Also the new
// simulation keys: defaults, validation and the resolved file's round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

/// One robot at the origin heading +x, a line reference at `speed`.
std::string one_robot(const std::string& simulation, const std::string& world, const std::string& reference) {
  std::ostringstream s;
  s << "name: status\nsimulation: " << simulation << "\nworld: " << world
    << "\nrobots:\n  - {name: r1, pose: [0, 0, 0], radius: 0.05}\nleader:\n  reference: " << reference
    << "\n  tracking: {type: kanayama}\n";
  return s.str();
}

RunSummary run(const std::string& text, const StrategyRegistry& registry = experiments::strategies()) {
  const Scenario sc = load_scenario_text(text, "status.yaml", registry);
  return experiments::simulate(sc, registry).summary;
}

const char* kLine = "{type: line, speed: 0.5}";
const char* kObstacleOnTheWay = "{target: [4.0, 0.0], obstacles: [{name: post, type: circle, center: [2.0, 0.0], radius: 0.3}]}";

TEST(RunStatus, Reached) {
  const RunSummary s = run(one_robot("{dt: 0.01, duration: 20}", "{target: [2.0, 0.0]}", kLine));
  EXPECT_EQ(s.status, RunStatus::reached);
  ASSERT_TRUE(s.time_to_target.has_value());
  EXPECT_NEAR(*s.time_to_target, (2.0 - 0.05) / 0.5, 0.02);  // arrival radius 0.05 m
  EXPECT_EQ(s.safety.collision_steps, 0);
  EXPECT_TRUE(s.reason.empty());
}

TEST(RunStatus, CompletedWithoutATarget) {
  const RunSummary s = run(one_robot("{dt: 0.01, duration: 3}", "{target: null}", kLine));
  EXPECT_EQ(s.status, RunStatus::completed);
  EXPECT_NEAR(s.end_time, 3.0, 1e-9);
  EXPECT_FALSE(s.time_to_target.has_value());
}

TEST(RunStatus, Timeout) {
  const RunSummary s = run(one_robot("{dt: 0.01, duration: 2}", "{target: [2.0, 0.0]}", kLine));
  EXPECT_EQ(s.status, RunStatus::timeout);
  EXPECT_NEAR(s.end_time, 2.0, 1e-9);
  EXPECT_FALSE(s.time_to_target.has_value());
}

TEST(RunStatus, CollisionMarksTheRunWhichGoesOnToItsEnd) {
  // The line reference ignores obstacles: the robot drives through the post and on to the target.
  const RunSummary s = run(one_robot("{dt: 0.01, duration: 20}", kObstacleOnTheWay, kLine));
  EXPECT_EQ(s.status, RunStatus::collision);
  EXPECT_EQ(s.end_without_collision, RunStatus::reached);
  ASSERT_TRUE(s.time_to_target.has_value());  // still reported
  EXPECT_NEAR(*s.time_to_target, (4.0 - 0.05) / 0.5, 0.02);
  EXPECT_NEAR(s.end_time, *s.time_to_target, 1e-12);
  ASSERT_TRUE(s.safety.first_collision_time.has_value());
  EXPECT_NEAR(*s.safety.first_collision_time, (2.0 - 0.3 - 0.05) / 0.5, 0.02);
  EXPECT_NEAR(static_cast<double>(s.safety.collision_steps), (0.6 + 0.1) / 0.5 / 0.01, 3.0);
  EXPECT_NEAR(s.safety.min_obstacle_clearance, -0.35, 1e-9);  // the centre crosses the post's centre
  EXPECT_EQ(s.safety.first_collision_robot, 0);
  EXPECT_NE(s.reason.find("reached"), std::string::npos) << s.reason;
}

TEST(RunStatus, StopOnCollisionEndsTheRunAtTheFirstContact) {
  const RunSummary s =
      run(one_robot("{dt: 0.01, duration: 20, stop_on_collision: true}", kObstacleOnTheWay, kLine));
  EXPECT_EQ(s.status, RunStatus::collision);
  EXPECT_EQ(s.end_without_collision, RunStatus::running);  // nothing else ended it
  ASSERT_TRUE(s.safety.first_collision_time.has_value());
  EXPECT_NEAR(s.end_time, *s.safety.first_collision_time, 1e-12);
  EXPECT_NEAR(s.end_time, (2.0 - 0.3 - 0.05) / 0.5, 0.02);
  EXPECT_EQ(s.safety.collision_steps, 1);
  EXPECT_FALSE(s.time_to_target.has_value());
}

TEST(RunStatus, StuckWhenTheLeaderMakesNoProgressWithinTheWindow) {
  // Heading away from a target behind the robot.
  const std::string away = "{target: [-3.0, 0.0]}";
  const RunSummary s = run(one_robot("{dt: 0.01, duration: 20, stuck_window: 2.0}", away, kLine));
  EXPECT_EQ(s.status, RunStatus::stuck);
  EXPECT_NEAR(s.end_time, 2.0, 1e-9);
  EXPECT_NE(s.reason.find("stuck_window"), std::string::npos) << s.reason;
  // Creeping towards it at 1 mm/s: 2 mm in the window, less than stuck_progress = 0.05 m.
  const RunSummary creeping =
      run(one_robot("{dt: 0.01, duration: 20, stuck_window: 2.0}", "{target: [3.0, 0.0]}", "{type: line, speed: 0.001}"));
  EXPECT_EQ(creeping.status, RunStatus::stuck);
  // With the check disabled the same runs time out.
  EXPECT_EQ(run(one_robot("{dt: 0.01, duration: 5, stuck_window: 0}", away, kLine)).status, RunStatus::timeout);
  EXPECT_EQ(run(one_robot("{dt: 0.01, duration: 5, stuck_progress: 0}", away, kLine)).status, RunStatus::timeout);
}

// Test generators: one that gives up after a second, one whose setup fails,
// one that returns a non-finite reference.
enum class Behaviour { stuck_after_one_second, setup_fails, non_finite };

class TestGenerator : public ReferenceGenerator {
 public:
  explicit TestGenerator(Behaviour b) : behaviour_(b) {}
  GeneratorSpecs specs() const override { return {}; }  // cannot fail: a failed setup is invalid
  SetupResult setup(const PlanningProblem&) override {
    SetupResult r;
    if (behaviour_ == Behaviour::setup_fails) {
      r.ok = false;
      r.message = "test generator: no reference for this world";
    }
    return r;
  }
  Reference reference(double t, const Pose&) override {
    Reference r;
    r.pose = {0.2 * t, 0.0, 0.0};
    r.v = 0.2;
    if (behaviour_ == Behaviour::stuck_after_one_second && t >= 1.0) r.mode = ReferenceMode::stuck;
    if (behaviour_ == Behaviour::non_finite && t >= 0.5) r.pose.x = std::numeric_limits<double>::quiet_NaN();
    return r;
  }
  void advance(double, double) override {}
  void clear() override {}

 private:
  Behaviour behaviour_;
};

StrategyRegistry with_test_generators() {
  StrategyRegistry r = experiments::strategies();
  const std::pair<const char*, Behaviour> kinds[] = {{"test_stuck", Behaviour::stuck_after_one_second},
                                                     {"test_setup_fails", Behaviour::setup_fails},
                                                     {"test_non_finite", Behaviour::non_finite}};
  for (const auto& [name, behaviour] : kinds) {
    Registry<ReferenceGenerator>::Entry e;
    e.name = name;
    e.description = "test generator";
    e.create = [b = behaviour](const ParamValues&) { return std::make_unique<TestGenerator>(b); };
    r.references.add(e);
  }
  return r;
}

TEST(RunStatus, StuckWhenTheGeneratorSaysSo) {
  const RunSummary s = run(one_robot("{dt: 0.01, duration: 20}", "{target: [3.0, 0.0]}", "{type: test_stuck}"),
                           with_test_generators());
  EXPECT_EQ(s.status, RunStatus::stuck);
  EXPECT_NEAR(s.end_time, 1.0, 1e-9);
  EXPECT_NE(s.reason.find("reference generator"), std::string::npos) << s.reason;
}

TEST(RunStatus, InvalidWithTheReasonWhenSetupFails) {
  const RunSummary s = run(one_robot("{dt: 0.01, duration: 20}", "{target: [3.0, 0.0]}", "{type: test_setup_fails}"),
                           with_test_generators());
  EXPECT_EQ(s.status, RunStatus::invalid);
  EXPECT_EQ(s.reason, "test generator: no reference for this world");
  EXPECT_EQ(s.steps, 0);
}

TEST(RunStatus, InvalidWhenTheStateBecomesNonFinite) {
  const RunSummary s = run(one_robot("{dt: 0.01, duration: 20}", "{target: [3.0, 0.0]}", "{type: test_non_finite}"),
                           with_test_generators());
  EXPECT_EQ(s.status, RunStatus::invalid);
  EXPECT_NE(s.reason.find("non-finite"), std::string::npos) << s.reason;
  EXPECT_LT(s.end_time, 1.0);
}

TEST(RunStatus, NoPathWhenAGeneratorThatCanFailFindsNone) {
  // A corner far too tight for the turn radius. (The OMPL planner's no_path has its own test.)
  const RunSummary s = run(one_robot("{dt: 0.01, duration: 20}", "{target: [3.0, 0.0]}",
                                     "{type: waypoints, points: [[1.0, 0.0], [1.0, 0.05]], turn_radius: 2.0}"));
  EXPECT_EQ(s.status, RunStatus::no_path);
  EXPECT_FALSE(s.reason.empty());
}

TEST(RunStatus, SimulationKeysHaveDefaultsValidationAndRoundTrip) {
  const auto& reg = experiments::strategies();
  const Scenario defaults = load_scenario_text(one_robot("{dt: 0.01}", "{target: [2.0, 0.0]}", kLine), "d.yaml", reg);
  EXPECT_FALSE(defaults.simulation.stop_on_collision);
  EXPECT_EQ(defaults.simulation.stuck_window, 10.0);
  EXPECT_EQ(defaults.simulation.stuck_progress, 0.05);

  const Scenario set = load_scenario_text(
      one_robot("{dt: 0.01, stop_on_collision: true, stuck_window: 3.5, stuck_progress: 0.125}", "{target: [2.0, 0.0]}", kLine),
      "s.yaml", reg);
  const std::string resolved = write_scenario_yaml(set);
  const Scenario again = load_scenario_text(resolved, "scenario.resolved.yaml", reg);
  EXPECT_TRUE(again.simulation.stop_on_collision);
  EXPECT_EQ(again.simulation.stuck_window, 3.5);
  EXPECT_EQ(again.simulation.stuck_progress, 0.125);
  EXPECT_EQ(write_scenario_yaml(again), resolved);

  for (const char* bad : {"{stop_on_collision: 3}", "{stuck_window: -1}", "{stuck_progress: -0.1}",
                          "{dt: 0.1, stuck_window: 0.05}", "{stuck_windw: 2}"}) {
    EXPECT_THROW(load_scenario_text(one_robot(bad, "{target: [2.0, 0.0]}", kLine), "bad.yaml", reg), ScenarioError)
        << bad;
  }
}

}  // namespace
}  // namespace lcform
