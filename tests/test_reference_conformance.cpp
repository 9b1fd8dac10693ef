// Conformance of every registered reference generator, through the
// conformance kit (tests/kit, lcform::testing): declared defaults lie in
// their ranges, setup succeeds on a simple world, a long run stays finite,
// clear() starts over, the need for a target matches the specs, and among
// obstacles every generator that declares it decides from the world
// (reactive: limit_cycle, potential_field; plans ahead: the ompl_* planners)
// keeps its reference out of them, while the analytic curves are only run
// (docs/extending.md, "Kit: reference generators among obstacles").
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "lcform/core/registry.hpp"
#include "lcform/planners/register.hpp"
#include "lcform/testing/conformance.hpp"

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

TEST(ReferenceRegistry, HoldsTheFiveGenerators) {
  for (const char* name : {"limit_cycle", "line", "circle", "figure_eight", "waypoints"}) {
    const auto* entry = registry().references.find(name);
    ASSERT_NE(entry, nullptr) << name;
    EXPECT_FALSE(entry->description.empty()) << name;
  }
}

class ReferenceConformance : public ::testing::TestWithParam<std::string> {};
TEST_P(ReferenceConformance, Conforms) { lcform::testing::expect_reference_conforms(registry(), GetParam()); }
INSTANTIATE_TEST_SUITE_P(AllRegistered, ReferenceConformance, ::testing::ValuesIn(registry().references.names()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
}  // namespace lcform::planners
