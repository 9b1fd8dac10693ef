// Suite files: a good one loads with every default filled in; a bad one is
// refused with errors that name the file, the key and the reason, and the
// command then exits with 2 and writes nothing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/compare_families.hpp"
#include "lcform/experiments/compare_suite.hpp"
#include "lcform/experiments/strategies.hpp"

using namespace lcform;
using namespace lcform::experiments;
namespace fs = std::filesystem;

namespace {

const std::string kSuitesDir = std::string(LCFORM_SOURCE_DIR) + "/experiments/suites";

Suite load(const std::string& text) { return load_suite_text(text, "bad.yaml", kSuitesDir, strategies()); }

/// The issues of a suite that must not load.
std::vector<ScenarioIssue> issues_of(const std::string& text) {
  try {
    load(text);
  } catch (const ScenarioError& e) {
    return e.issues();
  }
  ADD_FAILURE() << "the suite loaded";
  return {};
}

bool has_issue(const std::vector<ScenarioIssue>& issues, const std::string& key, ErrorKind kind) {
  for (const ScenarioIssue& i : issues)
    if (i.key == key && i.kind == kind && i.file == "bad.yaml" && !i.reason.empty()) return true;
  return false;
}

std::string dump(const std::vector<ScenarioIssue>& issues) {
  std::string all;
  for (const ScenarioIssue& i : issues) all += i.message() + "\n";
  return all;
}

const std::string kMethods = "methods:\n  - {name: lc, reference: {type: limit_cycle, r_v: 0}}\n";

}  // namespace

TEST(CompareSuite, ShippedSuitesLoad) {
  for (const char* name : {"smoke.yaml", "baselines.yaml"}) {
    const Suite s = load_suite_file(kSuitesDir + "/" + name, strategies());
    EXPECT_EQ(s.families.size(), 4u) << name;
    EXPECT_EQ(s.methods.size(), 3u) << name;
    EXPECT_TRUE(s.reproducible) << name;
  }
  const Suite b = load_suite_file(kSuitesDir + "/baselines.yaml", strategies());
  for (const FamilySpec& f : b.families) EXPECT_GE(f.seeds, 50) << f.name;
}

TEST(CompareSuite, DefaultsAndDifficultyAlias) {
  const Suite s = load(kMethods + "families:\n  - {type: disc_field, seeds: 3, difficulty: 0.4}\n");
  ASSERT_EQ(s.families.size(), 1u);
  EXPECT_EQ(s.families[0].name, "disc_field");
  EXPECT_DOUBLE_EQ(s.families[0].knobs.at("density"), 0.4);
  // Default filled in: 2 r_f, the paper's formation radius r_f = 0.2995 m.
  EXPECT_DOUBLE_EQ(s.families[0].knobs.at("min_gap"), 2.0 * s.formation_radius);
  EXPECT_NEAR(s.formation_radius, 0.2995, 5e-5);
  EXPECT_EQ(s.name, "bad");                                  // from the file name
  EXPECT_NE(s.base_source.find("paper.yaml"), std::string::npos);
}

TEST(CompareSuite, BadKeysAreNamedWithTheirReason) {
  const auto issues = issues_of(
      "name: x\nspeed: 3\n" + kMethods +
      "families:\n"
      "  - {type: disc_feld, seeds: 2}\n"
      "  - {type: corridor, seeds: 0, gap: 1.0}\n"
      "  - {type: u_trap, depth: -1, seeds: 2, colour: red}\n"
      "  - {type: single_obstacle}\n");
  EXPECT_TRUE(has_issue(issues, "speed", ErrorKind::unknown_key)) << dump(issues);
  EXPECT_TRUE(has_issue(issues, "families[0].type", ErrorKind::out_of_range)) << dump(issues);
  EXPECT_TRUE(has_issue(issues, "families[1].seeds", ErrorKind::out_of_range)) << dump(issues);
  EXPECT_TRUE(has_issue(issues, "families[2].depth", ErrorKind::out_of_range)) << dump(issues);
  EXPECT_TRUE(has_issue(issues, "families[2].colour", ErrorKind::unknown_key)) << dump(issues);
  EXPECT_TRUE(has_issue(issues, "families[3].seeds", ErrorKind::missing_key)) << dump(issues);
}

TEST(CompareSuite, BadMethodsAreNamed) {
  const std::string families = "families:\n  - {type: single_obstacle, seeds: 1}\n";
  auto issues = issues_of("methods:\n  - {name: a, reference: {type: teleport}}\n" + families);
  EXPECT_TRUE(has_issue(issues, "methods[0].reference.type", ErrorKind::unknown_strategy)) << dump(issues);
  // An option the generator does not have is found by loading the episode's scenario.
  issues = issues_of("methods:\n  - {name: a, reference: {type: limit_cycle, r_v: -2}}\n" + families);
  EXPECT_TRUE(has_issue(issues, "methods[0].reference.r_v", ErrorKind::out_of_range)) << dump(issues);
  issues = issues_of("methods:\n  - {name: a, reference: {type: limit_cycle}, set: [nonsense]}\n"
                     "  - {name: a, reference: {type: limit_cycle}}\n" + families);
  EXPECT_TRUE(has_issue(issues, "methods[0].set[0]", ErrorKind::syntax)) << dump(issues);
  EXPECT_TRUE(has_issue(issues, "methods[1].name", ErrorKind::infeasible)) << dump(issues);
  issues = issues_of(families);
  EXPECT_TRUE(has_issue(issues, "methods", ErrorKind::missing_key)) << dump(issues);
}

TEST(CompareSuite, TheUsersWorldsAndTheNewKeysAreChecked) {
  // fixed: the files are read (relative to the suite file), one seed each; a
  // missing file, `seeds:`, or a malformed file are errors of the suite.
  auto issues = issues_of(kMethods + "families:\n  - {type: fixed, seeds: 2, scenarios: [../scenarios/paper.yaml, nosuch.yaml]}\n");
  EXPECT_TRUE(has_issue(issues, "families[0].scenarios[1]", ErrorKind::io)) << dump(issues);
  EXPECT_TRUE(has_issue(issues, "families[0].seeds", ErrorKind::infeasible)) << dump(issues);
  issues = issues_of(kMethods + "families:\n  - {type: fixed}\n");
  EXPECT_TRUE(has_issue(issues, "families[0].scenarios", ErrorKind::missing_key)) << dump(issues);
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / "suite-fixed";
  fs::create_directories(dir);
  std::ofstream(dir / "typo.yaml") << "name: typo\nsimulaton: {dt: 0.01}\n";
  issues = issues_of(kMethods + "families:\n  - {type: fixed, scenarios: [" + (dir / "typo.yaml").string() + "]}\n");
  bool named = false;
  for (const ScenarioIssue& i : issues)
    named |= i.key == "families[0].scenarios[0]" && i.reason.find("simulaton") != std::string::npos;
  EXPECT_TRUE(named) << dump(issues);
  // perturbed: offsets are ranged; the base defaults to the suite's.
  issues = issues_of(kMethods + "families:\n  - {type: perturbed, seeds: 2, obstacle_offset: -1, base_scenario: nosuch.yaml}\n");
  EXPECT_TRUE(has_issue(issues, "families[0].obstacle_offset", ErrorKind::out_of_range)) << dump(issues);
  EXPECT_TRUE(has_issue(issues, "families[0].base_scenario", ErrorKind::io)) << dump(issues);
  const Suite ok = load(kMethods + "families:\n  - {type: fixed, scenarios: [../scenarios/paper.yaml, ../scenarios/paper_ccw.yaml]}\n"
                        "  - {type: perturbed, seeds: 3, difficulty: 0.1}\n");
  EXPECT_EQ(ok.families[0].seeds, 2);
  EXPECT_DOUBLE_EQ(ok.families[1].knobs.at("obstacle_offset"), 0.1);
  EXPECT_EQ(ok.families[1].scenario_texts.at(0), ok.base_yaml);
  // The suite keys of the world check and the danger zone.
  issues = issues_of("safety_distance: -0.1\nworld_clearance: x\nworld_redraws: 1.5\n" + kMethods +
                     "families:\n  - {type: single_obstacle, seeds: 1}\n");
  EXPECT_TRUE(has_issue(issues, "safety_distance", ErrorKind::out_of_range)) << dump(issues);
  EXPECT_TRUE(has_issue(issues, "world_clearance", ErrorKind::wrong_type)) << dump(issues);
  EXPECT_TRUE(has_issue(issues, "world_redraws", ErrorKind::wrong_type)) << dump(issues);
  const Suite keys = load("safety_distance: 0.2\nworld_clearance: 0\nworld_redraws: 3\nworld_cell: 0.02\n" + kMethods +
                          "families:\n  - {type: single_obstacle, seeds: 1}\n");
  EXPECT_DOUBLE_EQ(keys.safety_distance, 0.2);
  EXPECT_DOUBLE_EQ(keys.world_clearance, 0.0);
  EXPECT_EQ(keys.world_redraws, 3);
  EXPECT_DOUBLE_EQ(keys.world_cell, 0.02);
}

TEST(CompareSuite, ImpossibleFamiliesAndBadYamlAreRefused) {
  auto issues = issues_of(kMethods + "families:\n  - {type: corridor, seeds: 1, gap: 9}\n");
  EXPECT_TRUE(has_issue(issues, "families[0].gap", ErrorKind::infeasible)) << dump(issues);
  issues = issues_of(kMethods + "families: [\n");
  ASSERT_FALSE(issues.empty());
  EXPECT_EQ(issues[0].kind, ErrorKind::syntax);
  EXPECT_EQ(issues[0].file, "bad.yaml");
  EXPECT_GT(issues[0].line, 0);
}

TEST(CompareSuite, CommandExitsWithTwoAndWritesNothing) {
  const fs::path exe = fs::path(LCFORM_BINARY_DIR) / "lcform";
  if (!fs::exists(exe)) GTEST_SKIP() << "the lcform program is not built at " << exe << " (build the `lcform` target)";
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / "compare-bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream(dir / "bad.yaml") << kMethods << "families:\n  - {type: corridor, seeds: 1, gap: -1}\n";
  }
  const std::string command = exe.string() + " compare " + (dir / "bad.yaml").string() + " --out " +
                              (dir / "out").string() + " > " + (dir / "stderr.txt").string() + " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(fs::exists(dir / "out"));
  std::ifstream err(dir / "stderr.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("bad.yaml"), std::string::npos) << text;
  EXPECT_NE(text.find("families[0].gap"), std::string::npos) << text;
}

// A method's `params:` file (as tuned.yaml, relative to the suite) applies its
// keys to every episode of that method, before its `set:`, and not to others.
TEST(CompareSuite, MethodParamsFileAppliesBeforeSet) {
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / "compare-suite" / "method-params";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tuned.yaml") << "\"leader.tracking.k1\": 3.5\n\"leader.tracking.k2\": 40\n";
  const std::string text = "base_scenario: " + std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml\n" +
                           "methods:\n"
                           "  - {name: tuned, reference: {type: limit_cycle}, params: tuned.yaml, set: [leader.tracking.k2=41]}\n"
                           "  - {name: plain, reference: {type: limit_cycle}}\n"
                           "families:\n  - {type: single_obstacle, seeds: 1}\n";
  const Suite s = load_suite_text(text, (dir / "suite.yaml").string(), dir.string(), strategies());
  ASSERT_EQ(s.methods.size(), 2u);
  EXPECT_EQ(s.methods[0].params, (dir / "tuned.yaml").lexically_normal().string());
  ASSERT_EQ(s.methods[0].sets.size(), 3u);
  EXPECT_EQ(s.methods[0].sets[0].path, "leader.tracking.k1");
  EXPECT_EQ(s.methods[0].sets[0].source, s.methods[0].params);
  const FamilyWorld world = episode_world(s, 0, 0, strategies());
  ASSERT_TRUE(world.valid);
  const Scenario tuned = episode_scenario(s, 0, world, 1, strategies(), "tuned", false);
  const Scenario plain = episode_scenario(s, 1, world, 1, strategies(), "plain", false);
  EXPECT_EQ(std::get<double>(tuned.teams[0].tracking.params.at("k1")), 3.5);
  EXPECT_EQ(std::get<double>(tuned.teams[0].tracking.params.at("k2")), 41.0);  // set: after params:
  EXPECT_EQ(std::get<double>(plain.teams[0].tracking.params.at("k1")), 2.0);
}
