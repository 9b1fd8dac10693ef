// Tests of LimitCycleGenerator: going round one obstacle in the direction the
// rule asks, staying outside r_v, release, arrival, r_v and setup checks (docs/equations.md section 5).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lcform/planners/limit_cycle_generator.hpp"

namespace lcform::planners {
namespace {

constexpr double kDt = 0.01;    // [s]
constexpr double kSpeed = 0.2;  // [m/s]

World one_obstacle(Vec2 center, double radius, Vec2 target) {
  World w;
  w.obstacles.push_back({"o", Circle{center, radius}});
  w.target = target;
  return w;
}

struct Trace {
  std::vector<Reference> refs;  // refs[k] at t = k dt
  bool setup_ok = false;
};

Trace simulate(LimitCycleGenerator& gen, const World& world, Pose start, double formation_radius = 0.0,
               int max_steps = 20000) {
  PlanningProblem problem;
  problem.world = &world;
  problem.leader_start = start;
  problem.formation_radius = formation_radius;
  problem.dt = kDt;
  Trace out;
  out.setup_ok = gen.setup(problem).ok;
  if (!out.setup_ok) return out;
  for (int k = 0; k < max_steps; ++k) {
    const Reference r = gen.reference(k * kDt, start);
    out.refs.push_back(r);
    if (r.mode == ReferenceMode::arrived && k > 0 && out.refs[k - 1].mode == ReferenceMode::arrived) break;
    gen.advance(k * kDt, kDt);
  }
  return out;
}

LimitCycleGenerator::Options options_rv1() {
  LimitCycleGenerator::Options o;
  o.speed = kSpeed;
  o.r_v = 1.0;
  return o;
}

Vec2 pos(const Reference& r) {
  return {r.pose.x, r.pose.y};
}

bool finite(const Reference& r) {
  return std::isfinite(r.pose.x) && std::isfinite(r.pose.y) && std::isfinite(r.pose.theta) &&
         std::isfinite(r.v) && std::isfinite(r.omega);
}

int first_arrived(const Trace& trace) {
  for (std::size_t k = 0; k < trace.refs.size(); ++k)
    if (trace.refs[k].mode == ReferenceMode::arrived) return static_cast<int>(k);
  return -1;
}

// Index of the first step in to_target mode after a limit_cycle step (the release).
int release_index(const Trace& trace) {
  for (std::size_t k = 1; k < trace.refs.size(); ++k)
    if (trace.refs[k - 1].mode == ReferenceMode::avoiding &&
        trace.refs[k].mode != ReferenceMode::avoiding)
      return static_cast<int>(k);
  return -1;
}

// Length of the shortest path from a to b round the disc (q, r): tangent, arc, tangent.
double shortest_around(Vec2 a, Vec2 b, Vec2 q, double r) {
  const double da = norm(a - q);
  const double db = norm(b - q);
  const double ta = std::sqrt(da * da - r * r);
  const double tb = std::sqrt(db * db - r * r);
  const double angle = std::acos(dot(a - q, b - q) / (da * db));
  const double arc = angle - std::acos(r / da) - std::acos(r / db);
  return ta + tb + r * std::max(arc, 0.0);
}

// Shared checks of a pass round one obstacle at q with r_v = 1 in direction s.
void check_pass(const Trace& r, Vec2 q, Vec2 target, double s) {
  ASSERT_TRUE(r.setup_ok);
  ASSERT_GT(r.refs.size(), 10u);
  int limit_cycle_steps = 0;
  double min_distance = 1e9;
  for (const Reference& ref : r.refs) {
    ASSERT_TRUE(finite(ref));
    min_distance = std::min(min_distance, norm(pos(ref) - q));
    if (ref.mode == ReferenceMode::avoiding) {
      ++limit_cycle_steps;
      EXPECT_EQ(ref.obstacle, 0);
      // Clockwise (s = +1) keeps the obstacle on the right: heading x (Q - P) < 0.
      const Vec2 heading{std::cos(ref.pose.theta), std::sin(ref.pose.theta)};
      EXPECT_LT(s * cross(heading, q - pos(ref)), 0.0);
    }
  }
  EXPECT_GT(limit_cycle_steps, 100);
  // Starts outside: never inside r_v, up to the dip of the 2-degree release
  // (r_v (1 - cos 2 deg) = 0.6 mm).
  EXPECT_GT(min_distance, 1.0 - 1e-3);

  // Release near the tangent point from the target, with the field along the target direction.
  const int k_rel = release_index(r);
  ASSERT_GT(k_rel, 0);
  const Vec2 p_rel = pos(r.refs[k_rel]);
  const double d_g = norm(target - q);
  const double half = std::acos(1.0 / d_g);  // angle at Q between Q->G and Q->tangent point
  const double phi_g = std::atan2(target.y - q.y, target.x - q.x);
  const double phi_t = phi_g + s * half;  // clockwise passes over the left side, arrives at +half
  const Vec2 tangent_point = q + Vec2{std::cos(phi_t), std::sin(phi_t)};
  // On the cycle the field turns at 1/r_v and the target direction at about
  // 1/|G - T| (0.35 rad/m here), so a 2-degree window opens about
  // 0.035 / 0.65 = 0.054 m before T; the spiral from outside adds a little.
  EXPECT_LT(norm(p_rel - tangent_point), 0.08);
  // The field at the release point is within the 2-degree window of the target direction,
  const Vec2 field = unit_field_direction(p_rel, q, s, 1.0, Vec2{1.0, 0.0});
  EXPECT_LT(std::abs(misalignment_to_target(p_rel, target, field)), deg_to_rad(2.0));
  // so theta_r jumps by less than that plus one step's turn (v dt / r_v = 0.11 deg).
  EXPECT_LT(std::abs(wrap_angle(r.refs[k_rel].pose.theta - r.refs[k_rel - 1].pose.theta)), deg_to_rad(2.2));
  EXPECT_EQ(r.refs[k_rel].omega, 0.0);

  // Arrives exactly at the target, then holds still.
  const int k_arr = first_arrived(r);
  ASSERT_GT(k_arr, k_rel);
  EXPECT_EQ(r.refs[k_arr].pose.x, target.x);
  EXPECT_EQ(r.refs[k_arr].pose.y, target.y);
  EXPECT_EQ(r.refs.back().v, 0.0);
  EXPECT_EQ(r.refs.back().omega, 0.0);
  // Time: each step moves speed dt of path, up to the clamped last one.
  double path = 0.0;
  for (int k = 1; k <= k_arr; ++k) path += norm(pos(r.refs[k]) - pos(r.refs[k - 1]));
  EXPECT_NEAR(k_arr * kDt, path / kSpeed, kDt + 1e-9);
}

TEST(LimitCycleGenerator, ObstacleOnTheRightIsPassedClockwise) {
  const Vec2 q{3.0, -0.3};
  const Vec2 target{6.0, 0.0};
  LimitCycleGenerator gen(options_rv1());
  const Trace r = simulate(gen, one_obstacle(q, 0.3, target), Pose{0.0, 0.0, 0.0});
  check_pass(r, q, target, kClockwise);
  EXPECT_EQ(gen.direction(), kClockwise);
  // Path: at least the shortest way round the r_v disc, and not much more.
  const double shortest = shortest_around({0, 0}, target, q, 1.0);
  const double travelled = first_arrived(r) * kDt * kSpeed;
  EXPECT_GT(travelled, shortest);
  EXPECT_LT(travelled, 1.05 * shortest);
}

TEST(LimitCycleGenerator, MirrorImageIsPassedCounterClockwise) {
  const Vec2 q{3.0, 0.3};
  const Vec2 target{6.0, 0.0};
  LimitCycleGenerator gen(options_rv1());
  const Trace r = simulate(gen, one_obstacle(q, 0.3, target), Pose{0.0, 0.0, 0.0});
  check_pass(r, q, target, kCounterClockwise);
  // The mirror run is the mirror image, step by step.
  LimitCycleGenerator gen_cw(options_rv1());
  const Trace m = simulate(gen_cw, one_obstacle({3.0, -0.3}, 0.3, target), Pose{0.0, 0.0, 0.0});
  ASSERT_EQ(m.refs.size(), r.refs.size());
  for (std::size_t k = 0; k < r.refs.size(); ++k) {
    EXPECT_NEAR(r.refs[k].pose.x, m.refs[k].pose.x, 1e-9);
    EXPECT_NEAR(r.refs[k].pose.y, -m.refs[k].pose.y, 1e-9);
    EXPECT_NEAR(r.refs[k].omega, -m.refs[k].omega, 1e-9);
  }
}

TEST(LimitCycleGenerator, ObstacleOnTheLineUsesTheTieRuleClockwise) {
  LimitCycleGenerator gen(options_rv1());
  const Trace r = simulate(gen, one_obstacle({3.0, 0.0}, 0.3, {6.0, 0.0}), Pose{0.0, 0.0, 0.0});
  ASSERT_TRUE(r.setup_ok);
  EXPECT_EQ(gen.direction(), kClockwise);
  EXPECT_EQ(r.refs[0].mode, ReferenceMode::avoiding);
  EXPECT_GE(first_arrived(r), 0);
}

TEST(LimitCycleGenerator, VerticalStartTargetLineWorks) {
  // Heading +y with the obstacle at +x: on the right, clockwise.
  const Vec2 q{0.3, 3.0};
  const Vec2 target{0.0, 6.0};
  LimitCycleGenerator gen(options_rv1());
  const Trace r = simulate(gen, one_obstacle(q, 0.3, target), Pose{0.0, 0.0, kPi / 2});
  check_pass(r, q, target, kClockwise);
}

TEST(LimitCycleGenerator, StartInsideTheCycleIsReleasedAndArrives) {
  const Vec2 q{3.0, -0.3};
  const Vec2 target{6.0, 0.0};
  // Far side (must go round), abeam, and target side with the straight path
  // already leaving the circle (released at once, no lap round the obstacle).
  for (const Vec2 start : {Vec2{2.6, 0.0}, Vec2{3.0, 0.2}, Vec2{3.4, 0.1}}) {
    LimitCycleGenerator gen(options_rv1());
    const Trace r = simulate(gen, one_obstacle(q, 0.3, target), Pose{start.x, start.y, 0.0});
    ASSERT_TRUE(r.setup_ok);
    for (const Reference& ref : r.refs) ASSERT_TRUE(finite(ref));
    const bool leaves_at_once = start.x > q.x + 0.2;
    if (leaves_at_once) {
      EXPECT_EQ(r.refs[0].mode, ReferenceMode::to_target);
      EXPECT_EQ(first_arrived(r), static_cast<int>(std::ceil(norm(target - start) / (kSpeed * kDt))));
      continue;
    }
    EXPECT_EQ(r.refs[0].mode, ReferenceMode::avoiding) << start.x;
    EXPECT_GT(release_index(r), 0) << start.x;
    // Released on the target's side, and the way out never comes closer to Q than the start.
    EXPECT_GT(dot(pos(r.refs[release_index(r)]) - q, target - q), 0.0);
    for (const Reference& ref : r.refs) EXPECT_GE(norm(pos(ref) - q), norm(start - q) - 1e-12);
    const int k_arr = first_arrived(r);
    ASSERT_GT(k_arr, 0) << start.x;
    EXPECT_EQ(r.refs[k_arr].pose.x, target.x);
    // Released obstacles are not re-activated on the way out: one limit-cycle stretch only.
    int stretches = 0;
    for (std::size_t k = 0; k < r.refs.size(); ++k)
      if (r.refs[k].mode == ReferenceMode::avoiding &&
          (k == 0 || r.refs[k - 1].mode != ReferenceMode::avoiding))
        ++stretches;
    EXPECT_EQ(stretches, 1) << start.x;
  }
}

TEST(LimitCycleGenerator, StartAtTheObstacleCentreStaysFinite) {
  const Vec2 q{3.0, -0.3};
  LimitCycleGenerator gen(options_rv1());
  const Trace r = simulate(gen, one_obstacle(q, 0.3, {6.0, 0.0}), Pose{q.x, q.y, 0.0});
  ASSERT_TRUE(r.setup_ok);
  for (const Reference& ref : r.refs) ASSERT_TRUE(finite(ref));
  EXPECT_GE(first_arrived(r), 0);
}

TEST(LimitCycleGenerator, OmegaMatchesHeadingRateAwayFromSwitches) {
  LimitCycleGenerator gen(options_rv1());
  const Trace r = simulate(gen, one_obstacle({3.0, -0.3}, 0.3, {6.0, 0.0}), Pose{0.0, 0.0, 0.0});
  ASSERT_TRUE(r.setup_ok);
  double max_error = 0.0;
  double max_omega = 0.0;
  int compared = 0;
  for (std::size_t k = 1; k + 1 < r.refs.size(); ++k) {
    const Reference& a = r.refs[k - 1];
    const Reference& b = r.refs[k];
    const Reference& c = r.refs[k + 1];
    if (a.mode != b.mode || b.mode != c.mode || b.mode == ReferenceMode::arrived) continue;
    const double fd = wrap_angle(c.pose.theta - a.pose.theta) / (2 * kDt);
    max_error = std::max(max_error, std::abs(fd - b.omega));
    max_omega = std::max(max_omega, std::abs(b.omega));
    ++compared;
  }
  EXPECT_GT(compared, 1000);
  // Near the cycle |omega| = v / r_v = 0.2 rad/s (the spiral from outside stays at rho > r_v).
  EXPECT_LT(max_omega, kSpeed / 1.0);
  EXPECT_GT(max_omega, 0.9 * kSpeed / 1.0);
  EXPECT_LT(max_error, 1e-5);  // measured 7.6e-7 rad/s
}

TEST(LimitCycleGenerator, AutomaticRadiusCoversTheFormation) {
  LimitCycleGenerator::Options o;  // r_v = 0: automatic
  o.delta = 0.1;
  LimitCycleGenerator gen(o);
  const World w = one_obstacle({3.0, -0.3}, 0.3, {6.0, 0.0});
  PlanningProblem p;
  p.world = &w;
  p.formation_radius = 0.25;
  const SetupResult s = gen.setup(p);
  ASSERT_TRUE(s.ok) << s.message;
  ASSERT_EQ(s.avoidance_radius.size(), 1u);
  EXPECT_DOUBLE_EQ(s.avoidance_radius[0], 0.25 + 0.3 + 0.1);
  EXPECT_DOUBLE_EQ(gen.cycle_radius(0), 0.65);
  // An explicit r_v wins.
  LimitCycleGenerator explicit_gen(options_rv1());
  EXPECT_DOUBLE_EQ(explicit_gen.setup(p).avoidance_radius.at(0), 1.0);
}

TEST(LimitCycleGenerator, SetupFailsForATargetInsideACycleOrNoTarget) {
  LimitCycleGenerator gen(options_rv1());
  const World inside = one_obstacle({3.0, -0.3}, 0.3, {3.5, 0.3});  // 0.78 m from Q < r_v
  PlanningProblem p;
  p.world = &inside;
  SetupResult s = gen.setup(p);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("inside"), std::string::npos) << s.message;
  World no_target = inside;
  no_target.target.reset();
  p.world = &no_target;
  s = gen.setup(p);
  EXPECT_FALSE(s.ok);
  EXPECT_FALSE(s.message.empty());
}

TEST(LimitCycleGenerator, NoObstacleGoesStraightAndStopsExactlyAtTheTarget) {
  LimitCycleGenerator gen(options_rv1());
  World w;
  w.target = Vec2{1.0, 1.0};
  const Trace r = simulate(gen, w, Pose{0.0, 0.0, 1.0});
  ASSERT_TRUE(r.setup_ok);
  EXPECT_EQ(r.refs[0].mode, ReferenceMode::to_target);
  EXPECT_NEAR(r.refs[0].pose.theta, kPi / 4, 1e-15);
  const int k_arr = first_arrived(r);
  // sqrt(2) m at 0.002 m a step: 707.1 steps, the 708th clamped.
  EXPECT_EQ(k_arr, 708);
  EXPECT_EQ(r.refs[k_arr].pose.x, 1.0);
  EXPECT_EQ(r.refs[k_arr].pose.y, 1.0);
  EXPECT_EQ(r.refs[k_arr].v, 0.0);
}

TEST(LimitCycleGenerator, SensingRangeDelaysActivation) {
  LimitCycleGenerator::Options o = options_rv1();
  o.sensing_range = 1.5;  // [m] from the reference point to the obstacle's surface
  LimitCycleGenerator gen(o);
  const Vec2 q{4.0, -0.3};
  const Trace r = simulate(gen, one_obstacle(q, 0.3, {8.0, 0.0}), Pose{0.0, 0.0, 0.0});
  ASSERT_TRUE(r.setup_ok);
  EXPECT_EQ(r.refs[0].mode, ReferenceMode::to_target);
  int k_on = -1;
  for (std::size_t k = 0; k < r.refs.size(); ++k)
    if (r.refs[k].mode == ReferenceMode::avoiding) {
      k_on = static_cast<int>(k);
      break;
    }
  ASSERT_GT(k_on, 0);
  // Activated the first step the surface is within 1.5 m.
  const double surface = norm(pos(r.refs[k_on]) - q) - 0.3;
  EXPECT_LE(surface, 1.5);
  EXPECT_GT(surface, 1.5 - kSpeed * kDt - 1e-12);
  EXPECT_GE(first_arrived(r), 0);
}

TEST(LimitCycleGenerator, SwitchesToAStrictlyNearerDisturbingObstacle) {
  // A (below the line) is active from the start and is passed clockwise over
  // its top, where B's r_v circle overlaps A's: B becomes strictly nearer and
  // takes over, with its own direction (B lies left of P -> G: s = -1). In the
  // lens the two fields alternate (the zig-zag of docs/equations.md section 5), but
  // both push along +x there, so the reference slides through the gap.
  World w;
  w.obstacles.push_back({"A", Circle{{3.0, -0.3}, 0.3}});
  w.obstacles.push_back({"B", Circle{{3.0, 1.6}, 0.3}});
  w.target = Vec2{6.0, 0.0};
  LimitCycleGenerator gen(options_rv1());
  const Trace r = simulate(gen, w, Pose{0.0, 0.0, 0.0});
  ASSERT_TRUE(r.setup_ok);
  EXPECT_EQ(r.refs[0].obstacle, 0);
  int k_switch = -1;
  for (std::size_t k = 1; k < r.refs.size(); ++k) {
    ASSERT_TRUE(finite(r.refs[k]));
    if (k_switch < 0 && r.refs[k - 1].obstacle == 0 && r.refs[k].obstacle == 1)
      k_switch = static_cast<int>(k);
  }
  ASSERT_GT(k_switch, 0);
  const Vec2 p = pos(r.refs[k_switch]);
  EXPECT_LT(surface_distance(w.obstacles[1], p), surface_distance(w.obstacles[0], p));
  EXPECT_EQ(r.refs[k_switch].mode, ReferenceMode::avoiding);
  // B is passed counter-clockwise (on the reference's left): heading x (Q_B - P) > 0.
  const Vec2 heading{std::cos(r.refs[k_switch].pose.theta), std::sin(r.refs[k_switch].pose.theta)};
  EXPECT_GT(cross(heading, Vec2{3.0, 1.6} - p), 0.0);
  EXPECT_GE(first_arrived(r), 0);
}

}  // namespace
}  // namespace lcform::planners
