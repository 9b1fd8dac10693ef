// The one YAML reader (core/include/lcform/core/yaml_reader.hpp), read
// strictly: whole numbers for seeds, plain numbers for numbers, one
// document, no duplicate keys, regular files of a bounded size; and a dump
// that keeps quoted text quoted (issue 9).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "lcform/core/scenario_io.hpp"
#include "lcform/core/yaml_reader.hpp"

namespace lcform {
namespace {

namespace fs = std::filesystem;

TEST(YamlReader, SeedsAreDecimalWholeNumbersUpToTwoToTheSixtyFourMinusOne) {
  EXPECT_EQ(parse_uint64("0"), 0u);
  EXPECT_EQ(parse_uint64("18446744073709551615"), 18446744073709551615ull);
  EXPECT_EQ(parse_uint64("007"), 7u);
  for (const char* bad : {"", "-1", "+1", "18446744073709551616", "99999999999999999999999", "1e3", "1.0", " 1",
                          "0x10", "1_000", "nan"})
    EXPECT_FALSE(parse_uint64(bad)) << bad;
}

/// The first issue of reading `yaml` as a number with the reader.
std::optional<ScenarioIssue> number_issue(const std::string& yaml, double* value = nullptr) {
  YamlReader r("n.yaml");
  const YAML::Node n = parse_yaml("v: " + yaml, "n.yaml")["v"];
  const auto v = r.number(n, "v", Range::any());
  if (v && value != nullptr) *value = *v;
  if (r.ok()) return std::nullopt;
  return r.issues().front();
}

TEST(YamlReader, NumbersArePlainNumbers) {
  double v = 0.0;
  for (const auto& [text, expected] : std::vector<std::pair<std::string, double>>{
           {"0.01", 0.01}, {"-2", -2.0}, {"+3.5", 3.5}, {"1e-3", 1e-3}, {".5", 0.5}, {"5.", 5.0}, {"1E2", 100.0},
           {"!!float 2.5", 2.5}, {"!!int 4", 4.0}}) {
    EXPECT_FALSE(number_issue(text, &v)) << text;
    EXPECT_DOUBLE_EQ(v, expected) << text;
  }
  for (const char* quoted : {"\".01\"", "'2'", "!!str 0.01", "\"1e3\""}) {
    const auto i = number_issue(quoted);
    ASSERT_TRUE(i) << quoted;
    EXPECT_EQ(i->kind, ErrorKind::wrong_type) << quoted;
    EXPECT_NE(i->reason.find("write the number plainly"), std::string::npos) << i->reason;
  }
  for (const char* text : {"abc", "1.2.3", "0x10", "1,5", "[1]", "{a: 1}", "~", "inf", "nan", "1e"}) {
    const auto i = number_issue(text);
    ASSERT_TRUE(i) << text;
    EXPECT_EQ(i->kind, ErrorKind::wrong_type) << text;
  }
  for (const char* text : {".inf", "-.inf", ".nan", "1e999", "-1e999"}) {
    const auto i = number_issue(text);
    ASSERT_TRUE(i) << text;
    EXPECT_EQ(i->kind, ErrorKind::out_of_range) << text << ": " << i->reason;
  }
  EXPECT_NE(number_issue("1e999")->reason.find("beyond the range of a double"), std::string::npos);
}

ScenarioIssue parse_issue(const std::string& text) {
  try {
    parse_yaml(text, "p.yaml");
  } catch (const ScenarioError& e) {
    return e.issues().front();
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

TEST(YamlReader, OneDocumentAndEveryKeyOnce) {
  EXPECT_NO_THROW(parse_yaml("a: 1\nb: {c: 2}\n", "p.yaml"));
  EXPECT_TRUE(parse_yaml("", "p.yaml").IsNull());
  EXPECT_TRUE(parse_yaml("# only a comment\n", "p.yaml").IsNull());
  ScenarioIssue i = parse_issue("a: 1\nb: {c: 2, c: 3}\n");
  EXPECT_EQ(i.key, "b.c");
  EXPECT_EQ(i.line, 2);
  EXPECT_NE(i.reason.find("given twice"), std::string::npos);
  i = parse_issue("list:\n  - {x: 1}\n  - {x: 1, x: 2}\n");
  EXPECT_EQ(i.key, "list[1].x");
  i = parse_issue("a: 1\n---\nb: 2\n");
  EXPECT_EQ(i.kind, ErrorKind::syntax);
  EXPECT_EQ(i.line, 2);  // the second document's marker
  EXPECT_NE(i.reason.find("more than one YAML document"), std::string::npos);
  i = parse_issue("a: [1, 2\n");
  EXPECT_EQ(i.kind, ErrorKind::syntax);
  // Deep nesting is yaml-cpp's own error, not a stack overflow.
  EXPECT_EQ(parse_issue(std::string(5000, '[') + std::string(5000, ']')).kind, ErrorKind::syntax);
}

// Found by fuzz_overrides: yaml-cpp 0.7's LoadAll loops forever, allocating,
// on a stray ',' at the top level (e.g. --set 'pose=,0[0.5,1.57]'); the
// reader parses the first document and counts the others apart.
TEST(YamlReader, AStrayCommaNeitherHangsNorPasses) {
  for (const char* text : {",", ",0[0.5,1.57]", ",[1]", "---\n,\n"}) {
    SCOPED_TRACE(text);
    try {  // a null document or a syntax error; never a hang, never a map
      EXPECT_FALSE(parse_yaml(text, "comma.yaml").IsMap());
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.issues().front().kind, ErrorKind::syntax);
    }
  }
  LoadOptions o;
  o.overrides = {parse_override("robots[0].pose=,0[0.5,1.57]")};
  try {
    load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml", StrategyRegistry{}, o);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_FALSE(e.issues().empty());
  }
  // Document markers alone are not a second document.
  EXPECT_NO_THROW(parse_yaml("---\na: 1\n...\n", "markers.yaml"));
}

TEST(YamlReader, AFileWithTooManyItemsIsRefusedBeforeItIsParsed) {
  std::string text = "a: [";
  text.reserve(2 * kMaxYamlItems + 8);
  for (std::uint64_t i = 0; i < kMaxYamlItems; ++i) text += "0,";
  text += "0]\n";
  const ScenarioIssue i = parse_issue(text);
  EXPECT_EQ(i.kind, ErrorKind::out_of_range);
  EXPECT_NE(i.reason.find("YAML items"), std::string::npos) << i.reason;
}

TEST(YamlReader, DumpKeepsQuotedTextQuoted) {
  const YAML::Node n = parse_yaml("a: \"0.5\"\nb: 0.5\nc: !!str 7\nd: [x, 'y']\ne: ~\n", "p.yaml");
  const YAML::Node back = parse_yaml(dump_yaml(n), "back.yaml");
  YamlReader r("back.yaml");
  EXPECT_FALSE(r.number(back["a"], "a", Range::any()));
  EXPECT_TRUE(r.number(back["b"], "b", Range::any()));
  EXPECT_FALSE(r.number(back["c"], "c", Range::any()));
  EXPECT_EQ(back["d"][1].Scalar(), "y");
  EXPECT_TRUE(back["e"].IsNull());
  EXPECT_EQ(parse_yaml(dump_yaml(n, true), "flow.yaml")["a"].Tag(), "!");
}

TEST(YamlReader, OnlyRegularFilesOfABoundedSizeAreRead) {
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / "yaml_reader";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "ok.yaml") << "a: 1\n";
  EXPECT_EQ(read_input_file((dir / "ok.yaml").string()), "a: 1\n");
  EXPECT_EQ(input_file_problem((dir / "ok.yaml").string()), "");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
  { std::ofstream(dir / "big.yaml") << "a: 1\n"; }
  fs::resize_file(dir / "big.yaml", kMaxInputFileBytes + 1);
  const std::vector<std::pair<fs::path, std::string>> bad = {{dir, "is a directory"},
                                                             {dir / "missing.yaml", "does not exist"},
                                                             {"/dev/zero", "is a device"},
                                                             {dir / "fifo", "is a pipe"},
                                                             {dir / "big.yaml", "larger than the 128.0 MiB"}};
  for (const auto& [path, why] : bad) {
    SCOPED_TRACE(path.string());
    EXPECT_NE(input_file_problem(path.string()).find(why), std::string::npos) << input_file_problem(path.string());
    try {
      read_input_file(path.string());
      ADD_FAILURE() << "read";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.issues().front().kind, ErrorKind::io);
      EXPECT_EQ(e.issues().front().file, path.string());
      EXPECT_NE(e.issues().front().reason.find(why), std::string::npos) << e.what();
    }
  }
  // A symbolic link to a regular file is read through.
  fs::create_symlink(dir / "ok.yaml", dir / "link.yaml");
  EXPECT_EQ(read_input_file((dir / "link.yaml").string()), "a: 1\n");
}

TEST(YamlReader, NamesThatBecomePathsAreSafe) {
  for (const char* ok : {"paper", "paper_ccw", "baselines-2", "run.v1", "a+b", "X9"})
    EXPECT_EQ(path_name_problem(ok), "") << ok;
  for (const char* bad : {"", ".", "..", "../victim", "a/b", "-rf", ".hidden", "with space", "semi;colon", "a\\b",
                          "ünï"})
    EXPECT_NE(path_name_problem(bad), "") << bad;
  EXPECT_NE(path_name_problem(std::string(101, 'a')), "");
}

TEST(YamlReader, OverrideIndicesBeyondALongAreErrorsNotExceptions) {
  for (const char* text : {"robots[99999999999999999999].pose=[0,0,0]", "robots[1000000001].name=x",
                           "robots[18446744073709551616]=1"}) {
    try {
      parse_override(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.issues().front().kind, ErrorKind::out_of_range) << e.what();
      EXPECT_NE(e.issues().front().reason.find("too large"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(parse_override("robots[1000000000].name=x"));
  // A value that is two documents is an error too.
  YAML::Node root = parse_yaml("a: 1\n", "r.yaml");
  EXPECT_THROW(apply_overrides(root, {Override{"a", "1\n---\n2"}}, "r.yaml"), ScenarioError);
}

TEST(YamlReader, EveryReaderSuggestsTheKeyItMeant) {
  YamlReader r("s.yaml");
  const YAML::Node n = parse_yaml("familes: []\n", "s.yaml");
  r.check_map(n, "", {"families", "methods"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.issues().front().reason.find("did you mean 'families'"), std::string::npos);
  EXPECT_EQ(r.issues().front().line, 1);
  EXPECT_EQ(r.issues().front().column, 1);
}

}  // namespace
}  // namespace lcform
