// Bad scenarios are rejected before the run, each with an issue naming the
// file, the key and the kind of error (the wording is free to change).
#include <gtest/gtest.h>

#include <string>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

const char* kValid = R"(name: small
simulation: {dt: 0.01, duration: 30}
world:
  target: [4.0, 0.0]
  obstacles:
    - {type: circle, center: [2.0, -0.2], radius: 0.2}
robots:
  - {name: r1, pose: [0, 0, 0]}
  - {name: r2, pose: setpoints}
leader:
  reference: {type: limit_cycle, r_v: 0.8}
  tracking: {type: kanayama}
formation:
  followers:
    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Loads `text` as "bad.yaml" and returns the first issue (failing if it loads).
ScenarioIssue first_issue(const std::string& text, const LoadOptions& options = {}) {
  try {
    load_scenario_text(text, "bad.yaml", experiments::strategies(), options);
  } catch (const ScenarioError& e) {
    EXPECT_FALSE(e.issues().empty());
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos);
    return e.issues().front();
  }
  ADD_FAILURE() << "scenario was accepted:\n" << text;
  return {};
}

void expect_issue(const ScenarioIssue& issue, const std::string& key, ErrorKind kind) {
  EXPECT_NE(issue.file.find("bad.yaml"), std::string::npos) << issue.message();
  EXPECT_EQ(issue.key, key) << issue.message();
  EXPECT_EQ(issue.kind, kind) << issue.message();
  EXPECT_FALSE(issue.reason.empty());
}

TEST(ScenarioErrors, TheBaseScenarioIsValid) {
  const Scenario s = load_scenario_text(kValid, "good.yaml", experiments::strategies());
  EXPECT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.teams[0].followers.size(), 1u);
  EXPECT_EQ(s.teams[0].reference.type, "limit_cycle");
}

TEST(ScenarioErrors, MalformedYaml) {
  const ScenarioIssue issue = first_issue(replaced(kValid, "target: [4.0, 0.0]", "target: [4.0, 0.0"));
  EXPECT_EQ(issue.file, "bad.yaml");
  EXPECT_EQ(issue.kind, ErrorKind::syntax);
  EXPECT_GT(issue.line, 0);
}

TEST(ScenarioErrors, UnknownTopLevelKeySuggestsTheNearest) {
  const ScenarioIssue issue = first_issue(replaced(kValid, "simulation:", "simulaton:"));
  expect_issue(issue, "simulaton", ErrorKind::unknown_key);
  EXPECT_NE(issue.reason.find("simulation"), std::string::npos);
  EXPECT_EQ(issue.line, 2);
}

TEST(ScenarioErrors, UnknownStrategyOption) {
  expect_issue(first_issue(replaced(kValid, "{type: kanayama}", "{type: kanayama, k4: 1}")), "leader.tracking.k4",
               ErrorKind::unknown_key);
}

TEST(ScenarioErrors, WrongType) {
  expect_issue(first_issue(replaced(kValid, "dt: 0.01", "dt: fast")), "simulation.dt", ErrorKind::wrong_type);
  expect_issue(first_issue(replaced(kValid, "target: [4.0, 0.0]", "target: 4.0")), "world.target", ErrorKind::wrong_type);
  expect_issue(first_issue(replaced(kValid, "r_v: 0.8", "r_v: [0.8]")), "leader.reference.r_v", ErrorKind::wrong_type);
}

TEST(ScenarioErrors, MissingKeys) {
  expect_issue(first_issue(replaced(kValid, "{name: r1, pose: [0, 0, 0]}", "{name: r1}")), "robots[0].pose",
               ErrorKind::missing_key);
  expect_issue(first_issue(replaced(kValid, ", radius: 0.2}", "}")), "world.obstacles[0].radius", ErrorKind::missing_key);
  expect_issue(first_issue(replaced(kValid, "  tracking: {type: kanayama}\n", "")), "leader.tracking",
               ErrorKind::missing_key);
}

TEST(ScenarioErrors, OutOfRange) {
  expect_issue(first_issue(replaced(kValid, "radius: 0.2", "radius: -0.2")), "world.obstacles[0].radius",
               ErrorKind::out_of_range);
  expect_issue(first_issue(replaced(kValid, "dt: 0.01", "dt: 0")), "simulation.dt", ErrorKind::out_of_range);
  expect_issue(first_issue(replaced(kValid, "dt: 0.01", "dt: .nan")), "simulation.dt", ErrorKind::out_of_range);
  expect_issue(first_issue(replaced(kValid, "{type: kanayama}", "{type: kanayama, k2: -25}")), "leader.tracking.k2",
               ErrorKind::out_of_range);
}

TEST(ScenarioErrors, UnknownStrategyName) {
  const ScenarioIssue issue = first_issue(replaced(kValid, "type: limit_cycle", "type: limit_cycles"));
  expect_issue(issue, "leader.reference.type", ErrorKind::unknown_strategy);
  EXPECT_NE(issue.reason.find("limit_cycle"), std::string::npos);
  expect_issue(first_issue(replaced(kValid, "type: separation_bearing", "type: bearing_only")),
               "formation.followers[0].law.type", ErrorKind::unknown_strategy);
}

TEST(ScenarioErrors, PhysicallyImpossible) {
  // A robot starting inside the obstacle.
  expect_issue(first_issue(replaced(kValid, "pose: [0, 0, 0]", "pose: [2.0, -0.2, 0]")), "robots[0].pose",
               ErrorKind::infeasible);
  // The target inside the obstacle.
  expect_issue(first_issue(replaced(kValid, "target: [4.0, 0.0]", "target: [2.0, -0.1]")), "world.target",
               ErrorKind::infeasible);
  // A follower whose leader does not come before it.
  expect_issue(first_issue(replaced(kValid, "leaders: [r1]", "leaders: [r2]")), "formation.followers[0].leaders",
               ErrorKind::infeasible);
  // A leader that is not a robot.
  expect_issue(first_issue(replaced(kValid, "leaders: [r1]", "leaders: [r9]")), "formation.followers[0].leaders[0]",
               ErrorKind::infeasible);
}

TEST(ScenarioErrors, SetOverridesGetTheSameChecksAndSaySo) {
  LoadOptions options;
  options.overrides.push_back(parse_override("simulation.dt=-1"));
  const ScenarioIssue issue = first_issue(kValid, options);
  EXPECT_EQ(issue.key, "simulation.dt");
  EXPECT_EQ(issue.kind, ErrorKind::out_of_range);
  EXPECT_NE(issue.file.find("--set"), std::string::npos);

  LoadOptions unknown;
  unknown.overrides.push_back(parse_override("leader.tracking.gain=3"));
  expect_issue(first_issue(kValid, unknown), "leader.tracking.gain", ErrorKind::unknown_key);

  EXPECT_THROW(parse_override("simulation.dt"), ScenarioError);
  EXPECT_THROW(parse_override("robots[x y].pose=[0,0,0]"), ScenarioError);
  EXPECT_THROW(parse_override("robots[99999999999999999999].pose=[0,0,0]"), ScenarioError);
  LoadOptions no_such_name;
  no_such_name.overrides.push_back(parse_override("robots[r9].radius=0.06"));
  EXPECT_THROW(load_scenario_text(kValid, "bad.yaml", experiments::strategies(), no_such_name), ScenarioError);
  LoadOptions past_end;
  past_end.overrides.push_back(parse_override("robots[5].pose=[0,0,0]"));
  EXPECT_THROW(load_scenario_text(kValid, "bad.yaml", experiments::strategies(), past_end), ScenarioError);
}

TEST(ScenarioErrors, EveryIssueIsReportedAtOnce) {
  std::string text = replaced(kValid, "dt: 0.01", "dt: -1");
  text = replaced(text, "radius: 0.2", "radius: zero");
  try {
    load_scenario_text(text, "bad.yaml", experiments::strategies());
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    ASSERT_GE(e.issues().size(), 2u);
    EXPECT_EQ(e.issues()[0].key, "simulation.dt");
    EXPECT_EQ(e.issues()[1].key, "world.obstacles[0].radius");
  }
}

}  // namespace
}  // namespace lcform
