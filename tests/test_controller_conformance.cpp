// Conformance of every registered controller (equations.md sections 2-4): each
// entry of registry.trackers and registry.formations after
// lcform::controllers::register_strategies can be built from its declared
// defaults, its defaults lie in their declared ranges, its command is finite on
// random and on degenerate poses, and a formation controller placed on its
// set-points measures exactly its set-points.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "lcform/controllers/register.hpp"
#include "lcform/core/registry.hpp"

namespace lcform {
namespace {

const StrategyRegistry& registry() {
  static const StrategyRegistry r = [] {
    StrategyRegistry reg;
    controllers::register_strategies(reg);
    return reg;
  }();
  return r;
}

std::vector<std::string> tracker_names() { return registry().trackers.names(); }
std::vector<std::string> formation_names() { return registry().formations.names(); }

ParamValues declared_defaults(const std::vector<ParamInfo>& params) {
  ParamValues values;
  for (const ParamInfo& p : params) values[p.name] = p.default_value;
  return values;
}

void expect_declarations_sound(const std::vector<ParamInfo>& params) {
  EXPECT_FALSE(params.empty());
  for (const ParamInfo& p : params) {
    EXPECT_FALSE(p.description.empty()) << p.name;
    if (p.kind == ParamKind::real || p.kind == ParamKind::integer) {
      ASSERT_TRUE(std::holds_alternative<double>(p.default_value)) << p.name;
      EXPECT_TRUE(p.range.contains(std::get<double>(p.default_value)))
          << p.name << " = " << format_value(p.default_value) << " outside " << p.range.describe();
    }
  }
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Pose random_pose(std::mt19937_64& rng) {
  return {uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0), uniform(rng, -kPi, kPi)};
}

TEST(ControllerRegistry, RegistersTheExpectedNames) {
  EXPECT_NE(registry().trackers.find("kanayama"), nullptr);
  EXPECT_NE(registry().formations.find("separation_bearing"), nullptr);
  EXPECT_NE(registry().formations.find("separation_separation"), nullptr);
}

// --- Trackers -----------------------------------------------------------------

class TrackerConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(TrackerConformance, DefaultsAreDeclaredAndInRange) {
  const auto* entry = registry().trackers.find(GetParam());
  ASSERT_NE(entry, nullptr);
  expect_declarations_sound(entry->params);
  EXPECT_NE(entry->create(declared_defaults(entry->params)), nullptr);
  EXPECT_NE(entry->create(ParamValues{}), nullptr);
}

TEST_P(TrackerConformance, CommandIsFiniteOnRandomPoses) {
  const auto* entry = registry().trackers.find(GetParam());
  ASSERT_NE(entry, nullptr);
  const std::unique_ptr<TrackingController> controller = entry->create(declared_defaults(entry->params));
  ASSERT_NE(controller, nullptr);
  std::mt19937_64 rng(2024);
  for (int trial = 0; trial < 1000; ++trial) {
    Reference ref;
    ref.pose = random_pose(rng);
    ref.v = uniform(rng, -1.0, 1.0);
    ref.omega = uniform(rng, -3.0, 3.0);
    // Every tenth trial: the robot exactly on its reference.
    const Pose q = trial % 10 == 0 ? ref.pose : random_pose(rng);
    const TrackingOutput out = controller->command(q, ref);
    ASSERT_TRUE(std::isfinite(out.command.v) && std::isfinite(out.command.omega)) << trial;
    ASSERT_TRUE(std::isfinite(out.error.e1) && std::isfinite(out.error.e2)) << trial;
    EXPECT_GT(out.error.e3, -kPi);
    EXPECT_LE(out.error.e3, kPi);
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, TrackerConformance, ::testing::ValuesIn(tracker_names()));

// --- Formation controllers ------------------------------------------------------

class FormationConformance : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<FormationController> make() const {
    const auto* entry = registry().formations.find(GetParam());
    if (entry == nullptr) return nullptr;
    auto controller = entry->create(declared_defaults(entry->params));
    if (controller) controller->setup(FollowerGeometry{0.05});
    return controller;
  }
};

TEST_P(FormationConformance, DefaultsAreDeclaredAndInRange) {
  const auto* entry = registry().formations.find(GetParam());
  ASSERT_NE(entry, nullptr);
  expect_declarations_sound(entry->params);
  EXPECT_NE(entry->create(ParamValues{}), nullptr);
  const auto controller = make();
  ASSERT_NE(controller, nullptr);
  EXPECT_GE(controller->num_leaders(), 1);
  EXPECT_GE(controller->num_constraints(), 1);
  for (int i = 0; i < controller->num_constraints(); ++i) {
    EXPECT_GE(controller->constraint(i).leader_slot, 0);
    EXPECT_LT(controller->constraint(i).leader_slot, controller->num_leaders());
  }
}

TEST_P(FormationConformance, CommandIsFiniteOnRandomAndDegeneratePoses) {
  const auto controller = make();
  ASSERT_NE(controller, nullptr);
  std::mt19937_64 rng(7);
  std::vector<LeaderState> leaders(static_cast<std::size_t>(controller->num_leaders()));
  std::vector<ConstraintSample> samples(static_cast<std::size_t>(controller->num_constraints()));
  for (int trial = 0; trial < 1000; ++trial) {
    for (LeaderState& l : leaders) {
      l.pose = random_pose(rng);
      l.applied = {uniform(rng, -0.5, 0.5), uniform(rng, -2.0, 2.0)};
    }
    Pose self = random_pose(rng);
    if (trial % 10 == 1) {  // head exactly on the first leader's centre: l = 0
      self = {leaders[0].pose.x - 0.05 * std::cos(self.theta),
              leaders[0].pose.y - 0.05 * std::sin(self.theta), self.theta};
    }
    if (trial % 10 == 2) {  // all leaders at one place, the follower on top
      for (LeaderState& l : leaders) l.pose = leaders[0].pose;
      self = leaders[0].pose;
    }
    const FormationOutput out = controller->command(self, leaders, samples);
    ASSERT_TRUE(std::isfinite(out.command.v) && std::isfinite(out.command.omega)) << trial;
    for (int i = 0; i < controller->num_constraints(); ++i) {
      const ConstraintSample& s = samples[static_cast<std::size_t>(i)];
      ASSERT_TRUE(std::isfinite(s.value) && std::isfinite(s.setpoint)) << trial;
      if (controller->constraint(i).kind == ConstraintKind::bearing) {
        EXPECT_GT(s.value, -kPi);
        EXPECT_LE(s.value, kPi);
        EXPECT_GT(s.setpoint, -kPi);
        EXPECT_LE(s.setpoint, kPi);
      } else {
        EXPECT_GE(s.value, 0.0);
      }
    }
  }
}

TEST_P(FormationConformance, PlacedOnSetpointsMeasuresTheSetpoints) {
  const auto controller = make();
  ASSERT_NE(controller, nullptr);
  std::mt19937_64 rng(11);
  std::vector<LeaderState> leaders(static_cast<std::size_t>(controller->num_leaders()));
  std::vector<Pose> leader_poses(leaders.size());
  std::vector<ConstraintSample> samples(static_cast<std::size_t>(controller->num_constraints()));
  int placed = 0;
  for (int trial = 0; trial < 500; ++trial) {
    // Leaders near each other, as in a formation (within 0.05..0.35 m of the first).
    leader_poses[0] = random_pose(rng);
    for (std::size_t i = 1; i < leader_poses.size(); ++i) {
      const double r = uniform(rng, 0.05, 0.35), a = uniform(rng, -kPi, kPi);
      leader_poses[i] = {leader_poses[0].x + r * std::cos(a), leader_poses[0].y + r * std::sin(a),
                         uniform(rng, -kPi, kPi)};
    }
    for (std::size_t i = 0; i < leaders.size(); ++i) leaders[i] = {leader_poses[i], Twist{0.2, 0.1}};
    const double theta = uniform(rng, -kPi, kPi);
    for (const bool mirror : {false, true}) {
      const std::optional<Pose> pose = controller->place_on_setpoints(leader_poses, theta, mirror);
      if (!pose) continue;
      ++placed;
      EXPECT_NEAR(wrap_angle(pose->theta - theta), 0.0, 1e-15);
      controller->command(*pose, leaders, samples);
      for (int i = 0; i < controller->num_constraints(); ++i) {
        const ConstraintSample& s = samples[static_cast<std::size_t>(i)];
        const double miss = controller->constraint(i).kind == ConstraintKind::bearing
                                ? wrap_angle(s.value - s.setpoint)
                                : s.value - s.setpoint;
        EXPECT_NEAR(miss, 0.0, 1e-12) << GetParam() << " trial " << trial << " constraint " << i;
      }
    }
  }
  EXPECT_GT(placed, 100);  // the check was not vacuous
}

INSTANTIATE_TEST_SUITE_P(Registered, FormationConformance, ::testing::ValuesIn(formation_names()));

}  // namespace
}  // namespace lcform
