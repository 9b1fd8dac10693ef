// Concave (simple) polygons: the exact signed distance against analytic
// values, its templated form against finite differences, the simplicity
// check, the convex decomposition (Hertel-Mehlhorn), FCL's distance on the
// decomposed polygon against the exact signed distance, and the covering
// discs that no longer bridge a notch.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>
#include <random>

#include "lcform/collision/collision_world.hpp"
#include "lcform/core/polygon.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/surface_distance.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/planners/covering_discs.hpp"

namespace lcform {
namespace {

// A U open upwards: 3 x 3 m with a 1 x 2 m notch, area 7 m^2, counter-clockwise.
const std::vector<Vec2> kU = {{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};

Obstacle u_obstacle() { return {"u", Polygon{kU}}; }

// A star with 24 spikes: strongly concave, 48 vertices (seeded radii).
std::vector<Vec2> star(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Vec2> v;
  for (int k = 0; k < 48; ++k) {
    const double angle = 2.0 * kPi * k / 48.0;
    const double r = (k % 2 == 0 ? 2.0 : 0.8) + 0.3 * static_cast<double>(rng() % 1000) / 1000.0;
    v.push_back({1.0 + r * std::cos(angle), -2.0 + r * std::sin(angle)});
  }
  return v;
}

TEST(ConcavePolygons, SignedDistanceAgainstAnalyticValues) {
  const Obstacle u = u_obstacle();
  EXPECT_DOUBLE_EQ(surface_distance(u, {1.5, 2.0}), 0.5);   // in the notch: both inner walls 0.5 away
  EXPECT_DOUBLE_EQ(surface_distance(u, {1.5, 1.2}), 0.2);   // in the notch above its floor
  EXPECT_DOUBLE_EQ(surface_distance(u, {0.5, 2.0}), -0.5);  // inside the left arm
  EXPECT_DOUBLE_EQ(surface_distance(u, {1.5, 0.8}), -0.2);  // inside the base, under the notch floor
  EXPECT_DOUBLE_EQ(surface_distance(u, {2.5, 3.5}), 0.5);   // above the right arm
  EXPECT_DOUBLE_EQ(surface_distance(u, {1.2, 3.4}), std::hypot(0.2, 0.4));  // off the corner (1, 3)
  EXPECT_DOUBLE_EQ(surface_distance(u, {-1.0, -1.0}), std::sqrt(2.0));      // off the corner (0, 0)
  EXPECT_DOUBLE_EQ(surface_distance(u, {4.0, 1.5}), 1.0);
  // Where a convex-only formula (the largest signed distance to a side's
  // line) is wrong: under the notch it would see the inner wall x = 1 face
  // outwards and call the point outside.
  const double inner_wall_line = 1.5 - 1.0;  // signed distance to the line x = 1, normal +x
  EXPECT_GT(inner_wall_line, 0.0);
  EXPECT_LT(surface_distance(u, {1.5, 0.8}), 0.0);
}

TEST(ConcavePolygons, TemplatedDistanceGradientMatchesFiniteDifferences) {
  using Jet = ceres::Jet<double, 2>;
  const Obstacle u = u_obstacle();
  // Points with a unique nearest feature: edges (notch floor, outside and
  // inside), a corner, an arm.
  for (const Vec2 p : {Vec2{1.5, 1.2}, Vec2{1.5, 0.8}, Vec2{1.2, 3.4}, Vec2{0.3, 2.0}, Vec2{3.6, -0.4}}) {
    SCOPED_TRACE(::testing::Message() << p.x << ", " << p.y);
    const Jet d = surface_distance_t(u, Jet(p.x, 0), Jet(p.y, 1));
    EXPECT_EQ(d.a, surface_distance(u, p));
    const double h = 1e-6;
    const double gx = (surface_distance(u, {p.x + h, p.y}) - surface_distance(u, {p.x - h, p.y})) / (2 * h);
    const double gy = (surface_distance(u, {p.x, p.y + h}) - surface_distance(u, {p.x, p.y - h})) / (2 * h);
    EXPECT_NEAR(d.v[0], gx, 1e-8);
    EXPECT_NEAR(d.v[1], gy, 1e-8);
    EXPECT_NEAR(std::hypot(d.v[0], d.v[1]), 1.0, 1e-12);  // a distance has a unit gradient
  }
  // Discs and boxes through the same template.
  const Obstacle box{"b", Box{{1.0, 1.0}, {2.0, 1.0}, 0.3}};
  const Jet d = surface_distance_t(box, Jet(3.0, 0), Jet(2.5, 1));
  EXPECT_NEAR(d.a, surface_distance(box, {3.0, 2.5}), 1e-15);
  EXPECT_NEAR(std::hypot(d.v[0], d.v[1]), 1.0, 1e-12);
}

TEST(ConcavePolygons, SimplicityCheckNamesTheEdges) {
  std::vector<Vec2> bow_tie = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  const std::string why = simple_polygon_problem(bow_tie);
  EXPECT_NE(why.find("intersects itself"), std::string::npos) << why;
  EXPECT_NE(why.find("edge 0 (vertices 0 to 1)"), std::string::npos) << why;
  EXPECT_NE(why.find("edge 2 (vertices 2 to 3)"), std::string::npos) << why;
  // A vertex touching another edge, and an edge folding back on the last one.
  std::vector<Vec2> touching = {{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}};
  EXPECT_NE(simple_polygon_problem(touching).find("intersects itself"), std::string::npos);
  std::vector<Vec2> folding = {{0, 0}, {2, 0}, {1, 0}, {1, 1}};
  EXPECT_NE(simple_polygon_problem(folding).find("folds back"), std::string::npos);
  std::vector<Vec2> repeated = {{0, 0}, {1, 0}, {1, 0}, {0, 1}};
  EXPECT_NE(simple_polygon_problem(repeated).find("coincide"), std::string::npos);
  // A clockwise U is accepted and turned counter-clockwise.
  std::vector<Vec2> clockwise(kU.rbegin(), kU.rend());
  EXPECT_EQ(simple_polygon_problem(clockwise), "");
  EXPECT_GT(twice_signed_area(clockwise), 0.0);
  EXPECT_DOUBLE_EQ(twice_signed_area(clockwise), 14.0);
}

void expect_decomposes(const std::vector<Vec2>& polygon, std::size_t most_pieces) {
  const auto pieces = convex_decomposition(polygon);
  EXPECT_LE(pieces.size(), most_pieces);
  double area2 = 0.0;
  for (const auto& p : pieces) {
    EXPECT_TRUE(is_convex(p));
    EXPECT_GT(twice_signed_area(p), 0.0);
    area2 += twice_signed_area(p);
  }
  EXPECT_NEAR(area2, twice_signed_area(polygon), 1e-12 * std::abs(twice_signed_area(polygon)));
  // Inside the polygon <=> inside exactly one piece (sampled off the edges).
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (const Vec2& v : polygon) {
    lo_x = std::min(lo_x, v.x), hi_x = std::max(hi_x, v.x), lo_y = std::min(lo_y, v.y), hi_y = std::max(hi_y, v.y);
  }
  int checked = 0;
  for (int i = 0; i <= 60; ++i) {
    for (int j = 0; j <= 60; ++j) {
      const Vec2 p{lo_x - 0.1 + (hi_x - lo_x + 0.2) * (i + 0.37) / 61.0, lo_y - 0.1 + (hi_y - lo_y + 0.2) * (j + 0.61) / 61.0};
      if (std::abs(surface_distance(Obstacle{"", Polygon{polygon}}, p)) < 1e-9) continue;
      int in_pieces = 0;
      for (const auto& piece : pieces) in_pieces += point_in_polygon(piece, p) ? 1 : 0;
      bool on_diagonal = false;
      for (const auto& piece : pieces) on_diagonal = on_diagonal || std::abs(surface_distance(Obstacle{"", Polygon{piece}}, p)) < 1e-9;
      if (on_diagonal) continue;
      EXPECT_EQ(in_pieces, point_in_polygon(polygon, p) ? 1 : 0) << p.x << ", " << p.y;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
}

TEST(ConcavePolygons, ConvexDecompositionIsExactAndConvex) {
  // The U has r = 2 reflex vertices: Hertel-Mehlhorn gives at most 2 r + 1 pieces (3 are the fewest).
  expect_decomposes(kU, 5);
  EXPECT_GE(convex_decomposition(kU).size(), 3u);
  // The star: 24 reflex vertices.
  expect_decomposes(star(7), 49);
  // A convex polygon is its own piece (collinear vertices dropped).
  const auto one = convex_decomposition({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {0, 1}});
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].size(), 4u);
}

// FCL on the decomposed polygon (one convex prism per piece) against the
// exact signed distance, outside (GJK, ~1e-9 m) and inside (exact).
TEST(ConcavePolygons, FclDistanceOnTheDecompositionMatchesTheExactDistance) {
  for (const std::vector<Vec2>& polygon : {kU, star(3)}) {
    World w;
    w.obstacles.push_back({"p", Polygon{polygon}});
    const collision::CollisionWorld world(w);
    std::mt19937_64 rng(11);
    auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
    double worst_outside = 0.0, worst_inside = 0.0;
    int inside = 0, outside = 0;
    for (int k = 0; k < 2000; ++k) {
      const Vec2 p{uniform(-1.5, 4.5), uniform(-4.5, 4.0)};
      const double radius = 0.05;
      const double exact = surface_distance(w.obstacles[0], p) - radius;
      const double fcl = world.obstacle_distance(0, p, radius);
      const collision::DistanceResult broad = world.disc_distance(p, radius);
      EXPECT_EQ(broad.obstacle, 0);
      EXPECT_EQ(broad.distance, fcl);
      EXPECT_EQ(world.disc_collides(p, radius), exact <= 0.0) << p.x << ", " << p.y << ": " << exact;
      if (exact + radius < 0.0) {
        worst_inside = std::max(worst_inside, std::abs(fcl - exact));
        ++inside;
      } else {
        worst_outside = std::max(worst_outside, std::abs(fcl - exact));
        ++outside;
      }
    }
    EXPECT_GT(inside, 100);
    EXPECT_GT(outside, 100);
    EXPECT_LT(worst_inside, 1e-12);
    EXPECT_LT(worst_outside, 1e-10);  // measured: 9e-16
  }
}

TEST(ConcavePolygons, SweptDiscDoesNotTunnelIntoTheNotchWall) {
  World w;
  w.obstacles.push_back(u_obstacle());
  const collision::CollisionWorld world(w);
  // Down the notch: clear. Across an arm: a hit, although both ends are free.
  EXPECT_FALSE(world.swept_disc_collides({1.5, 4.0}, {1.5, 1.3}, 0.2));
  EXPECT_TRUE(world.swept_disc_collides({1.5, 2.0}, {-1.0, 2.0}, 0.05));
}

TEST(ConcavePolygons, CoveringDiscsCoverTheShapeButNotTheNotch) {
  const Obstacle u = u_obstacle();
  const std::vector<Circle> discs = planners::covering_discs(u);
  auto covered = [&](Vec2 p) {
    for (const Circle& c : discs)
      if (norm(p - c.center) <= c.radius) return true;
    return false;
  };
  for (int i = 0; i <= 90; ++i) {
    for (int j = 0; j <= 90; ++j) {
      const Vec2 p{3.0 * i / 90.0, 3.0 * j / 90.0};
      if (surface_distance(u, p) <= 0.0) {
        EXPECT_TRUE(covered(p)) << p.x << ", " << p.y;
      }
    }
  }
  // The middle of the notch, 0.5 m from both walls and 1.2 m above its floor, stays free.
  EXPECT_FALSE(covered({1.5, 2.2}));
  EXPECT_FALSE(covered({1.5, 2.9}));
  // The bounding circle alone would give up the whole notch and more.
  EXPECT_LT(planners::covering_excess_area(u, discs, 0.01), 0.5 * (kPi * 4.5 - 7.0));
}

TEST(ConcavePolygons, ScenarioAcceptsAConcavePolygonGivenClockwise) {
  const std::string text = R"(name: concave
world:
  target: [6.0, 0.0]
  obstacles:
    - {type: polygon, points: [[2, -1], [2, 1], [3, 1], [3, 0.8], [2.2, 0.8], [2.2, -0.8], [3, -0.8], [3, -1]]}
robots:
  - {name: r1, pose: [0, 0, 0]}
leader:
  reference: {type: limit_cycle}
  tracking: {type: kanayama}
)";
  const Scenario sc = load_scenario_text(text, "concave.yaml", experiments::strategies());
  const auto& v = std::get<Polygon>(sc.world.obstacles[0].shape).vertices;
  EXPECT_EQ(v.size(), 8u);
  EXPECT_GT(twice_signed_area(v), 0.0);  // given clockwise, stored counter-clockwise
  const Scenario again = load_scenario_text(write_scenario_yaml(sc), "resolved.yaml", experiments::strategies());
  EXPECT_EQ(std::get<Polygon>(again.world.obstacles[0].shape).vertices.size(), 8u);
}

}  // namespace
}  // namespace lcform
