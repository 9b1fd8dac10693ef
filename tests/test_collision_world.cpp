// The FCL collision world against exact distances: discs against the
// analytic |p - c| - R - r, boxes and polygons against lcform's exact
// surface_distance, the broadphase against brute force, and the swept disc
// (capsule) that catches what two end positions miss.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "lcform/collision/collision_world.hpp"

namespace lcform {
namespace {

using collision::CollisionWorld;
using collision::DistanceResult;

constexpr double kInf = std::numeric_limits<double>::infinity();

World disc_world(std::mt19937& rng, int count) {
  std::uniform_real_distribution<double> pos(-5.0, 5.0), rad(0.1, 0.8);
  World w;
  for (int i = 0; i < count; ++i)
    w.obstacles.push_back({"d" + std::to_string(i), Circle{{pos(rng), pos(rng)}, rad(rng)}});
  return w;
}

/// The exact answer: the nearest obstacle by lcform's own signed distances.
DistanceResult brute_force(const World& w, Vec2 p, double radius) {
  DistanceResult best{kInf, -1};
  for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
    const double d = surface_distance(w.obstacles[i], p) - radius;
    if (d < best.distance) best = {d, static_cast<int>(i)};
  }
  return best;
}

TEST(CollisionWorld, DiscWorldDistancesAreAnalytic) {
  std::mt19937 rng(7);
  const World w = disc_world(rng, 40);
  const CollisionWorld world(w);
  ASSERT_EQ(world.num_obstacles(), 40u);
  std::uniform_real_distribution<double> pos(-6.0, 6.0), rad(0.02, 0.3);
  double worst = 0.0;
  int penetrating = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2 p{pos(rng), pos(rng)};
    const double r = rad(rng);
    DistanceResult exact{kInf, -1};
    for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
      const Circle& c = std::get<Circle>(w.obstacles[i].shape);
      const double d = norm(p - c.center) - c.radius - r;  // the analytic disc-disc distance
      if (d < exact.distance) exact = {d, static_cast<int>(i)};
    }
    const DistanceResult got = world.disc_distance(p, r);
    EXPECT_EQ(got.obstacle, exact.obstacle) << "at " << p.x << ", " << p.y;
    worst = std::max(worst, std::abs(got.distance - exact.distance));
    if (exact.distance < 0.0) ++penetrating;
    EXPECT_EQ(world.disc_collides(p, r), exact.distance <= 0.0);
  }
  std::printf("disc world: max |FCL - analytic| = %.3g m over 4000 queries (%d penetrating)\n", worst, penetrating);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(penetrating, 100);  // the signed (negative) branch is exercised too
}

TEST(CollisionWorld, BoxDistancesMatchTheExactSignedDistance) {
  World w;
  w.obstacles.push_back({"b1", Box{{1.0, 2.0}, {2.0, 0.5}, 0.0}});
  w.obstacles.push_back({"b2", Box{{-2.0, -1.0}, {0.3, 1.5}, 0.7}});
  w.obstacles.push_back({"b3", Box{{2.5, -2.0}, {1.0, 1.0}, -2.2}});
  const CollisionWorld world(w);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-4.0, 4.0);
  double worst = 0.0;
  int inside = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2 p{pos(rng), pos(rng)};
    const double r = 0.05;
    const DistanceResult exact = brute_force(w, p, r);
    const DistanceResult got = world.disc_distance(p, r);
    EXPECT_EQ(got.obstacle, exact.obstacle);
    worst = std::max(worst, std::abs(got.distance - exact.distance));
    if (exact.distance + r < 0.0) ++inside;  // centre inside a box
  }
  std::printf("boxes: max |FCL - exact| = %.3g m (%d centres inside a box)\n", worst, inside);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(inside, 20);
}

TEST(CollisionWorld, PolygonDistancesMatchTheExactSignedDistance) {
  World w;
  w.obstacles.push_back({"tri", ConvexPolygon{{{0.0, 0.0}, {2.0, 0.2}, {0.8, 1.5}}}});
  w.obstacles.push_back({"hex", ConvexPolygon{{{-3.0, -1.0}, {-2.0, -1.6}, {-1.0, -1.0}, {-1.0, 0.0}, {-2.0, 0.6}, {-3.0, 0.0}}}});
  const CollisionWorld world(w);
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> pos(-4.0, 3.0);
  double worst_outside = 0.0, worst_inside = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const Vec2 p{pos(rng), pos(rng)};
    const double r = 0.05;
    const DistanceResult exact = brute_force(w, p, r);
    const DistanceResult got = world.disc_distance(p, r);
    const double error = std::abs(got.distance - exact.distance);
    if (exact.distance > 0.0) {
      EXPECT_EQ(got.obstacle, exact.obstacle);
      worst_outside = std::max(worst_outside, error);
    } else {
      worst_inside = std::max(worst_inside, error);
    }
    EXPECT_EQ(got.distance <= 0.0, exact.distance <= 0.0) << p.x << ", " << p.y << ": " << exact.distance;
  }
  std::printf("polygons (GJK; half-spaces inside): max |FCL - exact| = %.3g m separated, %.3g m in contact\n",
              worst_outside, worst_inside);
  EXPECT_LT(worst_outside, 1e-12);
  EXPECT_LT(worst_inside, 1e-12);
}

TEST(CollisionWorld, BroadphaseAgreesWithBruteForce) {
  std::mt19937 rng(17);
  World w = disc_world(rng, 30);
  w.obstacles.push_back({"box", Box{{0.0, 0.0}, {1.0, 3.0}, 0.3}});
  w.obstacles.push_back({"poly", ConvexPolygon{{{3.0, 3.0}, {4.0, 3.2}, {3.5, 4.0}}}});
  const CollisionWorld world(w);
  std::uniform_real_distribution<double> pos(-6.0, 6.0);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p{pos(rng), pos(rng)};
    DistanceResult brute{kInf, -1};
    for (std::size_t i = 0; i < world.num_obstacles(); ++i) {
      const double d = world.obstacle_distance(i, p, 0.1);
      if (d < brute.distance) brute = {d, static_cast<int>(i)};
    }
    const DistanceResult got = world.disc_distance(p, 0.1);
    EXPECT_EQ(got.distance, brute.distance);  // the tree prunes nothing it should visit
    EXPECT_EQ(got.obstacle, brute.obstacle);
  }
}

TEST(CollisionWorld, OverlappingObstaclesGiveTheDeepestPenetration) {
  World w;
  w.obstacles.push_back({"big", Circle{{0.0, 0.0}, 1.0}});
  w.obstacles.push_back({"small", Circle{{0.5, 0.0}, 0.2}});
  const CollisionWorld world(w);
  const DistanceResult got = world.disc_distance({0.5, 0.0}, 0.1);
  EXPECT_NEAR(got.distance, -0.6, 1e-12);  // inside the big disc by 0.5, plus the robot's 0.1
  EXPECT_EQ(got.obstacle, 0);
}

TEST(CollisionWorld, EmptyWorldIsClearEverywhere) {
  const CollisionWorld world(World{});
  const DistanceResult got = world.disc_distance({1.0, 2.0}, 0.5);
  EXPECT_EQ(got.obstacle, -1);
  EXPECT_TRUE(std::isinf(got.distance));
  EXPECT_FALSE(world.disc_collides({1.0, 2.0}, 0.5));
  EXPECT_FALSE(world.swept_disc_collides({-10.0, 0.0}, {10.0, 0.0}, 0.5));
}

TEST(CollisionWorld, SweptDiscCatchesAThinWallBetweenTwoClearPositions) {
  World w;
  w.obstacles.push_back({"wall", Box{{1.25, 0.0}, {0.02, 2.0}, 0.0}});
  const CollisionWorld world(w);
  const Vec2 before{1.0, 0.0}, after{1.5, 0.0};
  ASSERT_FALSE(world.disc_collides(before, 0.05));
  ASSERT_FALSE(world.disc_collides(after, 0.05));
  EXPECT_TRUE(world.swept_disc_collides(before, after, 0.05));
  EXPECT_TRUE(world.swept_disc_collides(after, before, 0.05));
  // Passing the wall's end: clear by 1 cm, and touching once the disc is 2 cm wider.
  EXPECT_FALSE(world.swept_disc_collides({1.0, 1.06}, {1.5, 1.06}, 0.05));
  EXPECT_TRUE(world.swept_disc_collides({1.0, 1.06}, {1.5, 1.06}, 0.07));
  // Stopping 1 mm short of the wall.
  EXPECT_FALSE(world.swept_disc_collides({0.5, 0.0}, {1.189, 0.0}, 0.05));
  EXPECT_TRUE(world.swept_disc_collides({0.5, 0.0}, {1.191, 0.0}, 0.05));
}

TEST(CollisionWorld, SweptDiscAgainstDiscsAndPolygonsAtAnAngle) {
  World w;
  w.obstacles.push_back({"disc", Circle{{0.0, 0.0}, 0.1}});
  w.obstacles.push_back({"tri", ConvexPolygon{{{3.0, 0.0}, {3.1, 0.0}, {3.05, 0.1}}}});
  const CollisionWorld world(w);
  // Diagonal pass of the disc at a known offset: centre line at distance 0.2 from its centre.
  const Vec2 u{std::sqrt(0.5), std::sqrt(0.5)}, n{-u.y, u.x};
  const Vec2 a = Vec2{0.0, 0.0} + 0.2 * n + (-2.0) * u, b = Vec2{0.0, 0.0} + 0.2 * n + 2.0 * u;
  EXPECT_FALSE(world.swept_disc_collides(a, b, 0.099));
  EXPECT_TRUE(world.swept_disc_collides(a, b, 0.101));
  EXPECT_TRUE(world.swept_disc_collides({2.5, 0.05}, {3.5, 0.05}, 0.01));
  EXPECT_FALSE(world.swept_disc_collides({2.5, 0.2}, {3.5, 0.2}, 0.05));
}

}  // namespace
}  // namespace lcform
