// Bad scenarios are rejected before the run, each with an issue naming the
// file, the key and the kind of error (the wording is free to change).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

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

// Start poses and set-points whose footprints touch are refused like overlaps
// (a clearance of at most kTouchingClearance = 1e-9 m); a clearance below the
// safety margin kSafetyMargin = 0.05 m loads with a warning naming both
// robots and the clearance (docs/equations.md 4.8).
std::string with_r2_at(const std::string& x) {
  return replaced(replaced(kValid, "{name: r2, pose: setpoints}", "{name: r2, pose: [" + x + ", 0, 0]}"), "psi_deg: 180",
                  "psi_deg: 0");
}

TEST(ScenarioErrors, FootprintsThatTouchAreRefusedLikeOverlaps) {
  // r2's centre one rounding step beyond r1's footprint plus its own: a
  // clearance of 1.4e-17 m, which a check of "centres strictly within the sum
  // of the radii" lets through and whose run collides at once.
  const double x = 0.10000000000000002;
  ASSERT_GT(std::hypot(x, 0.0) - (0.05 + 0.05), 0.0);
  ASSERT_LT(std::hypot(x, 0.0) - (0.05 + 0.05), 1e-16);
  const ScenarioIssue touching = first_issue(with_r2_at("0.10000000000000002"));
  expect_issue(touching, "robots[1].pose", ErrorKind::infeasible);
  EXPECT_NE(touching.reason.find("'r2'"), std::string::npos) << touching.reason;
  EXPECT_NE(touching.reason.find("'r1'"), std::string::npos) << touching.reason;
  EXPECT_NE(touching.reason.find("clearance 1.388e-17 m"), std::string::npos) << touching.reason;
  // Exactly at the sum, and at the tolerance's edge: refused too.
  expect_issue(first_issue(with_r2_at("0.1")), "robots[1].pose", ErrorKind::infeasible);
  expect_issue(first_issue(with_r2_at("0.1000000009")), "robots[1].pose", ErrorKind::infeasible);
  // A footprint placed on its set-points against its leader's: the set-point is named.
  const ScenarioIssue placed = first_issue(replaced(kValid, "l: 0.2, psi_deg: 180", "l: 0.05, psi_deg: 180"));
  expect_issue(placed, "formation.followers[0].law", ErrorKind::infeasible);
}

TEST(ScenarioErrors, AStartCloserThanTheSafetyMarginIsWarned) {
  std::vector<ScenarioIssue> warnings;
  LoadOptions o;
  o.warnings = &warnings;
  // Just clear of touching (2e-9 m), and 0.03 m: both load, each with one warning.
  for (const char* x : {"0.100000002", "0.13"}) {
    warnings.clear();
    EXPECT_NO_THROW(load_scenario_text(with_r2_at(x), "close.yaml", experiments::strategies(), o)) << x;
    ASSERT_EQ(warnings.size(), 1u) << x;
    const ScenarioIssue& w = warnings[0];
    EXPECT_EQ(w.key, "robots[1].pose") << w.message();
    EXPECT_NE(w.reason.find("robots 'r2' and 'r1'"), std::string::npos) << w.reason;
    EXPECT_NE(w.reason.find("safety margin 0.05 m"), std::string::npos) << w.reason;
  }
  EXPECT_NE(warnings[0].reason.find("start 0.03 m apart"), std::string::npos) << warnings[0].reason;
  // Placed on set-points 0.02 m clear of its leader (head 0.07 m behind r1's
  // centre, its own centre 0.05 m further): the set-point's key.
  warnings.clear();
  EXPECT_NO_THROW(load_scenario_text(replaced(kValid, "l: 0.2, psi_deg: 180", "l: 0.07, psi_deg: 180"), "close.yaml",
                                     experiments::strategies(), o));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].key, "formation.followers[0].law") << warnings[0].message();
  EXPECT_NE(warnings[0].reason.find("start 0.02 m apart"), std::string::npos) << warnings[0].reason;
  // Clear by more than the safety margin: no warning.
  for (const char* x : {"0.16", "0.5"}) {
    warnings.clear();
    load_scenario_text(with_r2_at(x), "clear.yaml", experiments::strategies(), o);
    EXPECT_TRUE(warnings.empty()) << x << ": " << warnings.front().message();
  }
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
