// The hand-written paper loop of the benchmarks (benchmarks/handwritten_paper_step.hpp)
// gives bit-identical poses to the framework's Simulator at every step of the
// paper run, and the framework's step allocates nothing after the first one.
#include <gtest/gtest.h>

#include <cstring>

#include "../benchmarks/alloc_counter.hpp"
#include "../benchmarks/handwritten_paper_step.hpp"
#include "lcform/collision/collision_world.hpp"
#include "lcform/collision/safety_monitor.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/experiments/strategies.hpp"

namespace {

lcform::Scenario paper() {
  return lcform::load_scenario_file(LCFORM_SOURCE_DIR "/experiments/scenarios/paper.yaml",
                                    lcform::experiments::strategies());
}

TEST(HandwrittenLoop, BitIdenticalToTheFrameworkOverThePaperRun) {
  const lcform::Scenario scenario = paper();
  lcform::Simulator sim(scenario, lcform::experiments::strategies());
  lcform::bench::HandwrittenPaperLoop hand(scenario);
  ASSERT_EQ(sim.status(), lcform::RunStatus::running);
  std::int64_t steps = 0;
  bool left_the_cycle = false, went_round = false;
  while (true) {
    sim.compute_commands();
    hand.compute_commands();
    for (int i = 0; i < 3; ++i) {
      const lcform::Twist& a = sim.frame().robots[static_cast<std::size_t>(i)].applied;
      ASSERT_EQ(std::memcmp(&a, &hand.applied[i], sizeof a), 0) << "robot " << i << " step " << steps;
    }
    if (sim.status() != lcform::RunStatus::running) break;
    sim.integrate();
    hand.integrate();
    ++steps;
    for (int i = 0; i < 3; ++i) {
      const lcform::Pose& p = sim.poses()[static_cast<std::size_t>(i)];
      ASSERT_EQ(std::memcmp(&p, &hand.pose[i], sizeof p), 0)
          << "robot " << i << " step " << steps << ": " << p.x << " " << p.y << " " << p.theta << " vs "
          << hand.pose[i].x << " " << hand.pose[i].y << " " << hand.pose[i].theta;
    }
    went_round = went_round || hand.reference.active;
    left_the_cycle = left_the_cycle || (went_round && hand.reference.released);
  }
  EXPECT_EQ(sim.status(), lcform::RunStatus::reached);
  EXPECT_GT(steps, 3000);
  EXPECT_TRUE(went_round);      // the run exercised the limit cycle ...
  EXPECT_TRUE(left_the_cycle);  // ... and its release
}

// Zero heap allocations per step after the first, with and without the safety monitor.
TEST(HandwrittenLoop, FrameworkStepAllocatesNothingAfterTheFirst) {
  const lcform::Scenario scenario = paper();
  for (const bool with_monitor : {false, true}) {
    lcform::Simulator sim(scenario, lcform::experiments::strategies());
    const lcform::collision::CollisionWorld world(scenario.world);
    lcform::collision::SafetyMonitor monitor(world, scenario);
    if (with_monitor) sim.set_safety_probe(&monitor);
    sim.step();
    const std::int64_t before = lcform::bench::allocation_count();
    std::int64_t steps = 0;
    while (sim.status() == lcform::RunStatus::running) {
      sim.step();
      ++steps;
    }
    EXPECT_EQ(lcform::bench::allocation_count() - before, 0) << "monitor " << with_monitor << ", " << steps << " steps";
    EXPECT_GT(steps, 3000);
  }
}

}  // namespace

// The limit-cycle generator's grid search for many discs (benchmarks: M up to
// 10000) picks exactly the disc that the plain scan picks, step for step.
#include <cstdint>
#include <limits>
#include <random>

#include "lcform/planners/limit_cycle_generator.hpp"

namespace {

void expect_grid_equals_scan(double sensing_range, unsigned seed) {
  using lcform::planners::LimitCycleGenerator;
  lcform::World world;
  world.target = lcform::Vec2{30.0, 0.0};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(1.5, 28.0), uy(-8.0, 8.0), ur(0.1, 0.5);
  while (world.obstacles.size() < 150) {
    const double x = ux(rng), y = uy(rng), r = ur(rng);
    if (std::hypot(x - 30.0, y) < 3.0 || std::hypot(x, y) < 1.5 + r) continue;
    lcform::Obstacle o;
    o.name = "o" + std::to_string(world.obstacles.size());
    if (world.obstacles.size() % 5 == 4)
      o.shape = lcform::Box{{x, y}, {4.0 * r, 0.5 * r}, 0.3 * x};  // covered by a chain of discs
    else
      o.shape = lcform::Circle{{x, y}, r};
    world.obstacles.push_back(o);
  }
  LimitCycleGenerator::Options grid_options;
  grid_options.sensing_range = sensing_range;
  LimitCycleGenerator::Options scan_options = grid_options;
  scan_options.grid_min_discs = std::numeric_limits<std::size_t>::max();
  LimitCycleGenerator grid(grid_options), scan(scan_options);
  lcform::PlanningProblem problem;
  problem.world = &world;
  problem.formation_radius = 0.3;
  problem.dt = 0.01;
  ASSERT_TRUE(grid.setup(problem).ok);
  ASSERT_TRUE(scan.setup(problem).ok);
  int avoided = 0;
  for (int step = 0; step < 40000; ++step) {
    const lcform::Reference a = grid.reference(0.0, {}), b = scan.reference(0.0, {});
    ASSERT_EQ(std::memcmp(&a.pose, &b.pose, sizeof a.pose), 0) << "step " << step;
    ASSERT_EQ(a.obstacle, b.obstacle) << "step " << step;
    avoided += a.obstacle >= 0 ? 1 : 0;
    if (a.mode == lcform::ReferenceMode::arrived) break;
    grid.advance(0.0, 0.01);
    scan.advance(0.0, 0.01);
  }
  EXPECT_GT(avoided, 100);  // the field made the reference go round obstacles
}

TEST(LimitCycleObstacleSearch, GridEqualsPlainScan) { expect_grid_equals_scan(0.0, 1); }
TEST(LimitCycleObstacleSearch, GridEqualsPlainScanWithSensingRange) { expect_grid_equals_scan(1.5, 2); }

}  // namespace

// The safety monitor's grid of robot centres (many robots) gives exactly the
// clearances, nearest robots and straight-line contacts of the all-pairs scan.
namespace {

TEST(SafetyMonitorRobotGrid, SameAsAllPairs) {
  const std::size_t n = 60;
  lcform::Scenario scenario;
  scenario.simulation.dt = 0.01;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ur(0.03, 0.08), up(0.0, 3.0), um(-0.06, 0.06);
  scenario.robots.resize(n);
  for (auto& r : scenario.robots) r.radius = ur(rng);
  const lcform::collision::CollisionWorld world(scenario.world);  // no obstacles
  lcform::collision::SafetyMonitor monitor(world, scenario);
  lcform::StepFrame frame;
  frame.robots.resize(n);
  std::vector<lcform::Vec2> previous(n);
  int contacts = 0, swept = 0;
  for (int step = 0; step < 200; ++step) {
    for (std::size_t i = 0; i < n; ++i) {
      auto& p = frame.robots[i].pose;
      previous[i] = {p.x, p.y};
      if (step == 0 || step % 50 == 0) p = {up(rng), up(rng), 0.0};
      else p = {p.x + um(rng), p.y + um(rng), 0.0};
    }
    frame.step = step;
    monitor.measure(frame);
    for (std::size_t i = 0; i < n; ++i) {
      double best = std::numeric_limits<double>::infinity();
      int nearest = -1;
      bool hit = false;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i) continue;
        const auto& a = frame.robots[i].pose;
        const auto& b = frame.robots[j].pose;
        const double reach = scenario.robots[i].radius + scenario.robots[j].radius;
        const double c = std::hypot(a.x - b.x, a.y - b.y) - reach;
        if (c < best) {
          best = c;
          nearest = static_cast<int>(j);
        }
        if (step > 0 && step % 50 != 0 && c > 0.0) {
          const lcform::Vec2 before = previous[i] - previous[j];
          const lcform::Vec2 d = lcform::Vec2{a.x - b.x, a.y - b.y} - before;
          const double len2 = lcform::dot(d, d);
          const double s = len2 > 0.0 ? std::clamp(-lcform::dot(before, d) / len2, 0.0, 1.0) : 0.0;
          hit = hit || lcform::norm(before + s * d) <= reach;
        }
      }
      const lcform::SafetySample& got = frame.robots[i].safety;
      ASSERT_EQ(got.robot_clearance, best) << "robot " << i << " step " << step;
      ASSERT_EQ(got.robot, nearest) << "robot " << i << " step " << step;
      if (step % 50 != 0) {
        ASSERT_EQ(got.in_collision, best <= 0.0 || hit) << "robot " << i << " step " << step;
      }
      contacts += best <= 0.0 ? 1 : 0;
      swept += (hit && best > 0.0) ? 1 : 0;
    }
  }
  EXPECT_GT(contacts, 0);
  EXPECT_GT(swept, 0);
}

}  // namespace
