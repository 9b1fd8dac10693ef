// Conformance of every registered controller and fault (docs/equations.md
// sections 2-4, 9), through the conformance kit that plugins use too
// (tests/kit, lcform::testing): declared defaults in their ranges, finite
// commands on random and degenerate poses, set-points measured exactly where
// a law places a follower, and for the laws written on the scalar template,
// Jet values equal to the double values with derivatives that match central
// differences.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lcform/controllers/register.hpp"
#include "lcform/core/registry.hpp"
#include "lcform/testing/conformance.hpp"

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

TEST(ControllerRegistry, RegistersTheExpectedNames) {
  EXPECT_NE(registry().trackers.find("kanayama"), nullptr);
  EXPECT_NE(registry().formations.find("separation_bearing"), nullptr);
  EXPECT_NE(registry().formations.find("separation_separation"), nullptr);
  for (const char* fault : {"sensing", "communication", "actuation", "dropouts"})
    EXPECT_NE(registry().faults.find(fault), nullptr) << fault;
  EXPECT_EQ(registry().dropout_fallback, "separation_bearing");
  // The built-in laws and faults are written on the scalar template: the tuner differentiates through them.
  for (const auto& [name, e] : registry().trackers.entries()) EXPECT_TRUE(e.templated()) << name;
  for (const auto& [name, e] : registry().formations.entries()) EXPECT_TRUE(e.templated()) << name;
  for (const auto& [name, e] : registry().faults.entries()) EXPECT_TRUE(e.templated()) << name;
}

class TrackerConformance : public ::testing::TestWithParam<std::string> {};
TEST_P(TrackerConformance, Conforms) { testing::expect_tracker_conforms(registry(), GetParam()); }
INSTANTIATE_TEST_SUITE_P(Registered, TrackerConformance, ::testing::ValuesIn(registry().trackers.names()));

class FormationConformance : public ::testing::TestWithParam<std::string> {};
TEST_P(FormationConformance, Conforms) { testing::expect_formation_law_conforms(registry(), GetParam()); }
INSTANTIATE_TEST_SUITE_P(Registered, FormationConformance, ::testing::ValuesIn(registry().formations.names()));

class FaultConformance : public ::testing::TestWithParam<std::string> {};
TEST_P(FaultConformance, Conforms) { testing::expect_fault_conforms(registry(), GetParam()); }
INSTANTIATE_TEST_SUITE_P(Registered, FaultConformance, ::testing::ValuesIn(registry().faults.names()));

TEST(ConformanceKit, ChecksEveryStrategyOfAnOriginInOneCall) {
  EXPECT_EQ(testing::expect_registry_conforms(registry(), "built-in", {100, 5}),
            static_cast<int>(registry().trackers.names().size() + registry().formations.names().size() +
                             registry().faults.names().size()));
  EXPECT_EQ(testing::expect_registry_conforms(registry(), "no such plugin"), 0);
}

}  // namespace
}  // namespace lcform
