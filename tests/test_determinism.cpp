// Determinism: the same scenario and seed give bit-identical results (the
// trajectory hash of summary.json, run.hpp's trajectory_hash) run after run,
// with faults drawing random numbers; another seed gives another trajectory;
// and lcform compare gives the same trajectory_hash column with 1 and 2
// worker threads, an OMPL method in its reproducible mode included.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

const char* kFaults =
    "faults={sensing: {pose_noise_std: [0.002, 0.002, 0.01], rate: 20, latency: 0.03, drop_probability: 0.1}, "
    "actuation: {dead_band: 0.002, delay: 0.02}, communication: {latency: 0.02, drop_probability: 0.2, on_loss: estimate}, "
    "dropouts: [{robot: r3, time: 15}]}";

experiments::RunResult run_paper(std::vector<std::string> sets, std::optional<std::uint64_t> seed = std::nullopt) {
  LoadOptions options;
  for (const auto& s : sets) options.overrides.push_back(parse_override(s));
  options.seed = seed;
  const Scenario sc = load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml",
                                         experiments::strategies(), options);
  return experiments::simulate(sc, experiments::strategies());
}

TEST(Determinism, SameScenarioAndSeedGiveTheSameTrajectoryHash) {
  const auto a = run_paper({});
  const auto b = run_paper({});
  EXPECT_EQ(a.trajectory_hash.size(), 16u);
  EXPECT_EQ(a.trajectory_hash, b.trajectory_hash);
  EXPECT_NE(experiments::summary_json(a).find("\"trajectory_hash\": \"" + a.trajectory_hash + "\""), std::string::npos);

  const auto f1 = run_paper({kFaults});
  const auto f2 = run_paper({kFaults});
  EXPECT_EQ(f1.trajectory_hash, f2.trajectory_hash);
  EXPECT_NE(f1.trajectory_hash, a.trajectory_hash);
  // Another seed: other noise, another trajectory.
  const auto f3 = run_paper({kFaults}, 2);
  EXPECT_NE(f3.trajectory_hash, f1.trajectory_hash);
  // Bit for bit, row by row.
  ASSERT_EQ(f1.recorder->robots().size(), f2.recorder->robots().size());
  for (std::size_t i = 0; i < f1.recorder->robots().size(); ++i) {
    const RobotFrame& x = f1.recorder->robots()[i].frame;
    const RobotFrame& y = f2.recorder->robots()[i].frame;
    ASSERT_EQ(x.pose.x, y.pose.x);
    ASSERT_EQ(x.sensed.theta, y.sensed.theta);
    ASSERT_EQ(x.applied.omega, y.applied.omega);
  }
}

TEST(Determinism, ResolvedFileRerunsToTheSameHash) {
  const auto a = run_paper({kFaults});
  const Scenario again = load_scenario_text(a.resolved_yaml, "resolved.yaml", experiments::strategies());
  EXPECT_EQ(experiments::simulate(again, experiments::strategies()).trajectory_hash, a.trajectory_hash);
}

/// The trajectory_hash column of results.csv.
std::vector<std::string> hash_column(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::vector<std::string> out;
  int column = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream row(line);
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    if (column < 0) {
      for (std::size_t i = 0; i < cells.size(); ++i)
        if (cells[i] == "trajectory_hash") column = static_cast<int>(i);
      EXPECT_GE(column, 0);
      if (column < 0) return out;
      continue;
    }
    out.push_back(cells.at(static_cast<std::size_t>(column)));
  }
  return out;
}

TEST(Determinism, CompareHashesDoNotDependOnJobs) {
  using namespace experiments;
  SuiteLoadOptions o;
  o.seeds = 1;
  o.scenario_overrides.push_back(parse_override("simulation.duration=30"));
  o.scenario_overrides.push_back(parse_override(kFaults));
  // One literal (not std::string + "..."): g++ 12 reports a false -Warray-bounds in the inlined operator+.
  const Suite suite = load_suite_file(LCFORM_SOURCE_DIR "/experiments/suites/smoke.yaml", strategies(), o);
  ASSERT_TRUE(suite.reproducible);
  bool has_ompl = false;
  for (const MethodSpec& m : suite.methods) has_ompl = has_ompl || m.reference_type == "ompl_path";
  ASSERT_TRUE(has_ompl);
  const SuiteResults one = run_suite(suite, strategies(), 1);
  const SuiteResults two = run_suite(suite, strategies(), 2);
  const auto a = hash_column(results_csv(suite, one));
  const auto b = hash_column(results_csv(suite, two));
  ASSERT_EQ(a.size(), one.episodes.size());
  EXPECT_EQ(a, b);
  std::set<std::string> distinct(a.begin(), a.end());
  EXPECT_GT(distinct.size(), a.size() / 2);  // different episodes, different trajectories
  for (std::size_t i = 0; i < one.episodes.size(); ++i) {
    EXPECT_EQ(one.episodes[i].trajectory_hash.size(), 16u) << one.episodes[i].reason;
    EXPECT_NE(one.episodes[i].status, RunStatus::invalid) << one.episodes[i].reason;
  }
}

}  // namespace
}  // namespace lcform
