// The potential-field baseline (planners/potential_field_generator.hpp): its
// gradient against the closed form, a run past an obstacle that reaches the
// target with the formation kept, and the U-shaped trap that ends as `stuck`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "lcform/collision/collision_world.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/planners/potential_field_generator.hpp"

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

TEST(PotentialField, GradientMatchesTheClosedFormForACircle) {
  World world;
  world.target = Vec2{5.0, 0.0};
  world.obstacles.push_back({"o", Circle{{2.0, 0.0}, 0.3}});
  PotentialFieldGenerator::Options o;
  PotentialFieldGenerator gen(o);
  PlanningProblem problem;
  problem.world = &world;
  problem.formation_radius = 0.2;
  ASSERT_TRUE(gen.setup(problem).ok);
  const Vec2 p{1.5, 0.3};
  int dominant = -2;
  const Vec2 g = gen.gradient(p, &dominant);
  EXPECT_EQ(dominant, 0);
  // Conic attraction (|p - G| > d*) plus the repulsion along the radial unit vector.
  const Vec2 to_p = p - *world.target;
  const Vec2 att = (o.k_att * o.conic_distance / norm(to_p)) * to_p;
  const Vec2 radial = (1.0 / norm(p - Vec2{2.0, 0.0})) * (p - Vec2{2.0, 0.0});
  const double rho = norm(p - Vec2{2.0, 0.0}) - 0.3 - 0.2;
  const double factor = -o.k_rep * (1.0 / rho - 1.0 / o.rho0) / (rho * rho);
  EXPECT_NEAR(g.x, att.x + factor * radial.x, 1e-6);
  EXPECT_NEAR(g.y, att.y + factor * radial.y, 1e-6);
}

const char* kBase = R"(name: NAME
seed: 1
simulation: {dt: 0.01, duration: 120}
world:
  target: [6.0, 0.0]
  arrival_radius: 0.05
  obstacles:
OBSTACLES
robot_defaults: {radius: 0.05, head_offset: 0.05, wheel_separation: 0.1}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints, mirror: true}
leader:
  reference: {type: potential_field, speed: 0.2}
  tracking: {type: kanayama}
formation: {preset: SB12C_SB13SB23C, l12: 0.2, psi12_deg: 260, l13: 0.2, l23: 0.2}
)";

experiments::RunResult run(const std::string& name, const std::string& obstacles) {
  std::string text = kBase;
  text.replace(text.find("NAME"), 4, name);
  text.replace(text.find("OBSTACLES"), 9, obstacles);
  const auto& reg = experiments::strategies();
  const Scenario s = load_scenario_text(text, name + ".yaml", reg);
  return experiments::simulate(s, reg);
}

TEST(PotentialField, PassesAnObstacleAndKeepsTheFormation) {
  const auto r = run("pf_pass", "    - {name: post, type: circle, center: [3.0, -0.35], radius: 0.3}\n"
                                "    - {name: block, type: box, center: [4.5, 0.6], size: [0.4, 0.4], angle_deg: 20}");
  ASSERT_EQ(r.summary.status, RunStatus::reached) << r.summary.reason;
  EXPECT_GT(measured_clearance(r), 0.0);
  double worst_l = 0.0;
  for (const ConstraintMetrics& c : r.summary.constraints)
    if (c.label.kind == ConstraintKind::distance) worst_l = std::max(worst_l, c.max_error.value());
  EXPECT_LT(worst_l, 0.05);
  bool saw_obstacle = false;
  for (const LeaderRow& row : r.recorder->leader()) saw_obstacle |= row.frame.reference.obstacle >= 0;
  EXPECT_TRUE(saw_obstacle);
  std::printf("pass: t = %.2f s, min clearance %.3f m, worst l error %.4f m\n",
              r.summary.time_to_target.value_or(-1.0), measured_clearance(r), worst_l);
}

TEST(PotentialField, GetsStuckInTheUTrap) {
  // A U of three boxes open towards the start; the target lies behind its bottom.
  const auto r = run("pf_trap",
                     "    - {name: bottom, type: box, center: [4.0, 0.0], size: [0.2, 2.4]}\n"
                     "    - {name: upper, type: box, center: [3.3, 1.1], size: [1.6, 0.2]}\n"
                     "    - {name: lower, type: box, center: [3.3, -1.1], size: [1.6, 0.2]}");
  EXPECT_EQ(r.summary.status, RunStatus::stuck);
  EXPECT_LT(r.summary.end_time, 60.0);  // detected, not a timeout at 120 s
  const auto& leader = r.recorder->leader();
  ASSERT_FALSE(leader.empty());
  EXPECT_EQ(leader.back().frame.reference.mode, ReferenceMode::stuck);
  // The reference sits inside the U, in front of its bottom, short of the target.
  const Pose& p = leader.back().frame.reference.pose;
  EXPECT_GT(p.x, 2.5);
  EXPECT_LT(p.x, 3.9);
  EXPECT_LT(std::abs(p.y), 0.5);
  EXPECT_GT(measured_clearance(r), 0.0);
  std::printf("trap: stuck at t = %.2f s, reference (%.3f, %.3f)\n", r.summary.end_time, p.x, p.y);
}

}  // namespace
}  // namespace lcform::planners
