// The limit cycle for moving obstacles (limit_cycle with moving_obstacles:
// true; docs/equations.md section 15): in the obstacle's frame the reference
// runs the static cycle exactly; its velocity is the field's plus the
// obstacle's, its turn rate that of this velocity; with zero-velocity
// obstacles it is the paper's generator bit for bit (on the generator, and on
// the simulator: the trajectory hash of the unchanged paper's run); an
// obstacle that crosses the path keeps the reference outside its cycle where
// the paper's generator, planning on t = 0, runs into it.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lcform/core/moving_world.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/planners/limit_cycle_generator.hpp"

namespace lcform::planners {
namespace {

constexpr double kDt = 0.01;    // [s]
constexpr double kSpeed = 0.2;  // [m/s]
constexpr double kRv = 1.0;     // [m]

LimitCycleGenerator::Options options(bool moving) {
  LimitCycleGenerator::Options o;
  o.speed = kSpeed;
  o.r_v = kRv;
  o.moving_obstacles = moving;
  return o;
}

World world_with(const Obstacle& obstacle, Vec2 target) {
  World w;
  w.obstacles.push_back(obstacle);
  w.target = target;
  return w;
}

PlanningProblem problem_for(const World& world, std::size_t max_moving) {
  PlanningProblem p;
  p.world = &world;
  p.leader_start = Pose{0.0, 0.0, 0.0};
  p.dt = kDt;
  p.max_moving = max_moving;
  return p;
}

// One run of the generator as the simulator drives it: observe (where the
// obstacle is at t_k, as the closed form gives it), reference, advance.
struct Driven {
  std::vector<Reference> refs;
  std::vector<Vec2> obstacle;  // the obstacle's reference point at t_k
};

Driven drive(LimitCycleGenerator& gen, const World& world, int steps) {
  Driven run;
  const bool moves = world.obstacles[0].motion.has_value();
  EXPECT_TRUE(gen.setup(problem_for(world, moves ? 1 : 0)).ok);
  const Obstacle& o = world.obstacles[0];
  const Vec2 origin = obstacle_reference_point(o);
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    Vec2 at = origin;
    if (moves) {
      const MotionState s = motion_state(*o.motion, origin, t);
      at = s.position;
      const MovingObstacle seen{s.position, s.velocity, bounding_circle(o).radius, 0, -1, -1};
      gen.observe(t, std::span<const MovingObstacle>(&seen, 1));
    }
    run.refs.push_back(gen.reference(t, Pose{}));
    run.obstacle.push_back(at);
    if (run.refs.back().mode == ReferenceMode::arrived) break;
    gen.advance(t, kDt);
  }
  return run;
}

Obstacle disc(Vec2 centre, double radius, std::optional<ObstacleMotion> motion = std::nullopt) {
  return Obstacle{"o", Circle{centre, radius}, motion};
}

TEST(MovingLimitCycle, PureFunctionsReduceToThePapersAtZeroVelocity) {
  const FieldVec<double> f{0.6, -0.8};
  const FieldVec<double> zero{0.0, 0.0};
  const FieldVec<double> p = moving_cycle_velocity(f, kSpeed, zero);
  EXPECT_EQ(p.x, kSpeed * 0.6);
  EXPECT_EQ(p.y, kSpeed * -0.8);
  EXPECT_NEAR(moving_cycle_turn_rate(f, kSpeed, -1.0, zero), -kSpeed, 1e-15);
  const Vec2 g{6.0, 0.0};
  const Vec2 seen = target_in_obstacle_frame({1.0, 2.0}, g, {0.0, 0.0}, kSpeed);
  EXPECT_EQ(seen.x, g.x);
  EXPECT_EQ(seen.y, g.y);
  // An obstacle moving along +y: the target seen from its frame lies -w T away.
  const Vec2 moved = target_in_obstacle_frame({0.0, 0.0}, g, {0.0, 0.1}, kSpeed);
  EXPECT_NEAR(moved.x, 6.0, 1e-15);
  EXPECT_NEAR(moved.y, -0.1 * 30.0, 1e-12);
  // The turn rate against the heading rate of p' along the relative flow (w constant).
  const FieldVec<double> w{0.05, 0.12};
  Vec2 x{1.7, -0.4};
  const double s = kClockwise;
  auto heading = [&](Vec2 at) {
    const Vec2 u = unit_field_direction(at, {0, 0}, s, kRv, {1, 0});
    const FieldVec<double> v = moving_cycle_velocity(FieldVec<double>{u.x, u.y}, kSpeed, w);
    return std::atan2(v.y, v.x);
  };
  const double h = 1e-5;  // [s]
  const Vec2 before = rk4_unit_field_step(x, {0, 0}, s, kRv, -kSpeed * h, {1, 0});
  const Vec2 after = rk4_unit_field_step(x, {0, 0}, s, kRv, kSpeed * h, {1, 0});
  const double numeric = wrap_angle(heading(after) - heading(before)) / (2.0 * h);
  const Vec2 u = unit_field_direction(x, {0, 0}, s, kRv, {1, 0});
  const double kappa = limit_cycle_curvature(x.x, x.y, s, kRv);
  EXPECT_NEAR(moving_cycle_turn_rate(FieldVec<double>{u.x, u.y}, kSpeed, kappa, w), numeric, 1e-7);
}

TEST(MovingLimitCycle, ZeroVelocityObstacleIsThePapersGeneratorBitForBit) {
  // The paper's geometry; once as a static obstacle with the paper's
  // generator, once as a moving one (velocity 0) with moving_obstacles.
  const World still = world_with(disc({3.0, -0.3}, 0.3), {6.0, 0.0});
  const World zero = world_with(disc({3.0, -0.3}, 0.3, ConstantVelocityMotion{{0.0, 0.0}}), {6.0, 0.0});
  LimitCycleGenerator paper(options(false)), moving(options(true));
  const Driven a = drive(paper, still, 5000);
  const Driven b = drive(moving, zero, 5000);
  ASSERT_EQ(a.refs.size(), b.refs.size());
  ASSERT_EQ(a.refs.back().mode, ReferenceMode::arrived);
  int on_cycle = 0;
  for (std::size_t k = 0; k < a.refs.size(); ++k) {
    const Reference& p = a.refs[k];
    const Reference& q = b.refs[k];
    ASSERT_EQ(p.pose.x, q.pose.x) << k;
    ASSERT_EQ(p.pose.y, q.pose.y) << k;
    ASSERT_EQ(p.pose.theta, q.pose.theta) << k;
    ASSERT_EQ(p.v, q.v) << k;
    ASSERT_EQ(p.omega, q.omega) << k;
    ASSERT_EQ(p.mode, q.mode) << k;
    ASSERT_EQ(p.obstacle, q.obstacle) << k;
    on_cycle += p.mode == ReferenceMode::avoiding ? 1 : 0;
  }
  EXPECT_GT(on_cycle, 500);  // it did go round
}

TEST(MovingLimitCycle, InTheObstaclesFrameTheReferenceRunsTheStaticCycle) {
  // A disc crossing the start-target line at 0.1 m/s: from the step it is
  // activated, the relative reference x_k = P_k - Q(t_k) is the static
  // cycle's RK4 iteration x_{k+1} = step(x_k) about the origin (to
  // rounding), the reference's speed and heading are those of
  // speed f_hat + w, and its turn rate the analytic one of p'.
  const Vec2 w{0.0, 0.1};
  const World world = world_with(disc({3.0, -2.0}, 0.3, ConstantVelocityMotion{w}), {6.0, 0.0});
  LimitCycleGenerator gen(options(true));
  const Driven run = drive(gen, world, 8000);
  ASSERT_EQ(run.refs.back().mode, ReferenceMode::arrived);
  int checked = 0;
  Vec2 relative{};  // the static cycle's iteration, from the first active step
  bool following = false;
  for (std::size_t k = 0; k + 1 < run.refs.size(); ++k) {
    const Reference& r = run.refs[k];
    const Reference& next = run.refs[k + 1];
    if (r.mode != ReferenceMode::avoiding || next.mode == ReferenceMode::arrived) {
      following = false;
      continue;
    }
    const Vec2 x{r.pose.x - run.obstacle[k].x, r.pose.y - run.obstacle[k].y};
    if (!following) {
      relative = x;
      following = true;
    }
    ASSERT_NEAR(x.x, relative.x, 1e-9) << k;
    ASSERT_NEAR(x.y, relative.y, 1e-9) << k;
    const double s = gen.direction();
    const Vec2 u = unit_field_direction(x, {0.0, 0.0}, s, kRv, {1.0, 0.0});
    const Vec2 velocity = kSpeed * u + w;
    EXPECT_NEAR(r.v, norm(velocity), 1e-12) << k;
    EXPECT_NEAR(wrap_angle(r.pose.theta - std::atan2(velocity.y, velocity.x)), 0.0, 1e-12) << k;
    const double kappa = limit_cycle_curvature(x.x, x.y, s, kRv);
    const double omega = kSpeed * kSpeed * kappa * (kSpeed + dot(w, u)) / dot(velocity, velocity);
    EXPECT_NEAR(r.omega, omega, 1e-12) << k;
    relative = rk4_unit_field_step(relative, {0.0, 0.0}, s, kRv, kSpeed * kDt, {1.0, 0.0});
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

TEST(MovingLimitCycle, CrossingObstacleStaysOutsideItsCycleWhereThePapersRunsIntoIt) {
  // A disc of 0.3 m that crosses the line to the target at x = 3 m just when
  // the reference gets there (t = 15 s). The paper's generator, which sees it
  // where it is at t = 0 (3 m off the line), heads straight into it; the
  // moving limit cycle keeps the reference outside r_v of it all the way.
  const Vec2 w{0.0, 0.2};
  const World world = world_with(disc({3.0, -3.0}, 0.3, ConstantVelocityMotion{w}), {6.0, 0.0});
  auto closest = [&](bool moving) {
    LimitCycleGenerator gen(options(moving));
    const Driven run = drive(gen, world, 20000);
    EXPECT_EQ(run.refs.back().mode, ReferenceMode::arrived) << moving;
    double d = 1e300;
    for (std::size_t k = 0; k < run.refs.size(); ++k)
      d = std::min(d, norm(Vec2{run.refs[k].pose.x, run.refs[k].pose.y} - run.obstacle[k]));
    return d;
  };
  EXPECT_LT(closest(false), 0.3);        // through the disc (measured: 1e-13 m from its centre)
  EXPECT_GT(closest(true), 0.99 * kRv);  // outside the cycle, to the release angle (measured: 1.009 m)
}

TEST(MovingLimitCycle, OtherTeamsRobotsAreMovingDiscsOfOneGroup) {
  // Two robots of another team side by side, coming head on: the reference
  // goes round them in one direction (their discs share one group) and
  // keeps clear of both.
  World world;
  world.target = Vec2{6.0, 0.0};
  LimitCycleGenerator gen(options(true));
  ASSERT_TRUE(gen.setup(problem_for(world, 2)).ok);
  const Vec2 w{-0.2, 0.0};
  double closest = 1e300;
  double direction = 0.0;
  bool flipped = false;
  Reference r;
  for (int k = 0; k < 8000; ++k) {
    const double t = k * kDt;
    const MovingObstacle robots[] = {{Vec2{6.0, 0.1} + t * w, w, 0.05, -1, 3, 1},
                                     {Vec2{6.2, -0.1} + t * w, w, 0.05, -1, 4, 1}};
    gen.observe(t, robots);
    r = gen.reference(t, Pose{});
    for (const MovingObstacle& m : robots) closest = std::min(closest, norm(Vec2{r.pose.x, r.pose.y} - m.position));
    if (r.mode == ReferenceMode::avoiding) {
      EXPECT_EQ(r.obstacle, -1);  // a robot, not an obstacle of the world
      if (direction != 0.0 && gen.direction() != direction) flipped = true;
      direction = gen.direction();
    }
    if (r.mode == ReferenceMode::arrived) break;
    gen.advance(t, kDt);
  }
  EXPECT_EQ(r.mode, ReferenceMode::arrived);
  EXPECT_NE(direction, 0.0);
  EXPECT_FALSE(flipped);
  // Outside the cycle but for the robots' spacing: a switch to the nearer
  // robot's disc starts inside its cycle (as along the discs of one wall).
  EXPECT_GT(closest, kRv - 0.29);
}

// On the simulator: the paper's run with moving_obstacles on, and with its
// obstacle given a zero-velocity motion, is the unchanged paper's run, run in
// this test, bit for bit (that the unchanged run keeps the paper's hash is
// test_paper_scenario's PaperScenario.KeepsItsTrajectoryHash).
TEST(MovingLimitCycle, PapersRunWithMovingObstaclesOnIsTheUnchangedPapersRunBitForBit) {
  const std::string paper = std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml";
  auto run_paper = [&paper](const std::vector<std::string>& sets) {
    LoadOptions o;
    for (const auto& s : sets) o.overrides.push_back(parse_override(s));
    const Scenario sc = load_scenario_file(paper, experiments::strategies(), o);
    return experiments::simulate(sc, experiments::strategies());
  };
  const experiments::RunResult unchanged = run_paper({});
  ASSERT_EQ(unchanged.summary.status, RunStatus::reached);
  for (const std::vector<std::string>& sets :
       {std::vector<std::string>{"leader.reference.moving_obstacles=true"},
        std::vector<std::string>{"leader.reference.moving_obstacles=true",
                                 "world.obstacles[0].motion={type: constant_velocity, velocity: [0, 0]}"}}) {
    EXPECT_EQ(run_paper(sets).trajectory_hash, unchanged.trajectory_hash)
        << "with " << sets.back() << " the paper's run is no longer the unchanged one: the moving limit cycle at "
        << "zero velocity left the paper's code path (docs/equations.md 15.4)";
  }
}

}  // namespace
}  // namespace lcform::planners
