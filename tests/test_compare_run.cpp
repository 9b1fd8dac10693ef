// Running a suite: the results do not depend on the number of workers, and
// benchmark.log is read by OMPL's own ompl_benchmark_statistics into an
// SQLite database that holds every run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/strategies.hpp"

using namespace lcform;
using namespace lcform::experiments;
namespace fs = std::filesystem;

namespace {

const std::string kSuitesDir = std::string(LCFORM_SOURCE_DIR) + "/experiments/suites";

/// The smoke suite (three methods, four families) with one or two seeds, short runs.
Suite small_suite(int seeds) {
  SuiteLoadOptions o;
  o.seeds = seeds;
  o.scenario_overrides.push_back(parse_override("simulation.duration=45"));
  return load_suite_file(kSuitesDir + "/smoke.yaml", strategies(), o);
}

/// results.csv without the timing columns.
std::string without_timing(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream row(line);
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    if (keep.empty()) {
      for (const std::string& c : cells) {
        const auto& t = timing_columns();
        keep.push_back(std::find(t.begin(), t.end(), c) == t.end());
      }
    }
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i >= keep.size() || keep[i]) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

fs::path test_dir(const std::string& name) {
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(CompareRun, ResultsDoNotDependOnJobs) {
  const Suite suite = small_suite(2);
  const SuiteResults one = run_suite(suite, strategies(), 1);
  const SuiteResults two = run_suite(suite, strategies(), 2);
  const SuiteResults three = run_suite(suite, strategies(), 3);
  ASSERT_EQ(one.episodes.size(), 3u * 4u * 2u);
  EXPECT_EQ(two.jobs, 2);
  const std::string a = without_timing(results_csv(suite, one));
  EXPECT_EQ(a, without_timing(results_csv(suite, two)));
  EXPECT_EQ(a, without_timing(results_csv(suite, three)));
  // The other outputs too (report.md up to its section on the timing columns).
  EXPECT_EQ(stats_csv(suite, one), stats_csv(suite, three));
  EXPECT_EQ(tables_tex(suite, one), tables_tex(suite, three));
  EXPECT_EQ(formation_errors_csv(suite, one), formation_errors_csv(suite, three));
  const std::string report = report_markdown(suite, one);
  const auto timing = report.find("## Compute time");
  ASSERT_NE(timing, std::string::npos);
  EXPECT_EQ(report.substr(0, timing), report_markdown(suite, three).substr(0, timing));
  const auto failures = report.find("## Failures");
  EXPECT_EQ(report.substr(failures), report_markdown(suite, three).substr(report_markdown(suite, three).find("## Failures")));
  for (std::size_t i = 0; i < one.episodes.size(); ++i) {
    EXPECT_EQ(one.episodes[i].path.size(), two.episodes[i].path.size());
    EXPECT_NE(one.episodes[i].status, RunStatus::invalid) << one.episodes[i].reason;
  }
  // Order: method, family, seed index.
  EXPECT_EQ(one.episodes[0].method, 0);
  EXPECT_EQ(one.episodes[1].seed_index, 1);
  EXPECT_EQ(one.episodes.back().method, 2);
  // Every method ran on the same seeds of a family.
  EXPECT_EQ(one.episodes[0].seed, one.episodes[8].seed);
}

TEST(CompareRun, WritesEveryOutput) {
  const Suite suite = small_suite(1);
  const SuiteResults r = run_suite(suite, strategies(), 2);
  const fs::path dir = test_dir("compare-outputs") / "smoke";
  write_compare(dir, suite, r, CompareWriteOptions{false});
  for (const char* f : {"results.csv", "formation_errors.csv", "stats.csv", "report.md", "tables.tex", "benchmark.log",
                        "paths/corridor_0.world.json", "paths/u_trap_0_ompl_path.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const std::string report = read_text(dir / "report.md");
  EXPECT_NE(report.find("95% interval"), std::string::npos);
  EXPECT_NE(report.find("## Paired tests"), std::string::npos);
  EXPECT_NE(report.find("Holm"), std::string::npos);
  // A pure function of the results: no wall time or worker count.
  EXPECT_EQ(report.find("worker"), std::string::npos);
  // One header and one row per episode.
  const std::string csv = read_text(dir / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 12);
  // formation_errors.csv: one row per episode that ran and constraint (the paper's preset has 4).
  int ran = 0;
  for (const EpisodeResult& e : r.episodes) ran += e.ran() ? 1 : 0;
  const std::string fe = read_text(dir / "formation_errors.csv");
  EXPECT_EQ(std::count(fe.begin(), fe.end(), '\n'), 1 + 4 * ran);
  EXPECT_EQ(fe.substr(0, fe.find('\n')),
            "method,family,seed_index,follower,leader,kind,setpoint,setpoint_unit,rms_error,max_error,final_error,error_unit");
  // stats.csv: the documented columns, McNemar and Wilcoxon rows for every family and pair.
  const std::string stats = read_text(dir / "stats.csv");
  EXPECT_EQ(stats.rfind("family,metric,method_a,method_b,n,test,statistic,p_value,p_holm,", 0), 0u);
  EXPECT_NE(stats.find("corridor,reached,limit_cycle,potential_field,1,mcnemar,"), std::string::npos);
  EXPECT_NE(stats.find("u_trap,path_length_m,"), std::string::npos);
  // tables.tex: booktabs, every environment closed, every row as wide as its header.
  const std::string tex = read_text(dir / "tables.tex");
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto p = tex.find(what); p != std::string::npos; p = tex.find(what, p + 1)) ++n;
    return n;
  };
  EXPECT_GT(count("\\toprule"), 0u);
  EXPECT_EQ(count("\\toprule"), count("\\bottomrule"));
  EXPECT_EQ(count("\\begin{tabular}"), count("\\end{tabular}"));
  EXPECT_EQ(count("\\begin{table}"), count("\\end{table}"));
  std::istringstream lines(tex);
  std::string line;
  std::size_t columns = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("\\begin{tabular}{", 0) == 0) columns = line.size() - std::string("\\begin{tabular}{}").size();
    if (line.size() >= 2 && line.substr(line.size() - 2) == "\\\\") {
      std::size_t amps = 0;
      for (std::size_t i = 0; i < line.size(); ++i) amps += (line[i] == '&' && (i == 0 || line[i - 1] != '\\')) ? 1 : 0;
      EXPECT_EQ(amps + 1, columns) << line;
    }
  }
}

TEST(CompareRun, BenchmarkLogParsesWithOmplBenchmarkStatistics) {
  const fs::path tool = "/usr/bin/ompl_benchmark_statistics";
  if (!fs::exists(tool))
    GTEST_SKIP() << tool << " is not installed (Debian package ompl-demos); the log format is not checked";
  const Suite suite = small_suite(1);
  const SuiteResults r = run_suite(suite, strategies(), 2);
  const fs::path dir = test_dir("compare-ompl-log");
  {
    std::ofstream(dir / "benchmark.log") << benchmark_log(suite, r);
  }
  const fs::path db = dir / "benchmark.db";
  const std::string parse = tool.string() + " -d " + db.string() + " " + (dir / "benchmark.log").string() + " > " +
                            (dir / "parse.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(parse.c_str()), 0) << read_text(dir / "parse.txt");
  ASSERT_TRUE(fs::exists(db));
  // Query with the same interpreter the tool runs on (python3's sqlite3 module).
  const fs::path py = dir / "query.py";
  {
    std::ofstream(py) << "import sqlite3, sys\n"
                         "c = sqlite3.connect(sys.argv[1])\n"
                         "print(c.execute('SELECT COUNT(*) FROM runs').fetchone()[0])\n"
                         "print(c.execute('SELECT COUNT(*) FROM plannerConfigs').fetchone()[0])\n"
                         "print(c.execute(\"SELECT COUNT(*) FROM enums WHERE name = 'lcform_status'\").fetchone()[0])\n"
                         "print(c.execute('SELECT SUM(solved), COUNT(time), COUNT(DISTINCT seed) FROM runs').fetchone())\n"
                         "print(c.execute(\"SELECT description FROM enums WHERE name = 'lcform_status' AND value = 1\").fetchone()[0])\n";
  }
  const std::string query = "/usr/bin/python3 " + py.string() + " " + db.string() + " > " + (dir / "query.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(query.c_str()), 0) << read_text(dir / "query.txt");
  std::istringstream out(read_text(dir / "query.txt"));
  std::string runs, planners, labels, sums, reached_label;
  std::getline(out, runs);
  std::getline(out, planners);
  std::getline(out, labels);
  std::getline(out, sums);
  std::getline(out, reached_label);
  EXPECT_EQ(runs, std::to_string(r.episodes.size()));
  EXPECT_EQ(planners, "3");
  EXPECT_EQ(labels, "8");  // every RunStatus
  int reached = 0;
  for (const EpisodeResult& e : r.episodes) reached += e.reached() ? 1 : 0;
  EXPECT_EQ(sums, "(" + std::to_string(reached) + ", 12, 4)");  // one seed per family
  EXPECT_EQ(reached_label, "reached");
}
