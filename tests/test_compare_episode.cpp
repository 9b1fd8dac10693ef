// One episode rerun on its own: every episode's world, scenario and run
// rebuilt from the suite give the trajectory hash of its results.csv row,
// and `lcform compare SUITE --episode M/F/K --out DIR` (the command the
// report names for each failure) writes a run folder with that hash.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

using namespace lcform;
using namespace lcform::experiments;
namespace fs = std::filesystem;

namespace {

const std::string kSmoke = std::string(LCFORM_SOURCE_DIR) + "/experiments/suites/smoke.yaml";

Suite smoke_one_seed() {
  SuiteLoadOptions o;
  o.seeds = 1;
  o.scenario_overrides.push_back(parse_override("simulation.duration=45"));
  return load_suite_file(kSmoke, strategies(), o);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(CompareEpisode, EveryEpisodeRebuiltAloneHasItsHash) {
  const Suite suite = smoke_one_seed();
  const SuiteResults r = run_suite(suite, strategies(), 2);
  for (const EpisodeResult& e : r.episodes) {
    ASSERT_FALSE(e.world_invalid) << e.reason;
    const FamilyWorld world = episode_world(suite, e.family, e.seed_index, strategies());
    const Scenario sc = episode_scenario(suite, e.method, world, e.seed, strategies(),
                                         episode_label(suite, e.family, e.seed_index, world));
    EXPECT_EQ(simulate(sc, strategies()).trajectory_hash, e.trajectory_hash)
        << suite.methods[static_cast<std::size_t>(e.method)].name << "/" << suite.families[static_cast<std::size_t>(e.family)].name;
  }
}

TEST(CompareEpisode, TheReportsCommandWritesTheRunWithTheSameHash) {
  const fs::path exe = fs::path(LCFORM_BINARY_DIR) / "lcform";
  if (!fs::exists(exe)) GTEST_SKIP() << "the lcform program is not built at " << exe;
  const Suite suite = smoke_one_seed();
  const SuiteResults r = run_suite(suite, strategies(), 2);
  const std::string report = report_markdown(suite, r);
  // A failure the report lists (the potential field stops in the U), and its command.
  const EpisodeResult* failure = nullptr;
  for (const EpisodeResult& e : r.episodes)
    if (!e.reached() && suite.methods[static_cast<std::size_t>(e.method)].name == "potential_field") failure = &e;
  ASSERT_NE(failure, nullptr);
  const std::string command = episode_command(suite, failure->method, failure->family, failure->seed_index);
  EXPECT_NE(report.find("`" + command + "`"), std::string::npos) << command;
  ASSERT_EQ(command.rfind("lcform compare ", 0), 0u);
  const auto out = command.find(" --out ");
  ASSERT_NE(out, std::string::npos);
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / "compare-episode";
  fs::remove_all(dir);
  const std::string run = exe.string() + command.substr(std::string("lcform").size(), out - 6) + " --out " +
                          dir.string() + " --no-plots -q > " + (dir.string() + ".log") + " 2>&1";
  const int rc = std::system(run.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 3) << run << "\n" << read_text(dir.string() + ".log");  // a failure: not reached
  for (const char* f : {"trajectory.csv", "leader.csv", "formation.csv", "summary.json", "scenario.resolved.yaml"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const auto summary = nlohmann::json::parse(read_text(dir / "summary.json"));
  EXPECT_EQ(summary["provenance"]["trajectory_hash"], failure->trajectory_hash);
  EXPECT_EQ(summary["outcome"]["status"], std::string(to_string(failure->status)));
  // An unknown episode is bad input: exit 2, nothing written.
  const fs::path none = fs::path(LCFORM_BINARY_DIR) / "test-output" / "compare-episode-none";
  fs::remove_all(none);
  const std::string bad = exe.string() + " compare " + kSmoke + " --episode nosuch/corridor/0 --out " + none.string() +
                          " -q > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
  EXPECT_FALSE(fs::exists(none));
}
