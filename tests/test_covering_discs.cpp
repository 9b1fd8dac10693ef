// Covering discs of boxes and polygons (planners/covering_discs.hpp): every
// point of the shape lies in some disc, the free space given up matches the
// stated formula, a covering does not close a passage the shapes leave open,
// and the limit-cycle generator goes round a long wall seen as a chain of discs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lcform/collision/collision_world.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/planners/covering_discs.hpp"
#include "lcform/planners/limit_cycle_generator.hpp"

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

// Every grid point inside the shape (and every vertex) lies in some disc.
void expect_covered(const Obstacle& o, const std::vector<Circle>& discs, double cell) {
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const Circle& c : discs) {
    x0 = std::min(x0, c.center.x - c.radius);
    x1 = std::max(x1, c.center.x + c.radius);
    y0 = std::min(y0, c.center.y - c.radius);
    y1 = std::max(y1, c.center.y + c.radius);
  }
  auto covered = [&](Vec2 p) {
    for (const Circle& c : discs)
      if (norm(p - c.center) <= c.radius) return true;
    return false;
  };
  int inside = 0;
  for (double x = x0; x <= x1; x += cell) {
    for (double y = y0; y <= y1; y += cell) {
      if (surface_distance(o, {x, y}) > 0.0) continue;
      ++inside;
      ASSERT_TRUE(covered({x, y})) << o.name << " (" << x << ", " << y << ")";
    }
  }
  EXPECT_GT(inside, 100) << o.name;
  std::vector<Vec2> corners;
  if (const auto* b = std::get_if<Box>(&o.shape)) corners = box_corners(*b);
  if (const auto* p = std::get_if<ConvexPolygon>(&o.shape)) corners = p->vertices;
  for (const Vec2& v : corners) EXPECT_TRUE(covered(v)) << o.name << " vertex (" << v.x << ", " << v.y << ")";
}

TEST(CoveringDiscs, CircleIsItsOwnCover) {
  const Obstacle o{"c", Circle{{1.0, 2.0}, 0.4}};
  const auto discs = covering_discs(o);
  ASSERT_EQ(discs.size(), 1u);
  EXPECT_EQ(discs[0].radius, 0.4);
}

TEST(CoveringDiscs, LongWallBecomesAChainAndGivesUpTheStatedArea) {
  const Box wall{{1.0, -0.5}, {3.0, 0.2}, deg_to_rad(30.0)};
  const Obstacle o{"wall", wall};
  const auto discs = covering_discs(o);
  ASSERT_EQ(discs.size(), 15u);  // ceil(3.0 / 0.2)
  const double expected_r = std::hypot(0.1, 0.1);
  for (const Circle& c : discs) EXPECT_NEAR(c.radius, expected_r, 1e-9);
  expect_covered(o, discs, 0.005);
  // Exact area given up against the grid estimate and against one bounding circle.
  const double exact = box_covering_excess_area(wall);
  const double estimate = covering_excess_area(o, discs, 0.002);
  EXPECT_NEAR(estimate, exact, 0.02 * exact + 2e-3);
  const double bounding = kPi * std::pow(bounding_circle(o).radius, 2) - shape_area(o);
  EXPECT_LT(exact, 0.1 * bounding);
  // 15 discs of r = 0.1414 m: 30 side caps + 2 end caps of 0.02 pi / 4 - 0.01 m^2 each,
  // 0.183 m^2 for a 0.6 m^2 wall (one bounding circle would give up 6.5 m^2).
  EXPECT_NEAR(exact, 32.0 * (0.02 * kPi / 4.0 - 0.01), 1e-12);
  RecordProperty("wall_excess_m2", std::to_string(exact));
}

TEST(CoveringDiscs, PolygonsAreCovered) {
  const std::vector<Obstacle> shapes{
      {"triangle", ConvexPolygon{{{0, 0}, {2, 0}, {0, 2}}}},
      {"sliver", ConvexPolygon{{{0, 0}, {3, 0.2}, {3, 0.5}, {0, 0.4}}}},
      {"hexagon", ConvexPolygon{{{1, 0}, {0.5, 0.87}, {-0.5, 0.87}, {-1, 0}, {-0.5, -0.87}, {0.5, -0.87}}}},
      {"square", Box{{0, 0}, {1, 1}, 0.3}},
  };
  for (const Obstacle& o : shapes) {
    const auto discs = covering_discs(o);
    ASSERT_FALSE(discs.empty()) << o.name;
    expect_covered(o, discs, 0.01);
    const double excess = covering_excess_area(o, discs, 0.005);
    EXPECT_GE(excess, 0.0);
    // Never worse than one covering circle of the shape, by more than the grid error.
    const double one_circle = kPi * std::pow(bounding_circle(o).radius, 2) - shape_area(o);
    EXPECT_LE(excess, one_circle + 0.05) << o.name;
  }
  EXPECT_GT(covering_discs(shapes[1]).size(), 3u);  // the sliver is a chain
}

TEST(CoveringDiscs, GapComparisonNamesAPassageTheCoverCloses) {
  // Two parallel walls 0.6 m apart: the covering discs narrow the gap by
  // 2 (r - W/2) = 2 (0.1414 - 0.1) = 0.083 m, not more.
  const Obstacle a{"a", Box{{0, 0.4}, {3.0, 0.2}, 0.0}};
  const Obstacle b{"b", Box{{0, -0.4}, {3.0, 0.2}, 0.0}};
  const GapComparison g = compare_gaps(a, b);
  EXPECT_NEAR(g.shape_gap, 0.6, 1e-12);
  EXPECT_NEAR(g.cover_gap, 0.6 - 2.0 * (std::hypot(0.1, 0.1) - 0.1), 1e-9);
  // Their bounding circles would overlap entirely: one circle each closes it.
  EXPECT_LT(norm(bounding_circle(a).center - bounding_circle(b).center) - bounding_circle(a).radius -
                bounding_circle(b).radius, 0.0);
  // Crossing boxes touch.
  const Obstacle c{"c", Box{{0, 0}, {2.0, 0.2}, kPi / 2}};
  EXPECT_LE(compare_gaps(a, c).shape_gap, 0.0);
}

const char* kWallScenario = R"(name: wall
seed: 1
simulation: {dt: 0.01, duration: 120}
world:
  target: [6.0, 0.0]
  arrival_radius: 0.05
  obstacles:
    - {name: wall, type: box, center: [3.0, 0.3], size: [0.2, 2.4], angle_deg: 0}
robot_defaults: {radius: 0.05, head_offset: 0.05, wheel_separation: 0.1}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
  - {name: r3, pose: setpoints, mirror: true}
leader:
  reference: {type: limit_cycle, speed: 0.2}
  tracking: {type: kanayama}
formation: {preset: SB12C_SB13SB23C, l12: 0.2, psi12_deg: 260, l13: 0.2, l23: 0.2}
)";

TEST(CoveringDiscs, LimitCycleGoesRoundAWallSeenAsAChain) {
  const auto& reg = experiments::strategies();
  const Scenario s = load_scenario_text(kWallScenario, "wall.yaml", reg);
  const experiments::RunResult run = experiments::simulate(s, reg);
  EXPECT_EQ(run.summary.status, RunStatus::reached) << run.summary.reason;
  EXPECT_GT(measured_clearance(run), 0.0);
  // The chain's cycles (about 0.1414 + 0.3 + 0.1 m) instead of one of 1.2 + 0.3 + 0.1 m.
  EXPECT_LT(run.simulator->setup_result().avoidance_radius.at(0), 0.7);
  for (const ConstraintMetrics& c : run.summary.constraints) {
    if (c.label.kind == ConstraintKind::distance) {
      EXPECT_LT(c.max_error.value(), 0.05);
    }
  }
  std::printf("wall: t = %.2f s, min clearance %.3f m, %s\n", run.summary.time_to_target.value_or(-1.0),
              measured_clearance(run), run.simulator->setup_result().message.c_str());
}

// A slice length far below the width (an aspect of 5e-324, within the
// option's range) asks for more slices than an int holds: the cover takes at
// most max_discs (the count was cast to int as infinity before: fuzz_step).
TEST(CoveringDiscs, TinyAspectTakesAtMostTheMostDiscs) {
  const Obstacle wall{"wall", Box{{0.0, 0.0}, {3.0, 0.2}, 0.0}};
  const auto discs = covering_discs(wall, CoveringRule{4.9406564584124654e-324, 65});
  ASSERT_GE(discs.size(), 1u);
  EXPECT_LE(discs.size(), 65u);
  for (const Circle& c : discs) EXPECT_TRUE(std::isfinite(c.radius) && c.radius > 0.0);
}

}  // namespace
}  // namespace lcform::planners
