// Moving obstacles, teams and safety filters in the simulator (issue 15):
// each motion's exact state (closed form, docs/equations.md section 13.1),
// the recorded obstacle rows equal to the closed form bit for bit after a
// long run (no drift), a fast obstacle caught by the continuous check at a
// large dt, the CBF filter inert bit for bit where nothing binds, and two
// teams' runs deterministic; the shipped crossing.yaml and
// two_formations.yaml with their four outcomes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lcform/core/motion.hpp"
#include "lcform/core/moving_world.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/compare_suite.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

constexpr double kPiValue = 3.14159265358979323846;

TEST(Motion, ConstantVelocityIsExact) {
  const ObstacleMotion m = ConstantVelocityMotion{{0.3, -0.4}};
  const MotionState s = motion_state(m, {1.0, 2.0}, 7.5);
  EXPECT_NEAR(s.position.x, 1.0 + 0.3 * 7.5, 1e-15);
  EXPECT_NEAR(s.position.y, 2.0 - 0.4 * 7.5, 1e-15);
  EXPECT_EQ(s.velocity.x, 0.3);
  EXPECT_EQ(s.velocity.y, -0.4);
  EXPECT_NEAR(s.heading, std::atan2(-0.4, 0.3), 1e-15);
  EXPECT_NEAR(motion_path_length(m, 1.0, 3.0), 1.0, 1e-15);  // 2 s at 0.5 m/s
  EXPECT_NEAR(motion_peak_speed(m), 0.5, 1e-15);
}

TEST(Motion, WaypointsLoopAndStop) {
  // A unit square at 0.5 m/s: 8 s a lap.
  WaypointMotion w;
  w.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  w.speed = 0.5;
  w.loop = true;
  prepare_waypoints(w);
  const ObstacleMotion loop = w;
  EXPECT_TRUE(motion_start_problem(loop, {0, 0}).empty());
  EXPECT_FALSE(motion_start_problem(loop, {0.5, 0}).empty());
  for (const double lap : {0.0, 8.0, 8.0e5}) {
    SCOPED_TRACE(lap);
    const MotionState a = motion_state(loop, {0, 0}, lap + 3.0);  // 1.5 m along: half way up the second side
    EXPECT_NEAR(a.position.x, 1.0, 1e-9);
    EXPECT_NEAR(a.position.y, 0.5, 1e-9);
    EXPECT_NEAR(a.velocity.x, 0.0, 1e-12);
    EXPECT_NEAR(a.velocity.y, 0.5, 1e-12);
    EXPECT_NEAR(a.heading, kPiValue / 2, 1e-12);
    const MotionState b = motion_state(loop, {0, 0}, lap + 7.0);  // on the closing side (0,1) -> (0,0)
    EXPECT_NEAR(b.position.x, 0.0, 1e-9);
    EXPECT_NEAR(b.position.y, 0.5, 1e-9);
    EXPECT_NEAR(b.velocity.y, -0.5, 1e-12);
  }
  // Without loop: it stops at the last point and keeps its last heading.
  w.loop = false;
  prepare_waypoints(w);
  const ObstacleMotion once = w;
  const MotionState end = motion_state(once, {0, 0}, 100.0);
  EXPECT_EQ(end.position.x, 0.0);
  EXPECT_EQ(end.position.y, 1.0);
  EXPECT_EQ(end.velocity.x, 0.0);
  EXPECT_EQ(end.velocity.y, 0.0);
  EXPECT_NEAR(end.heading, kPiValue, 1e-12);
  EXPECT_NEAR(motion_path_length(once, 0.0, 100.0), 3.0, 1e-12);
}

TEST(Motion, CircleIsExact) {
  CircularMotion c;
  c.center = {1.0, -1.0};
  c.radius = 2.0;
  c.angular_speed = 0.5;
  c.phase = 0.0;  // starts at centre + (2, 0)
  const ObstacleMotion m = c;
  EXPECT_TRUE(motion_start_problem(m, {3.0, -1.0}).empty());
  EXPECT_FALSE(motion_start_problem(m, {3.1, -1.0}).empty());
  const MotionState s = motion_state(m, {3.0, -1.0}, kPiValue);  // a quarter turn
  EXPECT_NEAR(s.position.x, 1.0, 1e-12);
  EXPECT_NEAR(s.position.y, 1.0, 1e-12);
  EXPECT_NEAR(s.velocity.x, -1.0, 1e-12);  // w r (-sin, cos)
  EXPECT_NEAR(s.velocity.y, 0.0, 1e-12);
  EXPECT_NEAR(motion_peak_speed(m), 1.0, 1e-15);
}

Scenario load(const std::string& text, const std::vector<std::string>& sets = {}) {
  LoadOptions options;
  for (const auto& s : sets) options.overrides.push_back(parse_override(s));
  return load_scenario_text(text, "test.yaml", experiments::strategies(), options);
}

// One robot going along x at 0.2 m/s, an obstacle disc that moves.
std::string one_robot(double dt, double duration, const std::string& obstacle) {
  return "name: moving\n"
         "simulation: {dt: " + std::to_string(dt) + ", duration: " + std::to_string(duration) + ", settling_time: 0}\n"
         "world:\n  obstacles:\n    - " + obstacle + "\n"
         "robots:\n  - {name: r1, pose: [0, 0, 0]}\n"
         "leader:\n  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\n";
}

TEST(MovingWorld, RecordedObstacleStatesAreTheClosedFormBitForBit) {
  const Scenario sc = load(one_robot(0.01, 200.0,
                                     "{name: walker, type: circle, center: [5, 5], radius: 0.2, "
                                     "motion: {type: circle, center: [5, 4], radius: 1, angular_speed: 0.7}}"));
  const auto run = experiments::simulate(sc, experiments::strategies());
  const Obstacle& o = sc.world.obstacles[0];
  ASSERT_TRUE(o.motion.has_value());
  ASSERT_GT(run.recorder->obstacles().size(), 19000u);
  for (const ObstacleRow& row : run.recorder->obstacles()) {
    const MotionState exact = motion_state(*o.motion, obstacle_reference_point(o), row.t);
    ASSERT_EQ(row.state.position.x, exact.position.x) << row.t;
    ASSERT_EQ(row.state.position.y, exact.position.y) << row.t;
    // And on the circle, after 20 000 steps as at the first.
    ASSERT_NEAR(std::hypot(row.state.position.x - 5.0, row.state.position.y - 4.0), 1.0, 1e-12) << row.t;
  }
}

TEST(MovingWorld, FastObstacleIsCaughtBetweenFramesAtALargeDt) {
  // dt = 0.1 s and an obstacle at 21 m/s across the robot's path: at the
  // frames it is 1.05 m to either side (no overlap), within the step it
  // sweeps through the robot. The continuous check, in the obstacle's frame,
  // sees it; the same obstacle 1 m ahead of the robot's path does not touch it.
  const std::string across = "{type: circle, center: [0.01, -1.05], radius: 0.1, motion: {type: constant_velocity, velocity: [0, 21]}}";
  const auto hit = experiments::simulate(load(one_robot(0.1, 1.0, across)), experiments::strategies());
  EXPECT_EQ(hit.summary.status, RunStatus::collision);
  ASSERT_TRUE(hit.summary.safety.first_collision_time.has_value());
  EXPECT_NEAR(*hit.summary.safety.first_collision_time, 0.1, 1e-12);
  EXPECT_GE(hit.summary.safety.swept_collision_steps, 1);
  const std::string ahead = "{type: circle, center: [1.01, -1.05], radius: 0.1, motion: {type: constant_velocity, velocity: [0, 21]}}";
  const auto miss = experiments::simulate(load(one_robot(0.1, 1.0, ahead)), experiments::strategies());
  EXPECT_NE(miss.summary.status, RunStatus::collision);
  EXPECT_EQ(miss.summary.safety.collision_steps, 0);
}

TEST(MovingWorld, PotentialFieldReactsToAnObstacleThatMovesIntoItsWay) {
  // At t = 0 the disc is 3 m off the line to the target; by t = 6 s it has
  // moved onto it and stays, 9 s before the robot gets there. The straight
  // line drives into it; the potential field, which sees it where it is at
  // every step, goes round it.
  const std::string blocker =
      "{name: blocker, type: circle, center: [3.0, -3.0], radius: 0.3, "
      "motion: {type: waypoints, points: [[3.0, -3.0], [3.0, -0.1]], speed: 0.5}}";
  std::string text = one_robot(0.01, 60.0, blocker);
  text.replace(text.find("world:\n"), 7, "world:\n  target: [6.0, 0.0]\n  arrival_radius: 0.05\n");
  const auto line = experiments::simulate(load(text), experiments::strategies());
  EXPECT_EQ(line.summary.status, RunStatus::collision);
  const auto field = experiments::simulate(load(text, {"leader.reference={type: potential_field}"}), experiments::strategies());
  EXPECT_EQ(field.summary.status, RunStatus::reached) << field.summary.reason;
  EXPECT_EQ(field.summary.safety.collision_steps, 0);
  EXPECT_GT(field.summary.safety.min_obstacle_clearance, 0.0);
}

std::string paper_path() { return std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml"; }

// A file with one `teams:` entry is written back as a single formation: its
// team's target and arrival radius become the world's, and the resolved file
// reloads to the same run (found by the scenario loader's fuzzer).
TEST(MovingWorld, OneTeamWritesBackWithItsTarget) {
  const std::string text = R"(name: one_team
simulation: {dt: 0.01, duration: 30}
world:
  obstacles: []
leader:
  reference: {type: limit_cycle, r_v: 0.8}
  tracking: {type: kanayama}
teams:
  - name: east
    target: [4.0, 0.0]
    arrival_radius: 0.07
    robots:
      - {name: a, pose: [0, 0, 0]}
)";
  const Scenario sc = load_scenario_text(text, "one_team.yaml", experiments::strategies());
  const std::string resolved = write_scenario_yaml(sc);
  const Scenario again = load_scenario_text(resolved, "one_team.resolved.yaml", experiments::strategies());
  ASSERT_EQ(again.teams.size(), 1u);
  ASSERT_TRUE(again.teams[0].target.has_value()) << resolved;
  EXPECT_EQ(again.teams[0].target->x, 4.0);
  EXPECT_EQ(again.teams[0].target->y, 0.0);
  EXPECT_EQ(again.teams[0].arrival_radius, 0.07);
  EXPECT_EQ(write_scenario_yaml(again), resolved);
  EXPECT_EQ(experiments::simulate(sc, experiments::strategies()).trajectory_hash,
            experiments::simulate(again, experiments::strategies()).trajectory_hash);
}

TEST(SafetyFilter, InertWhereNothingBindsBitForBit) {
  // The paper's run with the CBF filter on every robot: the formation passes
  // the obstacle with more than the filter's safety distance, no barrier
  // binds, and the trajectory is the unfiltered one bit for bit.
  LoadOptions plain;
  const Scenario a = load_scenario_file(paper_path(), experiments::strategies(), plain);
  LoadOptions filtered;
  filtered.overrides.push_back(parse_override("robot_defaults.safety_filter={type: cbf, safety_distance: 0.01, gain: 3}"));
  const Scenario b = load_scenario_file(paper_path(), experiments::strategies(), filtered);
  const auto ra = experiments::simulate(a, experiments::strategies());
  const auto rb = experiments::simulate(b, experiments::strategies());
  EXPECT_EQ(rb.summary.filter_steps, 0);
  EXPECT_EQ(ra.trajectory_hash, rb.trajectory_hash);
  // The same filter with a safety distance that binds acts, and changes the run.
  LoadOptions binding;
  binding.overrides.push_back(parse_override("robot_defaults.safety_filter={type: cbf, safety_distance: 0.6, gain: 3}"));
  const auto rc = experiments::simulate(load_scenario_file(paper_path(), experiments::strategies(), binding),
                                        experiments::strategies());
  EXPECT_GT(rc.summary.filter_steps, 0);
  EXPECT_NE(rc.trajectory_hash, ra.trajectory_hash);
}

std::string scenarios_dir() { return std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios"; }

experiments::RunResult run_file(const std::string& name, const std::vector<std::string>& sets = {}) {
  LoadOptions options;
  for (const auto& s : sets) options.overrides.push_back(parse_override(s));
  const Scenario sc = load_scenario_file(scenarios_dir() + "/" + name, experiments::strategies(), options);
  return experiments::simulate(sc, experiments::strategies());
}

TEST(ShippedScenarios, CrossingAndTwoFormationsHaveTheirFourOutcomes) {
  // crossing.yaml: the limit cycle round the patrol reaches with no collision;
  // the leader on a straight line drives into it.
  const auto crossing = run_file("crossing.yaml");
  EXPECT_EQ(crossing.summary.status, RunStatus::reached) << crossing.summary.reason;
  EXPECT_EQ(crossing.summary.safety.collision_steps, 0);
  ASSERT_EQ(crossing.summary.teams.size(), 1u);
  EXPECT_GT(crossing.recorder->obstacles().size(), 1000u);  // the patrol is recorded (obstacles.csv)
  const auto line = run_file("crossing.yaml", {"leader.reference={type: line, speed: 0.2}"});
  EXPECT_EQ(line.summary.status, RunStatus::collision);
  EXPECT_GT(line.summary.safety.collision_steps, 0);

  // two_formations.yaml: both teams reach, no collision, the filters act and
  // keep the footprints their safety distance apart; on straight lines
  // without the filter the formations collide.
  const auto swap = run_file("two_formations.yaml");
  EXPECT_EQ(swap.summary.status, RunStatus::reached) << swap.summary.reason;
  ASSERT_EQ(swap.summary.teams.size(), 2u);
  for (const TeamSummary& t : swap.summary.teams) EXPECT_EQ(t.status, RunStatus::reached) << t.name;
  EXPECT_EQ(swap.summary.safety.collision_steps, 0);
  EXPECT_GT(swap.summary.filter_steps, 0);
  EXPECT_EQ(swap.summary.filter_infeasible_steps, 0);
  EXPECT_GE(swap.summary.safety.min_robot_clearance, 0.05 - 1e-3);
  const auto straight = run_file("two_formations.yaml", {"leader.reference={type: line, speed: 0.2}",
                                                         "robot_defaults.safety_filter=null"});
  EXPECT_EQ(straight.summary.status, RunStatus::collision);
  EXPECT_EQ(straight.summary.filter_steps, 0);
  for (const TeamSummary& t : straight.summary.teams) EXPECT_EQ(t.status, RunStatus::collision) << t.name;
}

TEST(Teams, TwoTeamsAreDeterministicWithAnyNumberOfJobs) {
  // The same two-team run twice: bit for bit.
  const auto a = run_file("two_formations.yaml");
  const auto b = run_file("two_formations.yaml");
  EXPECT_EQ(a.trajectory_hash, b.trajectory_hash);
  // A suite of the two files, two methods and sensing noise drawn from the
  // episode seeds: the same hashes with 1 and 3 worker threads.
  using namespace experiments;
  SuiteLoadOptions o;
  o.scenario_overrides.push_back(parse_override("faults={sensing: {pose_noise_std: [0.002, 0.002, 0.01]}}"));
  const std::string text =
      "name: moving_jobs\nseed: 3\nreproducible: true\nbase_scenario: paper.yaml\n"
      "methods:\n  - {name: lc, reference: {type: limit_cycle, r_v: 0.9}}\n"
      "  - {name: pf, reference: {type: potential_field}}\n"
      "families:\n  - {name: moving, type: fixed, scenarios: [crossing.yaml, two_formations.yaml]}\n";
  const Suite suite = load_suite_text(text, scenarios_dir() + "/moving_jobs.yaml", scenarios_dir(), strategies(), o);
  const SuiteResults one = run_suite(suite, strategies(), 1);
  const SuiteResults three = run_suite(suite, strategies(), 3);
  ASSERT_EQ(one.episodes.size(), 4u);
  ASSERT_EQ(three.episodes.size(), 4u);
  for (std::size_t i = 0; i < one.episodes.size(); ++i) {
    EXPECT_EQ(one.episodes[i].trajectory_hash.size(), 16u) << one.episodes[i].reason;
    EXPECT_EQ(one.episodes[i].trajectory_hash, three.episodes[i].trajectory_hash) << i;
    EXPECT_EQ(one.episodes[i].status, three.episodes[i].status) << i;
  }
  EXPECT_NE(one.episodes[0].trajectory_hash, one.episodes[1].trajectory_hash);
}

}  // namespace
}  // namespace lcform
