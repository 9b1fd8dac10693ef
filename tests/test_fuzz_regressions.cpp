// What fuzz_step found, kept as scenarios (tests/fuzz/regressions/, the YAML
// each input built): each loads and runs to an outcome, or is refused with
// the reason the loader's checks give (the covering discs' case, which the
// reference's own check reaches). Under the sanitizers
// (the build-asan suite) a return of the bug is a report: the FCL tree's
// endless recursion on obstacles with one centre, the covering discs' cast of
// an infinite count, the safety monitor's allocation inside the step (its
// queries' own test: CollisionWorld.QueriesDoNotAllocate).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "lcform/core/scenario_error.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryFoundScenarioRunsToAnOutcome) {
  int runs = 0, refused = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(LCFORM_SOURCE_DIR) / "tests" / "fuzz" / "regressions")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    Scenario scenario;
    try {
      scenario = load_scenario_file(entry.path().string(), experiments::strategies());
    } catch (const ScenarioError& e) {
      ASSERT_FALSE(e.issues().empty());
      EXPECT_FALSE(e.issues().front().reason.empty());
      ++refused;
      continue;
    }
    const experiments::RunResult result = experiments::simulate(scenario, experiments::strategies());
    EXPECT_NE(result.summary.status, RunStatus::running);
    EXPECT_EQ(result.trajectory_hash.size(), 16u);
    ++runs;
  }
  EXPECT_EQ(runs + refused, 3);
  EXPECT_GE(runs, 2);  // the monitor's and the tree's scenarios run
}

}  // namespace
}  // namespace lcform
