// The safety monitor in whole runs: per-step clearances of every robot equal
// the analytic disc distances, the run's minima are the minima of the
// recorded steps, a robot driven straight through a thin box at a large step
// is caught by the continuous check, and trajectory.csv / summary.json carry
// the figures.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lcform/collision/safety_monitor.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/commands.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

namespace fs = std::filesystem;

Scenario load(const std::string& text) { return load_scenario_text(text, "safety.yaml", experiments::strategies()); }

// Three robots in a separation-bearing chain along a line past two discs.
const char* kDiscWorld = R"(
name: discs
simulation: {dt: 0.02, duration: 12}
world:
  target: [5.0, 0.0]
  obstacles:
    - {type: circle, center: [2.0, 0.75], radius: 0.2}
    - {type: circle, center: [3.5, -0.85], radius: 0.3}
robot_defaults: {radius: 0.08}
robots:
  - {name: a, pose: [0, 0, 0]}
  - {name: b, pose: [-0.3, 0.25, 0]}
  - {name: c, pose: [-0.3, -0.25, 0]}
leader:
  reference: {type: line, speed: 0.4}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: b, leaders: [a], law: {type: separation_bearing, l: 0.35, psi_deg: 140}}
    - {robot: c, leaders: [a], law: {type: separation_bearing, l: 0.35, psi_deg: 220}}
)";

TEST(SafetyMonitor, EveryStepOfEveryRobotMatchesTheAnalyticDiscDistances) {
  const Scenario sc = load(kDiscWorld);
  const auto run = experiments::simulate(sc, experiments::strategies());
  const auto& rows = run.recorder->robots();
  const std::size_t n = sc.robots.size();
  ASSERT_GT(rows.size(), 100 * n);
  double worst = 0.0;
  double min_obstacle = std::numeric_limits<double>::infinity(), min_robot = min_obstacle;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const RobotRow& row = rows[k];
    const std::size_t i = static_cast<std::size_t>(row.robot);
    const Vec2 p{row.frame.pose.x, row.frame.pose.y};
    const double r = sc.robots[i].radius;
    double obstacle = std::numeric_limits<double>::infinity();
    int nearest = -1;
    for (std::size_t o = 0; o < sc.world.obstacles.size(); ++o) {
      const Circle& c = std::get<Circle>(sc.world.obstacles[o].shape);
      const double d = norm(p - c.center) - c.radius - r;
      if (d < obstacle) {
        obstacle = d;
        nearest = static_cast<int>(o);
      }
    }
    double robot = std::numeric_limits<double>::infinity();
    const std::size_t first = k - k % n;  // the rows of one frame are consecutive
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Pose& q = rows[first + j].frame.pose;
      robot = std::min(robot, std::hypot(p.x - q.x, p.y - q.y) - r - sc.robots[j].radius);
    }
    const SafetySample& s = row.frame.safety;
    EXPECT_EQ(s.obstacle, nearest);
    worst = std::max({worst, std::abs(s.obstacle_clearance - obstacle), std::abs(s.robot_clearance - robot)});
    min_obstacle = std::min(min_obstacle, obstacle);
    min_robot = std::min(min_robot, robot);
  }
  std::printf("monitor against analytic discs: max error %.3g m over %zu robot-steps\n", worst, rows.size());
  EXPECT_LT(worst, 1e-12);
  const SafetyMetrics& safety = run.summary.safety;
  EXPECT_TRUE(safety.measured);
  EXPECT_NEAR(safety.min_obstacle_clearance, min_obstacle, 1e-12);
  EXPECT_NEAR(safety.min_robot_clearance, min_robot, 1e-12);
  EXPECT_GT(safety.min_obstacle_clearance, 0.0);  // the run passes between the discs
  EXPECT_LT(safety.min_obstacle_clearance, 0.3);
  EXPECT_EQ(safety.collision_steps, 0);
  EXPECT_FALSE(safety.first_collision_time.has_value());
  // Per robot, and which one came nearest.
  double per_robot_min = std::numeric_limits<double>::infinity();
  for (const RobotMetrics& m : run.summary.robots) per_robot_min = std::min(per_robot_min, m.min_obstacle_clearance);
  EXPECT_EQ(per_robot_min, safety.min_obstacle_clearance);
  const RobotMetrics& nearest = run.summary.robots[static_cast<std::size_t>(safety.min_obstacle_robot)];
  EXPECT_EQ(nearest.min_obstacle_clearance, safety.min_obstacle_clearance);
  EXPECT_EQ(nearest.min_obstacle_time, safety.min_obstacle_time);
  EXPECT_NE(safety.min_robot_pair[0], safety.min_robot_pair[1]);
}

// One robot at 1 m/s with dt = 0.5 s jumps 0.5 m per step; a 2 cm wall lies
// between two frames. `wall_x` moves it.
std::string thin_wall(double wall_x, double wall_y = 0.0) {
  std::ostringstream s;
  s << R"(
name: tunnel
simulation: {dt: 0.5, duration: 6, integrator: exact}
world:
  target: [4.0, 0.0]
  arrival_radius: 0.3
  obstacles:
    - {name: wall, type: box, center: [)"
    << wall_x << ", " << wall_y << R"(], size: [0.02, 1.0]}
robots:
  - {name: fast, pose: [0, 0, 0], radius: 0.05}
leader:
  reference: {type: line, speed: 1.0}
  tracking: {type: kanayama}
)";
  return s.str();
}

TEST(SafetyMonitor, ContinuousCheckCatchesTunnellingThroughAThinBox) {
  const auto run = experiments::simulate(load(thin_wall(1.25)), experiments::strategies());
  // No frame sees the robot touching the wall: the discrete check alone misses it.
  bool any_frame_touching = false;
  for (const RobotRow& row : run.recorder->robots()) any_frame_touching |= row.frame.safety.obstacle_clearance <= 0.0;
  EXPECT_FALSE(any_frame_touching);
  EXPECT_GT(run.summary.safety.min_obstacle_clearance, 0.1);
  // The swept disc did not.
  EXPECT_EQ(run.summary.status, RunStatus::collision);
  EXPECT_EQ(run.summary.end_without_collision, RunStatus::reached);
  EXPECT_GE(run.summary.safety.swept_collision_steps, 1);
  EXPECT_EQ(run.summary.safety.collision_steps, run.summary.safety.swept_collision_steps);
  ASSERT_TRUE(run.summary.safety.first_collision_time.has_value());
  EXPECT_DOUBLE_EQ(*run.summary.safety.first_collision_time, 1.5);  // the frame after the jump over x = 1.25
  EXPECT_TRUE(run.summary.time_to_target.has_value());
}

TEST(SafetyMonitor, TheSameWallOutOfTheWayIsNoCollision) {
  const auto run = experiments::simulate(load(thin_wall(1.25, 0.7)), experiments::strategies());
  EXPECT_EQ(run.summary.status, RunStatus::reached);
  EXPECT_EQ(run.summary.safety.collision_steps, 0);
  // Nearest at the frames x = 1.0 and 1.5, 0.24 m before and after the wall's corner (1.24 or 1.26, 0.2).
  EXPECT_NEAR(run.summary.safety.min_obstacle_clearance, std::hypot(0.24, 0.2) - 0.05, 1e-9);
}

TEST(SafetyMonitor, MonitorAloneReportsOverlapsAndTheirDepth) {
  World w;
  w.obstacles.push_back({"disc", Circle{{0.0, 0.0}, 0.5}});
  const collision::CollisionWorld world(w);
  Scenario sc;
  sc.simulation.dt = 0.1;
  sc.robots.resize(2);
  sc.robots[0].radius = 0.1;
  sc.robots[1].radius = 0.2;
  collision::SafetyMonitor monitor(world, sc);
  StepFrame frame;
  frame.robots.resize(2);
  frame.robots[0].pose = {0.55, 0.0, 0.0};  // 0.05 into the disc
  frame.robots[1].pose = {0.55, 0.25, 0.0};   // 0.05 into robot 0
  EXPECT_TRUE(monitor.measure(frame));
  EXPECT_NEAR(frame.robots[0].safety.obstacle_clearance, -0.05, 1e-12);
  EXPECT_NEAR(frame.robots[1].safety.robot_clearance, -0.05, 1e-12);
  EXPECT_EQ(frame.robots[1].safety.robot, 0);
  EXPECT_TRUE(frame.robots[0].safety.in_collision);
  EXPECT_FALSE(frame.robots[0].safety.swept_only);
  // Next frame, both clear again and far apart, and robot 1 jumped across the disc.
  frame.step = 1;
  frame.robots[0].pose = {2.0, 0.0, 0.0};
  frame.robots[1].pose = {-2.0, 0.25, 0.0};
  EXPECT_TRUE(monitor.measure(frame));
  EXPECT_TRUE(frame.robots[1].safety.in_collision);
  EXPECT_FALSE(frame.robots[1].safety.swept_only);  // it was touching at the previous frame
  EXPECT_GT(frame.robots[1].safety.obstacle_clearance, 1.0);
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SafetyMonitor, OutputsCarryThePerStepAndRunFigures) {
  const fs::path parent = fs::path(LCFORM_BINARY_DIR) / "test-output" / "safety";
  fs::remove_all(parent);
  fs::create_directories(parent);
  const fs::path scenario = parent / "tunnel.yaml";
  std::ofstream(scenario) << thin_wall(1.25);
  experiments::RunArgs args;
  args.scenario = scenario.string();
  args.out = (parent / "run").string();
  args.figures = false;
  args.quiet = true;
  std::ostringstream out, err;
  experiments::run_command(args, out, err);  // exit code 3: the run ended in a collision
  const std::string csv = read(parent / "run" / "trajectory.csv");
  ASSERT_EQ(csv.rfind("t,robot,x,y,theta,v_cmd,omega_cmd,v,omega,v_left,v_right,singular,limited,"
                      "clearance_obstacle,clearance_robot,in_collision,team,v_filtered,omega_filtered,filter\n", 0), 0u)
      << err.str();
  EXPECT_NE(csv.find(",,1,team1,"), std::string::npos);  // one robot: no robot clearance; in collision at some row
  const auto summary = nlohmann::json::parse(read(parent / "run" / "summary.json"));
  EXPECT_EQ(summary["outcome"]["status"], "collision");
  EXPECT_EQ(summary["outcome"]["end_without_collision"], "reached");
  const auto& safety = summary["safety"];
  EXPECT_EQ(safety["first_collision_time"], 1.5);
  EXPECT_EQ(safety["first_collision_robot"], "fast");
  EXPECT_GE(safety["swept_collision_steps"].get<int>(), 1);
  EXPECT_EQ(safety["min_obstacle_clearance"]["obstacle"], "wall");
  EXPECT_TRUE(safety["min_robot_clearance"]["clearance"].is_null());
  EXPECT_EQ(safety["robots"][0]["first_collision_time"], 1.5);
  EXPECT_TRUE(summary["timing"]["max_step_time"].is_number());
  EXPECT_GE(summary["timing"]["max_step_time"].get<double>(), summary["timing"]["mean_step_time"].get<double>());
}

}  // namespace
}  // namespace lcform
