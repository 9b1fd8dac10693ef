// The FCL collision world against exact distances: discs against the
// analytic |p - c| - R - r, boxes and polygons against lcform's exact
// surface_distance, the broadphase against brute force, and the swept disc
// (capsule) that catches what two end positions miss.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <limits>
#include <random>

#include "lcform/collision/collision_world.hpp"

// Every allocation of this test program is counted (QueriesDoNotAllocate).
namespace {
std::size_t g_allocations = 0;
}  // namespace
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
// Not inlined: g++ 12 would see free() of what operator new returned and warn
// (-Wmismatched-new-delete) about the replacement pair itself.
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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

/// One obstacle of each shape: a disc, a turned box, a convex and a concave polygon.
World every_shape_world() {
  World w;
  w.obstacles.push_back({"disc", Circle{{0.0, 0.0}, 0.4}});
  w.obstacles.push_back({"box", Box{{2.0, 1.0}, {1.0, 0.3}, 0.7}});
  w.obstacles.push_back({"tri", ConvexPolygon{{{-2.0, 1.0}, {-1.0, 1.2}, {-1.6, 2.0}}}});
  w.obstacles.push_back({"ell", Polygon{{{0.5, -2.0}, {2.0, -2.0}, {2.0, -1.6}, {0.9, -1.6}, {0.9, -0.8}, {0.5, -0.8}}}});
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

// Obstacles that share a centre (duplicates, concentric discs) build a tree
// (FCL 0.7's mean split recursed on them until the stack overflowed) and
// answer as brute force does.
TEST(CollisionWorld, ObstaclesWithOneCentreBuildATree) {
  World w;
  for (int i = 0; i < 40; ++i) w.obstacles.push_back({"same" + std::to_string(i), Circle{{1.0, 2.0}, 0.3}});
  for (int i = 0; i < 5; ++i) w.obstacles.push_back({"ring" + std::to_string(i), Circle{{-1.0, 0.5}, 0.1 + 0.1 * i}});
  const CollisionWorld world(w);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    const Vec2 p{pos(rng), pos(rng)};
    EXPECT_NEAR(world.disc_distance(p, 0.05).distance, brute_force(w, p, 0.05).distance, 1e-12) << p.x << ", " << p.y;
  }
}

// The swept disc's closed form against a sampled sweep: where the sampled
// path clears every obstacle by a margin it is clear, where a sample
// overlaps one it is a hit (boxes, convex and concave polygons, discs).
TEST(CollisionWorld, SweptDiscAgreesWithASampledSweep) {
  const World w = every_shape_world();
  const CollisionWorld world(w);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), rad(0.01, 0.3);
  int hits = 0, clear = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 a{pos(rng), pos(rng)}, b{pos(rng), pos(rng)};
    const double r = rad(rng);
    double sampled = kInf;
    for (int i = 0; i <= 2000; ++i) {
      const double t = i / 2000.0;
      sampled = std::min(sampled, brute_force(w, a + t * (b - a), r).distance);
    }
    // The samples are at most |b - a| / 2000 apart: between them the path comes
    // at most half that closer than the nearer sample.
    const double slack = 0.5 * norm(b - a) / 2000.0 + 1e-9;
    if (sampled < 0.0) {
      EXPECT_TRUE(world.swept_disc_collides(a, b, r)) << a.x << "," << a.y << " -> " << b.x << "," << b.y << " r " << r;
      ++hits;
    } else if (sampled > slack) {
      EXPECT_FALSE(world.swept_disc_collides(a, b, r)) << a.x << "," << a.y << " -> " << b.x << "," << b.y << " r " << r;
      ++clear;
    }
  }
  EXPECT_GT(hits, 500);
  EXPECT_GT(clear, 200);
}

// The queries of the step allocate nothing, against every shape: FCL's
// libccd (which its GJK for a sphere against a convex prism and for a
// capsule would call) allocates at every call, so those pairs are lcform's
// closed forms (fuzz_step found the allocations inside the step).
TEST(CollisionWorld, QueriesDoNotAllocate) {
  const World w = every_shape_world();
  const CollisionWorld world(w);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  std::vector<Vec2> points(400);
  for (Vec2& p : points) p = {pos(rng), pos(rng)};
  double sum = 0.0;
  int hits = 0;
  const std::size_t before = g_allocations;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    sum += world.disc_distance(points[k], 0.1).distance;
    hits += world.disc_collides(points[k], 0.1) + world.swept_disc_collides(points[k], points[k + 1], 0.1);
    for (std::size_t o = 0; o < w.obstacles.size(); ++o) {
      sum += world.obstacle_distance(o, points[k], 0.1);
      hits += world.obstacle_swept_collides(o, points[k], points[k + 1], 0.1);
    }
  }
  EXPECT_EQ(g_allocations - before, 0u);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(hits, 0);
}

}  // namespace
}  // namespace lcform
