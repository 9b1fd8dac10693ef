// Every file lcform writes reads back with real parsers (issue 9): each CSV
// with Python's csv module in strict mode (every row as wide as its
// header), each JSON with nlohmann and Python's json. Robot names with
// commas, double quotes, outer spaces and non-ASCII letters come back
// exactly, the figures are drawn from them, and nothing downstream breaks.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "../experiments/src/csv_writers.hpp"
#include "cli_helpers.hpp"

namespace lcform {
namespace {

using namespace lcform::test;

// Reads every *.csv under a folder strictly and prints, per file, the
// number of rows and the distinct values of a `robot`, `follower` or
// `leader` column, as JSON; exits 1 on the first malformed file.
const char* kReader = R"PY(
import csv, json, os, sys
root = sys.argv[1]
out = {}
for dirpath, _, files in os.walk(root):
    for name in sorted(files):
        path = os.path.join(dirpath, name)
        rel = os.path.relpath(path, root)
        if name.endswith(".csv"):
            with open(path, newline="", encoding="utf-8") as f:
                rows = list(csv.reader(f, strict=True))
            header = rows[0]
            for i, row in enumerate(rows[1:], 2):
                if len(row) != len(header):
                    print("%s:%d: %d fields, header has %d" % (rel, i, len(row), len(header)))
                    sys.exit(1)
            names = set()
            for col in ("robot", "follower", "leader"):
                if col in header:
                    k = header.index(col)
                    names.update(r[k] for r in rows[1:])
            out[rel] = {"rows": len(rows) - 1, "names": sorted(names)}
        elif name.endswith(".json"):
            with open(path, encoding="utf-8") as f:
                json.load(f)
            out[rel] = {"json": True}
print(json.dumps(out))
)PY";

nlohmann::json read_back(const fs::path& box, const fs::path& dir) {
  std::ofstream(box / "read_back.py") << kReader;
  const fs::path result = box / "read_back.out";
  const std::string command =
      "/usr/bin/python3 '" + (box / "read_back.py").string() + "' '" + dir.string() + "' >'" + result.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  const std::string text = read_text(result);
  EXPECT_EQ(status, 0) << text;
  return nlohmann::json::parse(text, nullptr, false);
}

const std::vector<std::string> kNames = {"lead,er", "say \"hi\"", " spaced ", "ünïcödé-β", "semi;colon'"};

std::string yaml_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string named_scenario() {
  std::string s = "name: names\nsimulation: {dt: 0.01, duration: 15, settling_time: 1}\n"
                  "world:\n  target: [2.0, 0.0]\n  obstacles:\n    - {name: " + yaml_quoted("rock, \"big\"") +
                  ", type: circle, center: [1.0, -2.0], radius: 0.2}\n"
                  "leader:\n  reference: {type: limit_cycle}\n  tracking: {type: kanayama}\nrobots:\n";
  s += "  - {name: " + yaml_quoted(kNames[0]) + ", pose: [0, 0, 0]}\n";
  for (std::size_t i = 1; i < kNames.size(); ++i) s += "  - {name: " + yaml_quoted(kNames[i]) + ", pose: setpoints}\n";
  s += "formation:\n  followers:\n";
  for (std::size_t i = 1; i < kNames.size(); ++i)
    s += "    - {robot: " + yaml_quoted(kNames[i]) + ", leaders: [" + yaml_quoted(kNames[i - 1]) +
         "], law: {type: separation_bearing, l: 0.25, psi_deg: 180}}\n";
  return s;
}

TEST(OutputReadback, RunFilesWithAwkwardNamesReadBack) {
  const fs::path box = sandbox("readback_run");
  make_decoy(box / "decoy");
  const std::uint64_t decoy = tree_checksum(box / "decoy");
  std::ofstream(box / "names.yaml") << named_scenario();
  // With the figures: the plot script reads the same CSV files.
  const CommandResult r = run_lcform("run names.yaml --out run -q", box);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(box / "run" / "paths.png"));
  const nlohmann::json files = read_back(box, box / "run");
  ASSERT_FALSE(files.is_discarded());
  const std::set<std::string> expected(kNames.begin(), kNames.end());
  for (const char* csv : {"trajectory.csv", "formation.csv"}) {
    SCOPED_TRACE(csv);
    ASSERT_TRUE(files.contains(csv));
    EXPECT_GT(files[csv]["rows"].get<int>(), 100);
    const std::vector<std::string> names = files[csv]["names"];
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()), expected);
  }
  EXPECT_TRUE(files.contains("leader.csv"));
  EXPECT_TRUE(files["summary.json"]["json"].get<bool>());
  // nlohmann reads summary.json and the manifest too, with the names intact.
  const nlohmann::json summary = nlohmann::json::parse(read_text(box / "run" / "summary.json"));
  std::set<std::string> names;
  for (const auto& robot : summary["robots"]) names.insert(robot["name"].get<std::string>());
  EXPECT_EQ(names, expected);
  EXPECT_EQ(summary["world"]["obstacles"][0]["name"], "rock, \"big\"");
  EXPECT_TRUE(nlohmann::json::parse(read_text(box / "run" / ".lcform-manifest.json")).is_object());
  // The resolved scenario reloads with the same names.
  const CommandResult again = run_lcform("validate run/scenario.resolved.yaml", box);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(tree_checksum(box / "decoy"), decoy);
}

TEST(OutputReadback, CompareAndTuneFilesReadBack) {
  const fs::path box = sandbox("readback_compare_tune");
  std::ofstream(box / "tiny_suite.yaml")
      << "name: tiny\nseed: 3\nbase_scenario: " << (fs::path(LCFORM_SOURCE_DIR) / "experiments/scenarios/paper.yaml").string()
      << "\nset: [simulation.duration=40]\nplot_seeds: 1\n"
         "methods:\n  - {name: limit_cycle, reference: {type: limit_cycle, r_v: 0}}\n"
         "families:\n  - {type: single_obstacle, seeds: 2}\n";
  const CommandResult c = run_lcform("compare tiny_suite.yaml --out cmp -q --no-plots", box);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const nlohmann::json cf = read_back(box, box / "cmp");
  ASSERT_FALSE(cf.is_discarded());
  EXPECT_EQ(cf["results.csv"]["rows"].get<int>(), 2);
  const std::string paper = (fs::path(LCFORM_SOURCE_DIR) / "experiments/scenarios/paper.yaml").string();
  std::ofstream(box / "tiny_tune.yaml")
      << "name: tiny\nseed: 1\nbackend: {type: nlopt, algorithm: bobyqa, max_evaluations: 6}\n"
         "parameters:\n  - {key: formation.k_l, min: 0.5, max: 8}\n"
         "train: {scenarios: ['" << paper << "'], set: [simulation.duration=3]}\n"
         "test: {scenarios: ['" << paper << "'], set: [simulation.duration=3]}\n"
         "cost: {tracking: 1, formation: 1}\n";
  const CommandResult t = run_lcform("tune tiny_tune.yaml --out tuned -q --no-plots", box);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const nlohmann::json tf = read_back(box, box / "tuned");
  ASSERT_FALSE(tf.is_discarded());
  EXPECT_GT(tf["history.csv"]["rows"].get<int>(), 0);
  EXPECT_TRUE(tf["report.json"]["json"].get<bool>());
}

/// A strict RFC 4180 reader of one record (for the writer's own field rule).
std::vector<std::string> parse_record(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"' && fields.back().empty()) {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

TEST(OutputReadback, CsvFieldsQuoteByTheFormatsRules) {
  for (const std::string& s : std::vector<std::string>{"plain", "a,b", "say \"hi\"", " x", "x ", "line\nbreak",
                                                       "cr\rhere", "", "\"", ",,", std::string("nul\0byte", 8)}) {
    SCOPED_TRACE(s);
    const std::string field = experiments::csv_field(s);
    const std::vector<std::string> back = parse_record(field + "," + field);
    ASSERT_EQ(back.size(), 2u) << field;
    EXPECT_EQ(back[0], s);
    EXPECT_EQ(back[1], s);
  }
  EXPECT_EQ(experiments::csv_field("plain"), "plain");
  EXPECT_EQ(experiments::csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(experiments::csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
}

}  // namespace
}  // namespace lcform
