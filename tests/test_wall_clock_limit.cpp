// The wall-clock limit: Simulator::set_deadline ends a run at its next step
// as timeout, "wall-clock limit", and changes nothing before it (and so does
// a stop request, Simulator::set_stop_poll, with the reason "stopped"); a suite's
// episode_timeout ends the episodes that run too long while the others run
// on, marks their rows and says in the report that the suite is not reproducible.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lcform/core/scenario_io.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

using namespace lcform;
using namespace lcform::experiments;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const std::string kPaper = std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The cells of a results.csv line (the rows here quote none).
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// The index of column `name` in `header` (header.size() if there is none).
std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
}

}  // namespace

TEST(WallClockLimit, ADeadlinePassedEndsTheRunAtItsFirstStep) {
  const Scenario scenario = load_scenario_file(kPaper, strategies());
  Simulator sim(scenario, strategies());
  sim.set_deadline(Clock::now());
  EXPECT_EQ(sim.run({}), RunStatus::timeout);
  EXPECT_STREQ(sim.end_reason(), "wall-clock limit");
  EXPECT_TRUE(sim.stopped_by_deadline());
  EXPECT_EQ(sim.step_index(), 0);  // phase 1 of step 0 ran and was the last
  EXPECT_EQ(sim.end_without_collision(), RunStatus::timeout);
}

TEST(WallClockLimit, ADeadlineNotReachedChangesNothing) {
  const Scenario scenario = load_scenario_file(kPaper, strategies());
  const RunResult plain = simulate(scenario, strategies());
  const RunResult limited = simulate(scenario, strategies(), Clock::now() + std::chrono::hours(1));
  EXPECT_EQ(plain.summary.status, RunStatus::reached);
  EXPECT_EQ(limited.summary.status, RunStatus::reached);
  EXPECT_FALSE(limited.simulator->stopped_by_deadline());
  EXPECT_EQ(plain.trajectory_hash, limited.trajectory_hash);  // bit for bit
}

TEST(WallClockLimit, AStopRequestEndsTheRunAtTheStepItAnswersTrue) {
  // Polled at most once per interval: with 0, at every step; true at the third poll.
  const Scenario scenario = load_scenario_file(kPaper, strategies());
  Simulator sim(scenario, strategies());
  int polls = 0;
  sim.set_stop_poll([&polls] { return ++polls == 3; }, Clock::duration::zero());
  EXPECT_EQ(sim.run({}), RunStatus::timeout);
  EXPECT_EQ(polls, 3);
  EXPECT_EQ(sim.step_index(), 2);  // steps 0 and 1 integrated, phase 1 of step 2 the last
  EXPECT_STREQ(sim.end_reason(), "stopped");
  EXPECT_FALSE(sim.stopped_by_deadline());
}

TEST(WallClockLimit, AStopRequestIsPolledAtTheFirstStepThenOncePerInterval) {
  // Counted, not timed: with an interval of zero the poll is called at every
  // step that ends running (the paper's 3101 steps; not at the last frame,
  // where the target is reached); with an interval longer than any run (an
  // hour), once, at the first step.
  const Scenario scenario = load_scenario_file(kPaper, strategies());
  Simulator every_step(scenario, strategies());
  int polls = 0;
  every_step.set_stop_poll([&polls] { return ++polls < 0; }, Clock::duration::zero());
  EXPECT_EQ(every_step.run({}), RunStatus::reached);
  EXPECT_EQ(every_step.step_index(), 3101);
  EXPECT_EQ(polls, every_step.step_index());
  Simulator hourly(scenario, strategies());
  polls = 0;
  hourly.set_stop_poll([&polls] { return ++polls < 0; }, std::chrono::hours(1));
  EXPECT_EQ(hourly.run({}), RunStatus::reached);
  EXPECT_EQ(hourly.step_index(), 3101);
  EXPECT_EQ(polls, 1);
}

TEST(WallClockLimit, AStopRequestThatNeverStopsChangesNothingAndIsPolledCoarsely) {
  const Scenario scenario = load_scenario_file(kPaper, strategies());
  const RunResult plain = simulate(scenario, strategies());
  int polls = 0;
  const RunResult polled = simulate(scenario, strategies(), std::nullopt, [&polls] { return ++polls < 0; });
  EXPECT_EQ(polled.summary.status, RunStatus::reached);
  EXPECT_EQ(plain.trajectory_hash, polled.trajectory_hash);  // bit for bit
  // simulate() polls at the first step, then at most once per 50 ms of the
  // run (the interval's rule is counted in the test above): not at every one
  // of the run's 3101 steps, as an interval of zero would (as many polls 50 ms
  // apart would take 155 s: a hang, not a slow run).
  EXPECT_GE(polls, 1);
  EXPECT_LT(polls, polled.simulator->step_index());
}

TEST(WallClockLimit, AnEpisodePastEpisodeTimeoutEndsAsTimeoutWhileTheOthersGoOn) {
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / "wall-clock-limit";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // `slow` steps at 1 us: 4.5e7 steps, minutes of wall time (some 10 us a
  // step in the g++ Release build); `fast` is the paper's run (0.06 s there).
  // The limit, 2 s, is far from both, so that `fast` ends before it in the
  // sanitized build on two busy cores too: which episodes the limit ends is
  // an event of the run, not a race.
  const fs::path suite_file = dir / "limit.yaml";
  std::ofstream(suite_file) << "name: limit\nseed: 3\nbase_scenario: " << kPaper
                            << "\nepisode_timeout: 2\nplot_seeds: 0\nset: [simulation.duration=45]\n"
                               "methods:\n"
                               "  - {name: fast, reference: {type: limit_cycle, r_v: 0}}\n"
                               "  - {name: slow, reference: {type: limit_cycle, r_v: 0},\n"
                               "     set: [simulation.dt=0.000001, simulation.record_every=100000]}\n"
                               "families:\n  - {type: single_obstacle, seeds: 3}\n";
  const fs::path out = dir / "out";
  const std::string command = std::string(LCFORM_BINARY_DIR) + "/lcform compare " + suite_file.string() +
                              " --jobs 2 --no-plots --out " + out.string() + " > " + (dir / "log.txt").string() + " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(dir / "log.txt");
  std::istringstream rows(read_text(out / "results.csv"));
  std::string line;
  std::getline(rows, line);  // header
  const std::vector<std::string> header = cells(line);
  const std::size_t steps_column = column(header, "steps");
  const std::size_t end_time_column = column(header, "end_time_s");
  ASSERT_LT(steps_column, header.size()) << line;
  ASSERT_LT(end_time_column, header.size()) << line;
  int fast = 0, slow = 0;
  while (std::getline(rows, line)) {
    const std::vector<std::string> row = cells(line);
    ASSERT_EQ(row.size(), header.size()) << line;
    const long long steps = std::stoll(row[steps_column]);
    const double end_time = std::stod(row[end_time_column]);  // [s] of simulated time
    if (line.rfind("fast,", 0) == 0) {
      ++fast;
      EXPECT_NE(line.find(",reached,1,"), std::string::npos) << line;
      EXPECT_EQ(line.find("wall-clock limit"), std::string::npos) << line;
    } else {
      ++slow;
      EXPECT_NE(line.find(",timeout,0,"), std::string::npos) << line;
      EXPECT_EQ(line.substr(line.size() - std::string(",wall-clock limit").size()), ",wall-clock limit") << line;
      // The limit stopped it, not simulation.duration: it recorded the step it
      // stopped at, short of the 45 s / 1 us = 4.5e7 steps of the whole run.
      EXPECT_GT(steps, 0) << line;
      EXPECT_LT(steps, 45'000'000) << line;
      EXPECT_LT(end_time, 45.0) << line;
      EXPECT_NEAR(end_time, steps * 1e-6, 1e-6) << line;
    }
  }
  EXPECT_EQ(fast, 3);
  EXPECT_EQ(slow, 3);
  // The fast episodes are those of a suite without the limit, bit for bit.
  SuiteLoadOptions o;
  const Suite suite = load_suite_file(suite_file.string(), strategies(), o);
  EXPECT_DOUBLE_EQ(suite.episode_timeout, 2.0);
  Suite unlimited = suite;
  unlimited.episode_timeout = 0.0;
  unlimited.methods.pop_back();
  const SuiteResults r = run_suite(unlimited, strategies(), 2);
  const std::string csv = read_text(out / "results.csv");
  for (const EpisodeResult& e : r.episodes) {
    EXPECT_EQ(e.status, RunStatus::reached);
    EXPECT_NE(csv.find("," + e.trajectory_hash + ","), std::string::npos) << e.trajectory_hash;
  }
  const std::string report = read_text(out / "report.md");
  EXPECT_NE(report.find("**Not reproducible.** 3 episode(s) ran past the suite's episode_timeout of 2 s"),
            std::string::npos);
  EXPECT_NE(report.find("episode_timeout 2 s (wall clock)"), std::string::npos);
  // Not counted as runs out of simulation.duration.
  EXPECT_EQ(report.find("ran out of simulation.duration"), std::string::npos);
}
