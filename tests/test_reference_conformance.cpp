// Conformance of every registered reference generator: declared defaults lie
// in their ranges, setup succeeds on a simple world, and a long run stays finite.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/planners/register.hpp"

namespace lcform::planners {
namespace {

const StrategyRegistry& registry() {
  static const StrategyRegistry r = [] {
    StrategyRegistry out;
    register_strategies(out);
    return out;
  }();
  return r;
}

std::vector<std::string> reference_names() {
  return registry().references.names();
}

TEST(ReferenceRegistry, HoldsTheFiveGenerators) {
  for (const char* name : {"limit_cycle", "line", "circle", "figure_eight", "waypoints"}) {
    const auto* entry = registry().references.find(name);
    ASSERT_NE(entry, nullptr) << name;
    EXPECT_FALSE(entry->description.empty()) << name;
  }
}

class ReferenceConformance : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferenceConformance, DefaultsLieWithinDeclaredRanges) {
  const auto* entry = registry().references.find(GetParam());
  ASSERT_NE(entry, nullptr);
  EXPECT_FALSE(entry->params.empty());
  for (const ParamInfo& info : entry->params) {
    EXPECT_FALSE(info.description.empty()) << info.name;
    if (info.kind == ParamKind::real || info.kind == ParamKind::integer) {
      ASSERT_TRUE(std::holds_alternative<double>(info.default_value)) << info.name;
      EXPECT_TRUE(info.range.contains(std::get<double>(info.default_value)))
          << GetParam() << "." << info.name << " = " << format_value(info.default_value) << " not in "
          << info.range.describe();
    }
  }
}

TEST_P(ReferenceConformance, SetupAndTwoThousandStepsStayFinite) {
  const auto* entry = registry().references.find(GetParam());
  ASSERT_NE(entry, nullptr);
  auto gen = entry->create({});
  ASSERT_NE(gen, nullptr);

  World world;
  world.target = Vec2{3.0, 1.0};
  PlanningProblem problem;
  problem.world = &world;
  problem.leader_start = Pose{0.0, 0.0, 0.3};
  problem.formation_radius = 0.3;
  problem.dt = 0.01;
  const SetupResult setup = gen->setup(problem);
  ASSERT_TRUE(setup.ok) << setup.message;
  EXPECT_TRUE(setup.avoidance_radius.empty() || setup.avoidance_radius.size() == world.obstacles.size());

  Pose leader = problem.leader_start;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * problem.dt;
    const Reference r = gen->reference(t, leader);
    ASSERT_TRUE(std::isfinite(r.pose.x) && std::isfinite(r.pose.y) && std::isfinite(r.pose.theta)) << k;
    ASSERT_TRUE(std::isfinite(r.v) && std::isfinite(r.omega)) << k;
    EXPECT_GE(r.v, 0.0) << k;
    EXPECT_EQ(r.obstacle, -1) << k;  // no obstacles in this world
    leader = r.pose;                 // a perfect tracker
    gen->advance(t, problem.dt);
  }

  // clear() then setup() again gives the same start.
  const Reference first = [&] {
    gen->clear();
    EXPECT_TRUE(gen->setup(problem).ok);
    return gen->reference(0.0, problem.leader_start);
  }();
  EXPECT_NEAR(first.pose.x, problem.leader_start.x, 1e-12);
  EXPECT_NEAR(first.pose.y, problem.leader_start.y, 1e-12);
}

TEST_P(ReferenceConformance, SpecsMatchTheNeedForATarget) {
  const auto* entry = registry().references.find(GetParam());
  ASSERT_NE(entry, nullptr);
  auto gen = entry->create({});
  const GeneratorSpecs specs = gen->specs();
  World no_target;
  PlanningProblem problem;
  problem.world = &no_target;
  // A generator that does not need a target sets up without one; one that does refuses.
  EXPECT_EQ(gen->setup(problem).ok, !specs.needs_target) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, ReferenceConformance, ::testing::ValuesIn(reference_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace lcform::planners
