// Bounded resources and honest figures (issue 9): the caps on robots and
// obstacles, the estimate of a run's recording against the output cap, a
// recording that grows as the run goes, metrics that were not measured
// reported as absent, and the checks of r_v and of mirror with --set.
#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lcform/core/run_size.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

const std::string kPaper = std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml";

ScenarioIssue first_issue(const std::string& text, const LoadOptions& options = {}) {
  try {
    load_scenario_text(text, "limits.yaml", experiments::strategies(), options);
  } catch (const ScenarioError& e) {
    return e.issues().front();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

ScenarioIssue first_issue_of_paper(const std::vector<std::string>& sets) {
  LoadOptions o;
  for (const std::string& s : sets) o.overrides.push_back(parse_override(s));
  try {
    load_scenario_file(kPaper, experiments::strategies(), o);
  } catch (const ScenarioError& e) {
    return e.issues().front();
  }
  ADD_FAILURE() << "accepted";
  return {};
}

TEST(RunLimits, MoreRobotsOrObstaclesThanTheCapsAreRefusedOnEveryPath) {
  // Lists of empty entries: the size is checked before any entry is read.
  auto list_of = [](std::size_t n) {
    std::string s = "[";
    for (std::size_t i = 0; i < n; ++i) s += i == 0 ? "{}" : ",{}";
    return s + "]";
  };
  ScenarioIssue i = first_issue("name: many\nworld: {target: [1, 0]}\nrobots: " + list_of(kMaxRobots + 1) + "\n");
  EXPECT_EQ(i.key, "robots");
  EXPECT_EQ(i.kind, ErrorKind::out_of_range);
  EXPECT_NE(i.reason.find("at most 100000"), std::string::npos) << i.reason;
  // The same through --set.
  i = first_issue_of_paper({"robots=" + list_of(kMaxRobots + 1)});
  EXPECT_EQ(i.key, "robots");
  EXPECT_NE(i.file.find("(--set robots)"), std::string::npos) << i.file;
  i = first_issue_of_paper({"world.obstacles=" + list_of(kMaxObstacles + 1)});
  EXPECT_EQ(i.key, "world.obstacles");
  EXPECT_NE(i.reason.find("at most 1000000"), std::string::npos) << i.reason;
}

TEST(RunLimits, TheRecordingIsEstimatedAndCappedBeforeTheRun) {
  const Scenario sc = load_scenario_file(kPaper, experiments::strategies());
  const RunSizeEstimate e = estimate_run_size(sc, 4.0);
  // paper.yaml: 80 s at 10 ms, every step recorded, 3 robots, 4 constraints.
  EXPECT_DOUBLE_EQ(e.recorded_frames, 8002.0);
  EXPECT_DOUBLE_EQ(e.recording_bytes,
                   8002.0 * (3.0 * sizeof(RobotRow) + sizeof(LeaderRow) + 4.0 * sizeof(ConstraintRow)));
  EXPECT_EQ(e.setup_bytes, 0.0);
  // The estimate bounds the files a run writes (the paper run to the target: 31 s of its 80).
  EXPECT_GT(e.output_bytes, 80.0 / 31.0 * (1690798 + 409847 + 442932) * 0.9);
  // The issue's case: 5e7 steps.
  const ScenarioIssue i = first_issue_of_paper({"simulation.duration=50", "simulation.dt=1e-6"});
  EXPECT_EQ(i.key, "simulation.record_every");
  // About 37 to 41 GB (as the rows' sizes go), 30 GB of it the robots' rows.
  char memory[64];
  std::snprintf(memory, sizeof memory, "%.3g GB in memory",
                (5e7 + 2.0) * (3.0 * sizeof(RobotRow) + sizeof(LeaderRow) + 4.0 * sizeof(ConstraintRow)) / 1e9);
  EXPECT_NE(i.reason.find(memory), std::string::npos) << i.reason;
  // record_every divides it.
  LoadOptions o;
  o.overrides = {parse_override("simulation.duration=50"), parse_override("simulation.dt=1e-6"),
                 parse_override("simulation.record_every=100")};
  EXPECT_NO_THROW(load_scenario_file(kPaper, experiments::strategies(), o));
  // And the cap follows max_output_bytes.
  LoadOptions tight;
  tight.max_output_bytes = 1e6;
  try {
    load_scenario_file(kPaper, experiments::strategies(), tight);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& err) {
    EXPECT_NE(err.issues().front().reason.find("above the cap of 0.001 GB"), std::string::npos) << err.what();
  }
}

TEST(RunLimits, FaultBuffersOfManyRobotsCountAgainstTheCap) {
  // Faults keep a command per robot pair: 2000 robots with a latency are
  // 2000^2 x 16 bytes; against a 10 MB cap they are refused at `faults`.
  std::ostringstream y;
  y << "name: crowd\nsimulation: {dt: 0.01, duration: 1, settling_time: 0.5, record_every: 100}\n"
       "world: {target: null}\nleader:\n  reference: {type: line}\n  tracking: {type: kanayama}\n"
       "faults: {communication: {latency: 0.05}}\nrobots:\n";
  for (int i = 0; i < 2000; ++i) y << "  - {name: r" << i << ", pose: [" << -0.3 * i << ", 0, 0]}\n";
  y << "formation:\n  followers:\n";
  for (int i = 1; i < 2000; ++i)
    y << "    - {robot: r" << i << ", leaders: [r" << i - 1 << "], law: {type: separation_bearing, l: 0.3, psi_deg: 180}}\n";
  LoadOptions o;
  o.max_output_bytes = 10e6;
  const ScenarioIssue i = first_issue(y.str(), o);
  EXPECT_EQ(i.key, "faults") << i.message();
  EXPECT_NE(i.reason.find("robots x robots"), std::string::npos) << i.reason;
}

TEST(RunLimits, TheRecordingGrowsAsTheRunGoes) {
  // A run of 10^6 steps: the recorder holds what it recorded, in chunks,
  // not the whole run reserved at the start.
  LoadOptions o;
  o.overrides = {parse_override("simulation.duration=10000"), parse_override("world.target=null"),
                 parse_override("simulation.stuck_window=0"),
                 parse_override("leader.reference={type: circle, radius: 2}")};
  const Scenario sc = load_scenario_file(kPaper, experiments::strategies(), o);
  Simulator sim(sc, experiments::strategies());
  Recorder recorder(sim);
  StepObserver* observers[] = {&recorder};
  for (int k = 0; k < 10; ++k) {
    sim.compute_commands();
    recorder.on_step(sim, sim.frame());
    sim.integrate();
  }
  (void)observers;
  EXPECT_EQ(recorder.robots().size(), 30u);
  EXPECT_EQ(recorder.bytes(), ChunkedRows<RobotRow>::kRowsPerChunk * sizeof(RobotRow) +
                                  ChunkedRows<LeaderRow>::kRowsPerChunk * sizeof(LeaderRow) +
                                  ChunkedRows<ConstraintRow>::kRowsPerChunk * sizeof(ConstraintRow));
  EXPECT_LT(recorder.bytes(), estimate_run_size(sc, 4.0).recording_bytes / 100.0);
  // Rows read back in order across chunks.
  ChunkedRows<int> rows;
  for (int k = 0; k < 10000; ++k) rows.push_back(k);
  int expected = 0;
  for (int v : rows) EXPECT_EQ(v, expected++);
  EXPECT_EQ(rows[4096], 4096);
  EXPECT_EQ(rows.back(), 9999);
  EXPECT_EQ(rows.end() - rows.begin(), 10000);
}

TEST(RunLimits, MetricsNotMeasuredAreAbsentNeverZero) {
  // The paper run reaches the target at 31 s: a settling time of 50 s leaves
  // no frame to measure the errors at (the issue's case printed errors of 0).
  LoadOptions o;
  o.overrides = {parse_override("simulation.settling_time=50")};
  const Scenario sc = load_scenario_file(kPaper, experiments::strategies(), o);
  const experiments::RunResult run = experiments::simulate(sc, experiments::strategies());
  const RunSummary& s = run.summary;
  ASSERT_EQ(s.status, RunStatus::reached);
  EXPECT_FALSE(s.tracking.rms_position_error);
  EXPECT_FALSE(s.tracking.max_position_error);
  EXPECT_EQ(s.tracking.settled_samples, 0);
  EXPECT_TRUE(s.tracking.final_error);  // the last frame is always measured
  for (const ConstraintMetrics& c : s.constraints) {
    EXPECT_FALSE(c.rms_error);
    EXPECT_FALSE(c.max_error);
    EXPECT_TRUE(c.final_error);
  }
  const std::string text = s.brief_report(sc);
  EXPECT_NE(text.find("tracking error after 50.0 s: n/a"), std::string::npos) << text;
  EXPECT_NE(text.find("RMS error n/a mm, max n/a mm"), std::string::npos) << text;
  const nlohmann::json j = nlohmann::json::parse(experiments::summary_json(run));
  EXPECT_TRUE(j["tracking"]["rms_position_error"].is_null());
  EXPECT_TRUE(j["tracking"]["max_position_error"].is_null());
  EXPECT_TRUE(j["formation"][0]["rms_error"].is_null());
  EXPECT_TRUE(j["formation"][1]["max_error_deg"].is_null());
  EXPECT_FALSE(j["formation"][0]["final_error"].is_null());
  // With the default 2 s the same run measures them.
  const experiments::RunResult measured =
      experiments::simulate(load_scenario_file(kPaper, experiments::strategies()), experiments::strategies());
  EXPECT_TRUE(measured.summary.tracking.rms_position_error);
  EXPECT_GT(*measured.summary.tracking.rms_position_error, 0.0);
}

TEST(RunLimits, AnUnmeasuredEpisodeIsLeftOutOfTheComparisonNotRankedFirst) {
  experiments::SuiteLoadOptions options;
  options.scenario_overrides = {parse_override("simulation.settling_time=55")};
  options.seeds = 1;
  const experiments::Suite suite =
      experiments::load_suite_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/suites/smoke.yaml",
                                   experiments::strategies(), options);
  const auto world = experiments::episode_world(suite, 0, 0, experiments::strategies());
  const experiments::EpisodeResult e = experiments::run_episode(suite, 0, 0, 0, world, experiments::strategies());
  ASSERT_EQ(e.status, RunStatus::reached) << e.reason;
  EXPECT_FALSE(e.rms_tracking_error);
  EXPECT_FALSE(e.max_formation_error_mm);
  EXPECT_TRUE(e.formation_errors.empty());
}

TEST(RunLimits, AnExplicitRvAtTheObstacleIsRefusedAndATightOneWarned) {
  ScenarioIssue i = first_issue_of_paper({"leader.reference.r_v=0.3"});  // the obstacle's radius
  EXPECT_EQ(i.key, "leader.reference");
  EXPECT_EQ(i.kind, ErrorKind::infeasible);
  EXPECT_NE(i.reason.find("not larger than obstacle"), std::string::npos) << i.reason;
  // 0.4 m leaves 0.1 m beside the obstacle, less than the formation's radius: accepted, with a warning.
  std::vector<ScenarioIssue> warnings;
  LoadOptions o;
  o.overrides = {parse_override("leader.reference.r_v=0.4")};
  o.warnings = &warnings;
  EXPECT_NO_THROW(load_scenario_file(kPaper, experiments::strategies(), o));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].reason.find("less than the formation's radius"), std::string::npos) << warnings[0].reason;
  // The paper's 1 m leaves 0.7 m: no warning.
  warnings.clear();
  LoadOptions paper;
  paper.warnings = &warnings;
  load_scenario_file(kPaper, experiments::strategies(), paper);
  EXPECT_TRUE(warnings.empty());
}

TEST(RunLimits, ASetPoseOverridesTheFilesMirror) {
  // paper.yaml places r3 with `mirror: true`; an explicit pose given with
  // --set wins (as it does over pose_deg), and so does mirror=false.
  const std::string mirrored = "name: m\nworld: {target: [6, 0]}\nleader:\n  reference: {type: limit_cycle}\n"
                               "  tracking: {type: kanayama}\nrobots:\n  - {name: r1, pose: [0, 0, 0]}\n"
                               "  - {name: r2, pose: setpoints, mirror: true}\nformation:\n  followers:\n"
                               "    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.3, psi_deg: 150}}\n";
  LoadOptions pose;
  pose.overrides = {parse_override("robots[1].pose=[-0.3, 0.05, 0]")};
  const Scenario a = load_scenario_text(mirrored, "m.yaml", experiments::strategies(), pose);
  EXPECT_DOUBLE_EQ(a.robots[1].initial_pose.x, -0.3);
  EXPECT_DOUBLE_EQ(a.robots[1].initial_pose.y, 0.05);
  LoadOptions both;
  both.overrides = {parse_override("robots[1].pose=[-0.3, 0.05, 0]"), parse_override("robots[1].mirror=false")};
  EXPECT_NO_THROW(load_scenario_text(mirrored, "m.yaml", experiments::strategies(), both));
  // mirror: true with an explicit pose in the file itself is still an error.
  LoadOptions in_file;
  in_file.overrides = {parse_override("robots[1].mirror=true")};
  const std::string explicit_pose = mirrored.substr(0, mirrored.find("pose: setpoints")) + "pose: [-0.3, 0.05, 0], mirror: true}" +
                                    mirrored.substr(mirrored.find("mirror: true}") + 13);
  EXPECT_EQ(first_issue(explicit_pose).key, "robots[1].mirror");
}

}  // namespace
}  // namespace lcform
