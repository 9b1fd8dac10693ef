// Divergence ends the run (issue 9; core/include/lcform/core/divergence.hpp):
// a state or command out of the physical envelope makes the run `invalid`
// with "diverged: robot ... at (x, y) ...", at the first such frame; the
// safety monitor's neighbour search stays bounded whatever the state.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_helpers.hpp"
#include "lcform/collision/collision_world.hpp"
#include "lcform/collision/safety_monitor.hpp"
#include "lcform/core/divergence.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

const std::string kChain = std::string(LCFORM_SOURCE_DIR) + "/tests/scenarios/diverging_chain_61.yaml";

TEST(Divergence, TheSixtyOneRobotChainEndsInvalidAtOnceSayingWhereItDiverged) {
  const Scenario sc = load_scenario_file(kChain, experiments::strategies());
  ASSERT_EQ(sc.robots.size(), 61u);
  const experiments::RunResult run = experiments::simulate(sc, experiments::strategies());
  const RunSummary& s = run.summary;
  EXPECT_EQ(s.status, RunStatus::invalid);
  EXPECT_EQ(s.reason.rfind("diverged: robot '", 0), 0u) << s.reason;
  EXPECT_NE(s.reason.find("at (x, y) = ("), std::string::npos) << s.reason;
  EXPECT_NE(s.reason.find("beyond the envelope's 1e+03 m/s"), std::string::npos) << s.reason;
  // At the first frame out of the envelope: nothing recorded beyond 1e3 m/s
  // before it, and the run is over within its first second.
  const Divergence& d = run.simulator->divergence();
  ASSERT_GE(d.robot, 1);
  EXPECT_LE(s.end_time, 1.0);
  EXPECT_NE(s.reason.find("'" + sc.robots[static_cast<std::size_t>(d.robot)].name + "'"), std::string::npos);
  std::size_t rows = 0;
  for (const RobotRow& row : run.recorder->robots()) {
    ++rows;
    if (row.t < s.end_time) {
      EXPECT_LE(std::abs(row.frame.applied.v), kDivergenceSpeed) << row.t;
      EXPECT_LE(std::max(std::abs(row.frame.wheels.left), std::abs(row.frame.wheels.right)), kDivergenceSpeed) << row.t;
    }
  }
  EXPECT_EQ(rows % 61, 0u);
  // No metric after the settling time: absent, not 0.
  EXPECT_FALSE(s.tracking.rms_position_error);
  for (const ConstraintMetrics& c : s.constraints) EXPECT_FALSE(c.rms_error);
}

TEST(Divergence, TheChainThroughTheProgramWritesTheReasonAndExitsWithThree) {
  using namespace lcform::test;
  const fs::path box = sandbox("divergence");
  const CommandResult r = run_lcform("run '" + kChain + "' --out run --no-plots", box);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("invalid (diverged: robot '"), std::string::npos) << r.out;
  const nlohmann::json s = nlohmann::json::parse(read_text(box / "run" / "summary.json"));
  EXPECT_EQ(s["outcome"]["status"], "invalid");
  EXPECT_EQ(s["outcome"]["reason"].get<std::string>().rfind("diverged: ", 0), 0u);
  EXPECT_TRUE(s["tracking"]["rms_position_error"].is_null());
  EXPECT_EQ(read_text(box / "run" / "trajectory.csv").find("e+301"), std::string::npos);
}

/// One robot frame with the given pose and command.
RobotFrame frame_at(double x, double y, double v, double omega, double half_separation = 0.05) {
  RobotFrame f;
  f.pose = {x, y, 0.0};
  f.command = f.applied = f.limited = {v, omega};
  f.wheels = {v - omega * half_separation, v + omega * half_separation};
  return f;
}

TEST(Divergence, TheEnvelopeNamesTheFirstRobotOutAndWhy) {
  DivergenceEnvelope env;
  env.center = {0.0, 0.0};
  env.max_distance = 1e4;
  std::vector<RobotFrame> robots = {frame_at(0, 0, 0.2, 0), frame_at(1, 0, 0.2, 0)};
  EXPECT_EQ(first_divergence(robots, env, 0.0).robot, -1);
  robots[1] = frame_at(1, 0, 1001.0, 0);
  Divergence d = first_divergence(robots, env, 2.5);
  EXPECT_EQ(d.robot, 1);
  EXPECT_EQ(d.kind, DivergenceKind::speed);
  EXPECT_DOUBLE_EQ(d.value, 1001.0);
  EXPECT_DOUBLE_EQ(d.t, 2.5);
  robots[1] = frame_at(1, 0, 0.0, 30000.0);  // spinning: wheels at 1500 m/s
  d = first_divergence(robots, env, 0.0);
  EXPECT_EQ(d.kind, DivergenceKind::wheel_speed);
  EXPECT_DOUBLE_EQ(d.value, 1500.0);
  robots[1] = frame_at(2e4, 0, 0.2, 0);
  d = first_divergence(robots, env, 0.0);
  EXPECT_EQ(d.kind, DivergenceKind::position);
  EXPECT_DOUBLE_EQ(d.value, 2e4);
  robots[0] = frame_at(std::numeric_limits<double>::quiet_NaN(), 0, 0, 0);
  d = first_divergence(robots, env, 0.0);
  EXPECT_EQ(d.robot, 0);
  EXPECT_EQ(d.kind, DivergenceKind::non_finite_pose);
  robots[0] = frame_at(0, 0, std::numeric_limits<double>::infinity(), 0);
  EXPECT_EQ(first_divergence(robots, env, 0.0).kind, DivergenceKind::non_finite_command);
  // Exactly at the limits is inside.
  robots = {frame_at(1e4, 0, 1000.0, 0)};
  EXPECT_EQ(first_divergence(robots, env, 0.0).robot, -1);
}

TEST(Divergence, TheEnvelopeGrowsWithTheWorldAndTheDuration) {
  const Scenario sc = load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml",
                                         experiments::strategies());
  const WorldExtent e = world_extent(sc);
  // The leader's footprint at the origin, the followers behind, the target at (6, 0), the obstacle at (3, -0.3).
  EXPECT_LE(e.lo.x, -0.05);
  EXPECT_DOUBLE_EQ(e.hi.x, 6.0);
  EXPECT_LE(e.lo.y, -0.6);
  const DivergenceEnvelope env = divergence_envelope(sc);
  EXPECT_DOUBLE_EQ(env.max_distance, 1e3 * (0.5 * e.diagonal() + 1.0 + 1.0 * sc.simulation.duration));
  EXPECT_DOUBLE_EQ(env.speed_limit, 1e3);
}

TEST(Divergence, TheMonitorsNeighbourSearchIsBoundedWhateverTheState) {
  // 64 robots (the monitor's grid), then one thrown 1.5e12 m away: the ring
  // search would walk (extent / cell)^2 cells; it must give the exact
  // nearest neighbours, as a plain scan does, and come back.
  std::ostringstream y;
  y << "name: spread\nsimulation: {dt: 0.01, duration: 10, settling_time: 1}\nworld: {target: null}\n"
       "leader:\n  reference: {type: line, speed: 0.2}\n  tracking: {type: kanayama}\nrobots:\n";
  for (int i = 0; i < 64; ++i) y << "  - {name: r" << i << ", pose: [" << 0.3 * (i % 8) << ", " << 0.3 * (i / 8) << ", 0]}\n";
  std::string text = y.str() + "formation:\n  followers:\n";
  for (int i = 1; i < 64; ++i)
    text += "    - {robot: r" + std::to_string(i) + ", leaders: [r0], law: {type: separation_bearing, l: " +
            std::to_string(0.3 * std::hypot(i % 8, i / 8)) + ", psi_deg: 180}}\n";
  Scenario sc;
  try {
    sc = load_scenario_text(text, "spread.yaml", experiments::strategies());
  } catch (const ScenarioError& e) {
    FAIL() << e.what();
  }
  const collision::CollisionWorld world(sc.world);
  collision::SafetyMonitor monitor(world, sc);
  StepFrame frame;
  frame.robots.resize(sc.robots.size());
  for (std::size_t i = 0; i < sc.robots.size(); ++i) frame.robots[i] = frame_at(sc.robots[i].initial_pose.x, sc.robots[i].initial_pose.y, 0.2, 0.0);
  frame.step = 0;
  monitor.measure(frame);
  frame.step = 1;
  frame.robots[63].pose.x = 1.5e12;
  frame.robots[62].pose.y = -4e11;
  monitor.measure(frame);
  for (std::size_t i = 0; i < frame.robots.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < frame.robots.size(); ++j) {
      if (j == i) continue;
      const double c = std::hypot(frame.robots[i].pose.x - frame.robots[j].pose.x,
                                  frame.robots[i].pose.y - frame.robots[j].pose.y) -
                       sc.robots[i].radius - sc.robots[j].radius;
      best = std::min(best, c);
    }
    EXPECT_DOUBLE_EQ(frame.robots[i].safety.robot_clearance, best) << i;
  }
}

}  // namespace
}  // namespace lcform
