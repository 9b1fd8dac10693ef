// The paper's simulation (experiments/scenarios/paper.yaml) and its mirror
// image reproduce what the seed's Figs. 7-10 show: the target is reached, the
// leader goes round the obstacle clockwise (counter-clockwise in the mirror),
// every robot keeps clear, and after settling l12, l13, l23 stay within
// 0.5 mm of 0.2 m and psi12 within 0.05 degree of 260 degrees; and the run
// keeps the paper's trajectory hash (tests/reference_hashes.hpp): the one
// C++ test that holds the paper's run to that constant.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"
#include "reference_hashes.hpp"

namespace lcform {
namespace {

std::string scenario_path(const char* name) { return std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/" + name; }

experiments::RunResult run_file(const char* name, std::vector<std::string> sets = {}) {
  LoadOptions options;
  for (const auto& s : sets) options.overrides.push_back(parse_override(s));
  const Scenario s = load_scenario_file(scenario_path(name), experiments::strategies(), options);
  return experiments::simulate(s, experiments::strategies());
}

// Angle the leader sweeps about the obstacle centre over the run [rad]:
// negative = clockwise.
double swept_angle(const experiments::RunResult& run) {
  const Circle c = bounding_circle(run.simulator->scenario().world.obstacles.at(0));
  double swept = 0.0;
  double previous = 0.0;
  bool first = true;
  for (const RobotRow& row : run.recorder->robots()) {
    if (row.robot != 0) continue;
    const double a = std::atan2(row.frame.pose.y - c.center.y, row.frame.pose.x - c.center.x);
    if (!first) swept += wrap_angle(a - previous);
    previous = a;
    first = false;
  }
  return swept;
}

// While the reference follows the limit cycle, is the obstacle on the leader's right?
int steps_with_obstacle_on_side(const experiments::RunResult& run, double side) {
  const Circle c = bounding_circle(run.simulator->scenario().world.obstacles.at(0));
  int n = 0;
  const auto& robots = run.recorder->robots();
  const auto& leader = run.recorder->leader();
  const std::size_t nr = run.simulator->scenario().robots.size();
  for (std::size_t k = 0; k < leader.size(); ++k) {
    if (leader[k].frame.reference.mode != ReferenceMode::avoiding) continue;
    const Pose& p = robots[k * nr].frame.pose;
    const double cross = std::cos(p.theta) * (c.center.y - p.y) - std::sin(p.theta) * (c.center.x - p.x);
    if (cross * side > 0) ++n;
  }
  return n;
}

int limit_cycle_steps(const experiments::RunResult& run) {
  int n = 0;
  for (const LeaderRow& row : run.recorder->leader()) n += row.frame.reference.mode == ReferenceMode::avoiding;
  return n;
}

double max_error(const experiments::RunResult& run, ConstraintKind kind) {
  double e = 0.0;
  for (const ConstraintMetrics& c : run.summary.constraints)
    if (c.label.kind == kind) e = std::max(e, c.max_error.value());
  return e;
}

class PaperScenario : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cw_ = new experiments::RunResult(run_file("paper.yaml"));
    ccw_ = new experiments::RunResult(run_file("paper_ccw.yaml"));
  }
  static void TearDownTestSuite() {
    delete cw_;
    delete ccw_;
  }
  static experiments::RunResult* cw_;
  static experiments::RunResult* ccw_;
};
experiments::RunResult* PaperScenario::cw_ = nullptr;
experiments::RunResult* PaperScenario::ccw_ = nullptr;

TEST_F(PaperScenario, ReachesTheTarget) {
  EXPECT_EQ(cw_->summary.status, RunStatus::reached);
  ASSERT_TRUE(cw_->summary.time_to_target.has_value());
  // Straight line 6 m at 0.2 m/s is 30 s; the detour round r_v = 1 m adds some.
  EXPECT_GT(*cw_->summary.time_to_target, 30.0);
  EXPECT_LT(*cw_->summary.time_to_target, 60.0);
}

TEST_F(PaperScenario, KeepsItsTrajectoryHash) {
  EXPECT_EQ(cw_->trajectory_hash, lcform::testing::kPaperTrajectoryHash) << lcform::testing::kPaperTrajectoryChanged;
}

TEST_F(PaperScenario, GoesRoundTheObstacleClockwise) {
  EXPECT_LT(swept_angle(*cw_), -kPi / 2);  // over the top: about -168 degrees
  const int active = limit_cycle_steps(*cw_);
  EXPECT_GT(active, 500);
  EXPECT_EQ(steps_with_obstacle_on_side(*cw_, -1.0), active);  // always on the right
}

TEST_F(PaperScenario, EveryRobotKeepsClear) {
  ASSERT_EQ(cw_->summary.robots.size(), 3u);
  for (const RobotMetrics& r : cw_->summary.robots) {
    EXPECT_GT(r.min_obstacle_clearance, 0.2);
    EXPECT_GT(r.min_robot_clearance, 0.0);
  }
}

TEST_F(PaperScenario, FormationHoldsItsSetPoints) {
  ASSERT_EQ(cw_->summary.constraints.size(), 4u);  // l12, psi12, l13, l23
  std::map<std::string, double> setpoints;
  for (const ConstraintMetrics& c : cw_->summary.constraints) {
    if (c.label.kind == ConstraintKind::distance) EXPECT_NEAR(c.setpoint, 0.2, 1e-15);
    else EXPECT_NEAR(wrap_angle(c.setpoint - deg_to_rad(260.0)), 0.0, 1e-12);
  }
  EXPECT_LT(max_error(*cw_, ConstraintKind::distance), 0.5e-3);
  EXPECT_LT(max_error(*cw_, ConstraintKind::bearing), deg_to_rad(0.05));
  EXPECT_EQ(cw_->summary.singular_steps, 0);
}

TEST_F(PaperScenario, LeaderErrorsFallToZero) {
  EXPECT_LT(std::abs(cw_->summary.tracking.final_error.value().e1), 1e-3);
  EXPECT_LT(std::abs(cw_->summary.tracking.final_error.value().e2), 1e-3);
}

TEST_F(PaperScenario, MirrorPassesCounterClockwiseWithTheSameFigures) {
  EXPECT_EQ(ccw_->summary.status, RunStatus::reached);
  EXPECT_GT(swept_angle(*ccw_), kPi / 2);
  const int active = limit_cycle_steps(*ccw_);
  EXPECT_EQ(active, limit_cycle_steps(*cw_));
  EXPECT_EQ(steps_with_obstacle_on_side(*ccw_, +1.0), active);  // always on the left
  ASSERT_TRUE(ccw_->summary.time_to_target.has_value());
  EXPECT_NEAR(*ccw_->summary.time_to_target, *cw_->summary.time_to_target, 1e-9);
  EXPECT_NEAR(max_error(*ccw_, ConstraintKind::distance), max_error(*cw_, ConstraintKind::distance), 1e-7);
  EXPECT_NEAR(max_error(*ccw_, ConstraintKind::bearing), max_error(*cw_, ConstraintKind::bearing), 1e-7);
  EXPECT_NEAR(ccw_->summary.robots[0].path_length, cw_->summary.robots[0].path_length, 1e-9);
}

TEST(PaperScenarioStep, HalvingTheStepRoughlyHalvesTheFormationError) {
  const auto coarse = run_file("paper.yaml");
  const auto fine = run_file("paper.yaml", {"simulation.dt=0.005"});
  ASSERT_EQ(fine.summary.status, RunStatus::reached);
  const double ratio = max_error(coarse, ConstraintKind::distance) / max_error(fine, ConstraintKind::distance);
  EXPECT_GT(ratio, 1.6);
  EXPECT_LT(ratio, 2.5);
  const double bearing_ratio = max_error(coarse, ConstraintKind::bearing) / max_error(fine, ConstraintKind::bearing);
  EXPECT_GT(bearing_ratio, 1.6);
  EXPECT_LT(bearing_ratio, 2.5);
}

}  // namespace
}  // namespace lcform
