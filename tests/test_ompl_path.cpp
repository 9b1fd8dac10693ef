// The OMPL path baseline (planners/ompl_path_generator.hpp): every planner
// finds a path that keeps the formation disc off the obstacles, a run tracks
// it to the target with the formation kept, a walled-off target ends as
// no_path, and the same seed in reproducible mode gives the identical path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "lcform/collision/collision_world.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/planners/ompl_path_generator.hpp"

namespace lcform::planners {
namespace {

// Least footprint-to-obstacle distance over every robot and recorded step [m],
// measured here with the FCL collision world (exact for every shape).
double measured_clearance(const experiments::RunResult& run) {
  const Scenario& s = run.simulator->scenario();
  const collision::CollisionWorld cw(s.world);
  double least = 1e9;
  for (const RobotRow& row : run.recorder->robots()) {
    const double r = s.robots[static_cast<std::size_t>(row.robot)].radius;
    least = std::min(least, cw.disc_distance({row.frame.pose.x, row.frame.pose.y}, r).distance);
  }
  return least;
}

// A wall across the way with a 1.2 m gap at its top, a box and a triangle behind it.
World cluttered_world() {
  World w;
  w.target = Vec2{6.0, 0.0};
  w.obstacles.push_back({"wall", Box{{2.5, -0.6}, {0.2, 3.2}, 0.0}});
  w.obstacles.push_back({"block", Box{{4.2, 0.9}, {0.8, 0.5}, deg_to_rad(25.0)}});
  w.obstacles.push_back({"tri", ConvexPolygon{{{4.5, -0.8}, {5.2, -0.8}, {4.8, -0.2}}}});
  return w;
}

PlanningProblem problem_for(const World& world, std::uint64_t seed) {
  PlanningProblem p;
  p.world = &world;
  p.leader_start = {0.0, 0.0, 0.0};
  p.formation_radius = 0.3;
  p.dt = 0.01;
  p.seed = seed;
  return p;
}

// Least distance of the formation disc along the rounded path to any obstacle [m].
double least_clearance(const OmplPathGenerator& gen, const World& world, double formation_radius) {
  const collision::CollisionWorld cw(world);
  double least = 1e9;
  for (double s = 0.0; s <= gen.path().length; s += 0.005) {
    const PathSample p = sample_rounded_path(gen.path(), s);
    least = std::min(least, cw.disc_distance({p.pose.x, p.pose.y}, formation_radius).distance);
  }
  return least;
}

TEST(OmplPath, EveryPlannerAvoidsTheInflatedObstacles) {
  const World world = cluttered_world();
  for (OmplPlanner planner : {OmplPlanner::rrt_connect, OmplPlanner::rrt_star, OmplPlanner::prm_star,
                              OmplPlanner::lazy_prm_star, OmplPlanner::bit_star}) {
    OmplPathGenerator::Options o;
    o.planner = planner;
    o.time_budget = 0.2;
    OmplPathGenerator gen(o);
    const SetupResult r = gen.setup(problem_for(world, 3));
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_GT(r.planning_time, 0.0);
    EXPECT_NE(r.message.find("Exact solution"), std::string::npos) << r.message;
    // The polyline keeps formation radius + clearance; the rounded path at least the formation radius.
    const double least = least_clearance(gen, world, 0.3);
    EXPECT_GE(least, 0.0) << to_string(planner);
    const Vec2 end = gen.waypoints().back();
    EXPECT_EQ(end.x, 6.0);
    EXPECT_EQ(end.y, 0.0);
    // The gap is at the top: the path goes over y = 1.0 at the wall.
    std::printf("%-14s %s; least clearance %.3f m, planning %.3f s\n", to_string(planner), r.message.c_str(), least,
                r.planning_time);
  }
}

TEST(OmplPath, SameSeedInReproducibleModeGivesTheSamePath) {
  const World world = cluttered_world();
  for (OmplPlanner planner : {OmplPlanner::rrt_connect, OmplPlanner::rrt_star, OmplPlanner::lazy_prm_star,
                              OmplPlanner::bit_star}) {
    OmplPathGenerator::Options o;
    o.planner = planner;
    o.reproducible = true;
    o.iterations = 3000;
    auto plan = [&](std::uint64_t seed) {
      OmplPathGenerator gen(o);
      const SetupResult r = gen.setup(problem_for(world, seed));
      EXPECT_TRUE(r.ok) << r.message;
      return gen.waypoints();
    };
    const auto a = plan(7), b = plan(7), c = plan(8);
    ASSERT_EQ(a.size(), b.size()) << to_string(planner);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].x, b[i].x) << to_string(planner) << " vertex " << i;
      EXPECT_EQ(a[i].y, b[i].y) << to_string(planner) << " vertex " << i;
    }
    bool differs = a.size() != c.size();
    for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = a[i].x != c[i].x || a[i].y != c[i].y;
    EXPECT_TRUE(differs) << to_string(planner) << ": another seed should give another path";
  }
}

const char* kRun = R"(name: NAME
seed: 5
simulation: {dt: 0.01, duration: 120}
world:
  target: TARGET
  arrival_radius: 0.05
  obstacles:
    - {name: wall, type: box, center: [2.5, -0.6], size: [0.2, 3.2]}
    - {name: block, type: box, center: [4.2, 0.9], size: [0.8, 0.5], angle_deg: 25}
    - {name: tri, type: polygon, points: [[4.5, -0.8], [5.2, -0.8], [4.8, -0.2]]}
EXTRA
robot_defaults: {radius: 0.05, head_offset: 0.05, wheel_separation: 0.1}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints, mirror: true}
leader:
  reference: {type: TYPE, reproducible: true, iterations: 3000}
  tracking: {type: kanayama}
formation: {preset: SB12C_SB13SB23C, l12: 0.2, psi12_deg: 260, l13: 0.2, l23: 0.2}
)";

experiments::RunResult run(const std::string& type, const std::string& target, const std::string& extra) {
  std::string text = kRun;
  text.replace(text.find("NAME"), 4, "ompl_" + type);
  text.replace(text.find("TARGET"), 6, target);
  text.replace(text.find("EXTRA"), 5, extra);
  text.replace(text.find("TYPE"), 4, type);
  const auto& reg = experiments::strategies();
  return experiments::simulate(load_scenario_text(text, "ompl.yaml", reg), reg);
}

TEST(OmplPath, RunReachesTheTargetWithTheFormationKept) {
  for (const char* type : {"ompl_path", "ompl_lazy_prm_star"}) {
    const auto r = run(type, "[6.0, 0.0]", "");
    ASSERT_EQ(r.summary.status, RunStatus::reached) << type << ": " << r.summary.reason;
    EXPECT_GT(r.summary.planning_time, 0.0);
    EXPECT_GT(measured_clearance(r), 0.0) << type;
    double worst_l = 0.0;
    for (const ConstraintMetrics& c : r.summary.constraints)
      if (c.label.kind == ConstraintKind::distance) worst_l = std::max(worst_l, c.max_error.value());
    EXPECT_LT(worst_l, 0.05) << type;
    std::printf("%s: t = %.2f s, planning %.4f s, min clearance %.3f m, worst l error %.4f m\n  %s\n", type,
                r.summary.time_to_target.value_or(-1.0), r.summary.planning_time,
                measured_clearance(r), worst_l, r.simulator->setup_result().message.c_str());
  }
}

TEST(OmplPath, WalledOffTargetEndsAsNoPath) {
  const std::string ring = "    - {name: n, type: box, center: [8.0, 1.0], size: [2.2, 0.2]}\n"
                           "    - {name: s, type: box, center: [8.0, -1.0], size: [2.2, 0.2]}\n"
                           "    - {name: e, type: box, center: [9.0, 0.0], size: [0.2, 2.2]}\n"
                           "    - {name: w, type: box, center: [7.0, 0.0], size: [0.2, 2.2]}";
  const auto r = run("ompl_rrt_connect", "[8.0, 0.0]", ring);
  EXPECT_EQ(r.summary.status, RunStatus::no_path);
  EXPECT_NE(r.simulator->setup_result().message.find("rrt_connect"), std::string::npos);
  std::printf("no_path: %s (%.3f s)\n", r.simulator->setup_result().message.c_str(),
              r.simulator->setup_result().planning_time);
}

}  // namespace
}  // namespace lcform::planners
