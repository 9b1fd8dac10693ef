// The cluster limit cycle (beyond the paper; docs/cluster_limit_cycle.md):
// Welzl's minimum enclosing circle against brute force, the enclosing circle
// of circles, the merge rule on hand-made overlapping discs (one cycle that
// covers every member's avoidance circle, one direction), the refusals
// (target or start inside, the radius bound), a concave polygon as one
// cycle, and a U-trap run of the whole formation that reaches the target
// without collision where the paper's limit cycle collides.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/planners/cluster_cycles.hpp"
#include "lcform/planners/limit_cycle_generator.hpp"

namespace lcform::planners {
namespace {

bool encloses(const Circle& outer, const Circle& inner, double slack = 1e-12) {
  return norm(inner.center - outer.center) + inner.radius <= outer.radius + slack;
}

TEST(ClusterLimitCycle, WelzlMatchesBruteForce) {
  std::mt19937_64 rng(5);
  auto uniform = [&rng] { return -3.0 + 6.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vec2> p(2 + trial % 9);
    for (Vec2& q : p) q = {uniform(), uniform()};
    const Circle mec = minimum_enclosing_circle(p);
    // Brute force: the smallest circle on a pair (diameter) or a triple that holds every point.
    double best = 1e300;
    auto consider = [&](Circle c) {
      for (const Vec2& q : p)
        if (norm(q - c.center) > c.radius + 1e-9) return;
      best = std::min(best, c.radius);
    };
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        consider({0.5 * (p[i] + p[j]), 0.5 * norm(p[i] - p[j])});
        for (std::size_t k = j + 1; k < p.size(); ++k) {
          const Vec2 a = p[i], b = p[j], c = p[k];
          const double d = 2.0 * cross(b - a, c - a);
          if (std::abs(d) < 1e-12) continue;
          const Vec2 ab = b - a, ac = c - a;
          const Vec2 centre{a.x + (ac.y * dot(ab, ab) - ab.y * dot(ac, ac)) / d,
                            a.y + (ab.x * dot(ac, ac) - ac.x * dot(ab, ab)) / d};
          consider({centre, norm(a - centre)});
        }
      }
    EXPECT_NEAR(mec.radius, best, 1e-12) << "trial " << trial;
    for (const Vec2& q : p) EXPECT_LE(norm(q - mec.center), mec.radius + 1e-12);
  }
}

TEST(ClusterLimitCycle, EnclosingCircleOfCircles) {
  // Equal radii: the centres' circle grown by the radius (here the
  // circumcircle of an equilateral triangle of side 2: 2 / sqrt 3).
  const std::vector<Circle> equal = {{{0, 0}, 0.5}, {{2, 0}, 0.5}, {{1, std::sqrt(3.0)}, 0.5}};
  const Circle e = enclosing_circle(equal);
  EXPECT_NEAR(e.radius, 2.0 / std::sqrt(3.0) + 0.5, 1e-12);
  EXPECT_NEAR(e.center.x, 1.0, 1e-12);
  EXPECT_NEAR(e.center.y, 1.0 / std::sqrt(3.0), 1e-12);
  // Unequal radii: it still covers every member, and is at most
  // max rho - min rho above the two-circle lower bound when two members decide it.
  const std::vector<Circle> unequal = {{{0, 0}, 0.3}, {{3, 0}, 0.9}, {{1.5, 0.2}, 0.2}};
  const Circle u = enclosing_circle(unequal);
  for (const Circle& c : unequal) EXPECT_TRUE(encloses(u, c));
  const double lower = 0.5 * (3.0 + 0.3 + 0.9);  // the minimum enclosing circle of the first two
  EXPECT_GE(u.radius, lower - 1e-12);
  EXPECT_LE(u.radius, lower + (0.9 - 0.2));
}

std::vector<CycleCircle> disc(Vec2 c, double r, double r_v, int obstacle) { return {{c, r, r_v, obstacle}}; }

TEST(ClusterLimitCycle, OverlappingDiscsMergeIntoOneCycleCoveringEveryMember) {
  // A chain a - b - c (a and c do not overlap), and d far away.
  const std::vector<std::vector<CycleCircle>> per = {disc({3.0, -0.8}, 0.2, 0.6, 0), disc({3.5, 0.0}, 0.2, 0.6, 1),
                                                     disc({3.0, 0.8}, 0.2, 0.6, 2), disc({3.0, 4.0}, 0.2, 0.6, 3)};
  ASSERT_GE(norm(per[0][0].center - per[2][0].center), 1.2);  // a and c alone would not merge
  const std::vector<Vec2> centres = {per[0][0].center, per[1][0].center, per[2][0].center, per[3][0].center};
  const ClusterRule rule{{0.0, 0.0}, {7.0, 0.0}, 0.0};
  const std::vector<CycleGroup> groups = cluster_cycles(per, {false, false, false, false}, centres, rule);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].obstacles, (std::vector<int>{0, 1, 2}));
  ASSERT_TRUE(groups[0].merged);
  ASSERT_EQ(groups[0].cycles.size(), 1u);
  const CycleCircle& cycle = groups[0].cycles[0];
  for (int i = 0; i < 3; ++i) {
    const CycleCircle& m = per[static_cast<std::size_t>(i)][0];
    EXPECT_TRUE(encloses({cycle.center, cycle.r_v}, {m.center, m.r_v})) << i;       // the avoidance circle
    EXPECT_TRUE(encloses({cycle.center, cycle.radius}, {m.center, m.radius})) << i;  // the body
  }
  EXPECT_EQ(groups[0].centre.x, cycle.center.x);  // the direction rule's centre is C
  EXPECT_FALSE(groups[1].merged);
  EXPECT_EQ(groups[1].obstacles, (std::vector<int>{3}));
  EXPECT_EQ(groups[1].cycles.size(), 1u);
}

TEST(ClusterLimitCycle, MergesThatWouldHoldTheTargetOrStartOrGrowTooLargeAreRefused) {
  const std::vector<std::vector<CycleCircle>> per = {disc({3.0, -0.5}, 0.2, 0.6, 0), disc({3.0, 0.5}, 0.2, 0.6, 1)};
  const std::vector<Vec2> centres = {per[0][0].center, per[1][0].center};
  // The enclosing circle: centre (3, 0), radius 1.1.
  EXPECT_EQ(cluster_cycles(per, {false, false}, centres, {{0, 0}, {7, 0}, 0.0}).size(), 1u);
  EXPECT_EQ(cluster_cycles(per, {false, false}, centres, {{0, 0}, {3.0, 1.05}, 0.0}).size(), 2u);  // target inside
  EXPECT_EQ(cluster_cycles(per, {false, false}, centres, {{2.0, 0.0}, {7, 0}, 0.0}).size(), 2u);   // start inside
  EXPECT_EQ(cluster_cycles(per, {false, false}, centres, {{0, 0}, {7, 0}, 1.0}).size(), 2u);       // R > 1 m
  EXPECT_EQ(cluster_cycles(per, {false, false}, centres, {{0, 0}, {7, 0}, 1.2}).size(), 1u);
}

// The closure: a group that reaches into the merged cycle is taken in; if
// taking it in makes the cycle inadmissible, nothing merges.
TEST(ClusterLimitCycle, AClusterTakesInWhatReachesIntoItsCycleOrDoesNotForm) {
  // a and b overlap; their cycle (centre (3, 0), R = 1.1) reaches c, whose own
  // circle overlaps neither a's nor b's.
  const std::vector<std::vector<CycleCircle>> per = {disc({3.0, -0.5}, 0.2, 0.6, 0), disc({3.0, 0.5}, 0.2, 0.6, 1),
                                                     disc({4.6, 0.0}, 0.2, 0.6, 2)};
  ASSERT_GE(norm(per[2][0].center - per[0][0].center), 1.2);
  ASSERT_LT(norm(per[2][0].center - Vec2{3.0, 0.0}), 1.1 + 0.6);
  const std::vector<Vec2> centres = {per[0][0].center, per[1][0].center, per[2][0].center};
  const std::vector<CycleGroup> all = cluster_cycles(per, {false, false, false}, centres, {{0, 0}, {8, 0}, 0.0});
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].obstacles, (std::vector<int>{0, 1, 2}));
  for (const auto& m : per) EXPECT_TRUE(encloses({all[0].cycles[0].center, all[0].cycles[0].r_v}, {m[0].center, m[0].r_v}));
  // With the target where taking c in would cover it: no cluster at all (not a and b alone, which c would reach into).
  const Circle with_c = enclosing_circle({{per[0][0].center, 0.6}, {per[1][0].center, 0.6}, {per[2][0].center, 0.6}});
  const Vec2 target{with_c.center.x, with_c.center.y + with_c.radius - 0.05};
  ASSERT_GT(norm(target - Vec2{3.0, 0.0}), 1.1);  // outside a and b's own cycle
  for (const auto& m : per) ASSERT_GT(norm(target - m[0].center), m[0].r_v);  // and every member's
  EXPECT_EQ(cluster_cycles(per, {false, false, false}, centres, {{0, 0}, target, 0.0}).size(), 3u);
}

// A crowd of 3000 overlapping discs (a map of noise): the merge ends within its
// budget, and whatever it formed keeps the rule: no cluster above
// kMaxClusterDiscs, every cycle covers its members' circles and is admissible.
TEST(ClusterLimitCycle, ACrowdEndsWithinTheBoundsAndKeepsTheRule) {
  std::mt19937_64 rng(17);
  auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<std::vector<CycleCircle>> per;
  std::vector<Vec2> centres;
  for (int i = 0; i < 3000; ++i) {
    const Vec2 c{uniform(0.0, 20.0), uniform(0.0, 20.0)};
    per.push_back(disc(c, 0.03, 0.08, i));
    centres.push_back(c);
  }
  const ClusterRule rule{{-1.0, -1.0}, {21.0, 21.0}, 3.0};
  const std::vector<CycleGroup> groups = cluster_cycles(per, std::vector<bool>(3000, false), centres, rule);
  std::size_t members = 0, merged = 0;
  for (const CycleGroup& g : groups) {
    members += g.obstacles.size();
    if (!g.merged) continue;
    ++merged;
    EXPECT_LE(static_cast<int>(g.obstacles.size()), kMaxClusterDiscs);
    const CycleCircle& e = g.cycles[0];
    EXPECT_LE(e.r_v, rule.max_radius);
    EXPECT_GT(norm(rule.start - e.center), e.r_v);
    EXPECT_GE(norm(rule.target - e.center), e.r_v);
    for (int i : g.obstacles) EXPECT_TRUE(encloses({e.center, e.r_v}, {per[static_cast<std::size_t>(i)][0].center, 0.08}));
  }
  EXPECT_EQ(members, 3000u);  // every obstacle in exactly one group
  EXPECT_GT(merged, 10u);
}

World u_world(bool as_polygon) {
  World w;
  if (as_polygon) {
    w.obstacles.push_back({"u", Polygon{{{3.3, -0.75}, {4.5, -0.75}, {4.5, 0.85}, {3.3, 0.85}, {3.3, 0.65},
                                        {4.3, 0.65}, {4.3, -0.55}, {3.3, -0.55}}}});
  } else {
    w.obstacles.push_back({"u_base", Box{{4.4, 0.05}, {0.2, 1.6}, 0.0}});
    w.obstacles.push_back({"u_arm_low", Box{{3.8, -0.65}, {1.0, 0.2}, 0.0}});
    w.obstacles.push_back({"u_arm_high", Box{{3.8, 0.75}, {1.0, 0.2}, 0.0}});
  }
  w.target = Vec2{6.0, 0.0};
  return w;
}

struct GeneratorRun {
  std::vector<Reference> refs;
  std::vector<double> directions;
};

GeneratorRun run_generator(LimitCycleGenerator& gen, const World& w) {
  PlanningProblem problem;
  problem.world = &w;
  problem.leader_start = {0.0, 0.0, 0.0};
  problem.formation_radius = 0.3;
  problem.dt = 0.01;
  EXPECT_TRUE(gen.setup(problem).ok);
  GeneratorRun run;
  for (int k = 0; k < 10000; ++k) {
    run.refs.push_back(gen.reference(k * 0.01, problem.leader_start));
    run.directions.push_back(gen.direction());
    if (run.refs.back().mode == ReferenceMode::arrived) break;
    gen.advance(k * 0.01, 0.01);
  }
  return run;
}

// The U's three boxes (or the U as one concave polygon): one cycle, one
// direction, and the reference never inside it; the paper's generator
// switches between the walls.
TEST(ClusterLimitCycle, AUTrapIsOneCycleWithOneDirection) {
  for (const bool as_polygon : {false, true}) {
    SCOPED_TRACE(as_polygon ? "polygon" : "boxes");
    const World w = u_world(as_polygon);
    LimitCycleGenerator::Options o;
    o.cluster = true;
    LimitCycleGenerator gen(o);
    const GeneratorRun run = run_generator(gen, w);
    ASSERT_EQ(gen.discs().size(), 1u);
    const auto& cycle = gen.discs()[0];
    EXPECT_EQ(gen.groups()[0].size(), as_polygon ? 1u : 3u);
    // Covers every member's avoidance circle (covering discs of the walls, r_v = 0.3 + r + 0.1).
    LimitCycleGenerator paper_gen(LimitCycleGenerator::Options{});
    const GeneratorRun paper = run_generator(paper_gen, w);
    for (const auto& member : paper_gen.discs())
      EXPECT_TRUE(encloses({cycle.center, cycle.r_v}, {member.center, member.r_v}));
    std::set<double> directions;
    std::set<int> obstacles;
    double closest = 1e300;
    for (std::size_t k = 0; k < run.refs.size(); ++k) {
      const Reference& r = run.refs[k];
      closest = std::min(closest, norm(Vec2{r.pose.x, r.pose.y} - cycle.center));
      if (r.mode != ReferenceMode::avoiding) continue;
      directions.insert(run.directions[k]);
      obstacles.insert(r.obstacle);
    }
    EXPECT_EQ(run.refs.back().mode, ReferenceMode::arrived);
    EXPECT_EQ(directions.size(), 1u);
    EXPECT_EQ(obstacles, (std::set<int>{0}));
    EXPECT_GT(closest, cycle.r_v - 1e-3);  // the field attracts onto the cycle from outside
    if (!as_polygon) {
      // The paper's generator goes from wall to wall (and into the U).
      std::set<int> paper_obstacles;
      double paper_closest = 1e300;
      for (const Reference& r : paper.refs) {
        if (r.mode == ReferenceMode::avoiding) paper_obstacles.insert(r.obstacle);
        for (const Obstacle& ob : w.obstacles) paper_closest = std::min(paper_closest, surface_distance(ob, {r.pose.x, r.pose.y}));
      }
      EXPECT_GE(paper_obstacles.size(), 2u);
      EXPECT_LT(paper_closest, 0.3);  // its reference comes closer to a wall than the formation is wide
    }
  }
}

// The whole formation of the paper's scenario in a U-trap (the u_trap family
// at its defaults, centre 0.05 m off the line): the cluster variant reaches
// the target without collision; the paper's collides.
TEST(ClusterLimitCycle, UTrapRunOfTheFormationReachesTheTargetWithoutCollision) {
  const auto& registry = experiments::strategies();
  auto run = [&](const std::string& reference) {
    LoadOptions options;
    options.overrides = {
        parse_override("world.obstacles=[{name: u_base, type: box, center: [4.4, 0.05], size: [0.2, 1.6]}, "
                       "{name: u_arm_low, type: box, center: [3.8, -0.65], size: [1.0, 0.2]}, "
                       "{name: u_arm_high, type: box, center: [3.8, 0.75], size: [1.0, 0.2]}]"),
        parse_override("simulation.duration=90"), parse_override("leader.reference=" + reference)};
    const Scenario sc =
        load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml", registry, options);
    return experiments::simulate(sc, registry).summary;
  };
  const RunSummary cluster = run("{type: limit_cycle, r_v: 0, cluster: true}");
  EXPECT_EQ(cluster.status, RunStatus::reached);
  EXPECT_EQ(cluster.safety.collision_steps, 0);
  EXPECT_GT(cluster.safety.min_obstacle_clearance, 0.1);  // delta = 0.1 m, less the tracking error
  const RunSummary paper = run("{type: limit_cycle, r_v: 0}");
  EXPECT_EQ(paper.status, RunStatus::collision);
  EXPECT_GT(paper.safety.collision_steps, 0);
}

}  // namespace
}  // namespace lcform::planners
