// Bad tuning files get a clear error naming the file, the key and the kind,
// and `lcform tune` then exits with 2 and writes nothing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/tuning_problem.hpp"

namespace lcform::tuning {
namespace {

const std::string kGood =
    "name: t\n"
    "parameters:\n  - {key: formation.k_l, min: 0.5, max: 8}\n"
    "train: {family: {base: ../scenarios/paper.yaml, seeds: [1]}, set: [simulation.duration=2]}\n"
    "test: {family: {base: ../scenarios/paper.yaml, seeds: [2]}, set: [simulation.duration=2]}\n"
    "cost: {tracking: 1, formation: 1}\n";

ScenarioIssue first_issue(const std::string& text) {
  try {
    const TuningSpec spec = load_tuning_text(text, "bad.yaml", std::string(LCFORM_SOURCE_DIR) + "/experiments/tuning");
    build_problem(spec, experiments::strategies());
  } catch (const ScenarioError& e) {
    return e.issues().front();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(TuningErrors, GoodFileLoads) {
  const TuningSpec spec = load_tuning_text(kGood, "good.yaml", std::string(LCFORM_SOURCE_DIR) + "/experiments/tuning");
  const TuningProblem p = build_problem(spec, experiments::strategies());
  EXPECT_EQ(p.parameters.size(), 1u);
  EXPECT_DOUBLE_EQ(p.parameters[0].initial, 2.0);  // paper.yaml's k_l
}

TEST(TuningErrors, EachProblemNamesFileKeyAndKind) {
  struct Case {
    std::string text, key;
    ErrorKind kind;
  };
  const std::vector<Case> cases = {
      {replaced(kGood, "name: t", "name: t\nbakend: {type: ceres}"), "bakend", ErrorKind::unknown_key},
      {replaced(kGood, ", max: 8}", "}"), "parameters[0].max", ErrorKind::missing_key},
      {replaced(kGood, "min: 0.5, max: 8", "min: 8, max: 0.5"), "parameters[0]", ErrorKind::out_of_range},
      {replaced(kGood, "formation.k_l", "leader.tracking.k9"), "parameters[0].key", ErrorKind::unknown_key},
      {replaced(kGood, "name: t", "name: t\nbackend: {type: gradient_descent}"), "backend", ErrorKind::out_of_range},
      {replaced(kGood, "seeds: [2]", "seeds: [1]"), "test.family.seeds", ErrorKind::infeasible},
      {replaced(kGood, "cost: {tracking: 1, formation: 1}", "cost: {tracking: 0, formation: 0}"), "cost", ErrorKind::out_of_range},
      {replaced(kGood, "paper.yaml, seeds: [1]", "nowhere.yaml, seeds: [1]"), "train.family.base", ErrorKind::io},
      {replaced(kGood, "cost: {tracking: 1", "cost: {tracking: x"), "cost.tracking", ErrorKind::wrong_type},
  };
  for (const Case& c : cases) {
    const ScenarioIssue i = first_issue(c.text);
    EXPECT_EQ(i.file, "bad.yaml") << i.message();
    EXPECT_EQ(i.key, c.key) << i.message();
    EXPECT_EQ(i.kind, c.kind) << i.message();
    EXPECT_FALSE(i.reason.empty());
  }
}

TEST(TuningErrors, CommandExitsWithTwoAndWritesNothing) {
  const std::filesystem::path exe = std::filesystem::path(LCFORM_BINARY_DIR) / "lcform";
  if (!std::filesystem::exists(exe)) GTEST_SKIP() << "lcform not built";
  const auto dir = std::filesystem::temp_directory_path() / ("lcform_tune_bad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "bad.yaml";
  std::ofstream(file) << replaced(kGood, ", max: 8}", "}");
  const std::string command = exe.string() + " tune " + file.string() + " --out " + (dir / "out").string() + " -q 2>/dev/null";
  const int status = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lcform::tuning
