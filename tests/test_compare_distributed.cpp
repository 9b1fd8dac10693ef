// A suite spread beyond one process gives the outputs of one process: the
// same files, timing aside, for --jobs 1 and 2, two shards joined by
// `lcform merge`, `mpirun -np 2 lcform compare --mpi`, a run resumed after a
// SIGKILL, and the library's run_suite written by write_compare. `lcform
// merge` refuses shards of another suite or version, a duplicated and a
// missing shard, and an edited row, naming each. (Through the program, as a
// user runs it: the smoke suite, about a second a run.)
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/strategies.hpp"

extern char** environ;

using namespace lcform;
using namespace lcform::experiments;
namespace fs = std::filesystem;

namespace {

const std::string kLcform = std::string(LCFORM_BINARY_DIR) + "/lcform";
const std::string kSmoke = std::string(LCFORM_SOURCE_DIR) + "/experiments/suites/smoke.yaml";

fs::path test_dir(const std::string& name) {
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Starts a program with its output to `log`; returns its pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

/// Runs a program to its end: its exit status (-1 if it did not exit), its output in *out.
int run(const std::vector<std::string>& args, std::string* out = nullptr) {
  static int counter = 0;
  const fs::path log = fs::path(LCFORM_BINARY_DIR) / "test-output" /
                       ("distributed-" + std::to_string(::getpid()) + "-" + std::to_string(++counter) + ".log");
  fs::create_directories(log.parent_path());
  const pid_t pid = spawn(args, log);
  if (pid < 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (out != nullptr) *out = read_text(log);
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> compare(const std::vector<std::string>& extra) {
  std::vector<std::string> args = {kLcform, "compare", kSmoke, "--no-plots", "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

/// The fields of one CSV line (quoted fields kept whole).
std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (const char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

/// A compare output folder, every file as text, with what may differ from
/// run to run left out: the timing columns of results.csv and the runs of
/// benchmark.log, report.md's "Compute time" section, benchmark.log's host,
/// date and collection time, and the manifest's command, host and time.
/// With `figures` false, the figures (and their lines in the manifest) are left out too.
std::map<std::string, std::string> outputs(const fs::path& dir, bool figures = true) {
  std::map<std::string, std::string> out;
  auto figure = [](const std::string& name) { return name.size() > 4 && name.compare(name.size() - 4, 4, ".png") == 0; };
  const std::set<std::string> timing(timing_columns().begin(), timing_columns().end());
  const std::set<std::string> log_timing = {"planning_time", "mean_step_time", "max_step_time", "wall_time"};
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().lexically_relative(dir).generic_string();
    if (!figures && figure(name)) continue;
    const std::string text = read_text(e.path());
    std::string kept;
    std::istringstream in(text);
    std::string line;
    if (name == "results.csv") {
      std::vector<bool> keep;
      while (std::getline(in, line)) {
        const auto f = fields(line);
        if (keep.empty())
          for (const std::string& c : f) keep.push_back(timing.count(c) == 0);
        for (std::size_t i = 0; i < f.size(); ++i)
          if (i >= keep.size() || keep[i]) kept += f[i] + ",";
        kept += "\n";
      }
    } else if (name == "report.md") {
      bool skip = false;
      while (std::getline(in, line)) {
        if (line.rfind("## ", 0) == 0) skip = line == "## Compute time";
        if (!skip) kept += line + "\n";
      }
    } else if (name == "benchmark.log") {
      std::vector<std::string> properties;
      bool reading_properties = false;
      while (std::getline(in, line)) {
        if (line.rfind("Running on ", 0) == 0 || line.rfind("Starting at ", 0) == 0 ||
            line.find(" seconds spent to collect the data") != std::string::npos)
          continue;
        if (line.find(" properties for each run") != std::string::npos) {
          properties.clear();
          reading_properties = true;
        } else if (reading_properties && line.find(" runs") != std::string::npos &&
                   line.find(' ') == line.find(" runs")) {
          reading_properties = false;
        } else if (reading_properties) {
          properties.push_back(line.substr(0, line.find(' ')));
        } else if (line.find("; ") != std::string::npos) {
          // A run: its values in the order of the properties.
          std::string value, row;
          std::size_t index = 0, start = 0;
          for (std::size_t at = line.find("; "); at != std::string::npos; at = line.find("; ", start)) {
            value = line.substr(start, at - start);
            const bool drop = index < properties.size() && log_timing.count(properties[index]) > 0;
            row += (drop ? std::string("*") : value) + "; ";
            start = at + 2;
            ++index;
          }
          line = row;
        }
        kept += line + "\n";
      }
    } else if (name == ".lcform-manifest.json") {
      // The command, host and time differ by design; the files it lists may not.
      const nlohmann::json manifest = nlohmann::json::parse(text);
      for (const auto& f : manifest.at("files"))
        if (figures || !figure(f.get<std::string>())) kept += f.get<std::string>() + "\n";
      kept += manifest.at("folders").dump();
    } else {
      kept = text;
    }
    out[name] = kept;
  }
  return out;
}

/// Every file of `a` and `b` the same (as outputs() keeps them); the figures byte for byte.
void expect_same_outputs(const fs::path& a, const fs::path& b, bool figures = true) {
  const auto x = outputs(a, figures), y = outputs(b, figures);
  std::vector<std::string> names_x, names_y;
  for (const auto& [n, t] : x) names_x.push_back(n);
  for (const auto& [n, t] : y) names_y.push_back(n);
  EXPECT_EQ(names_x, names_y) << a << " against " << b;
  for (const char* f : {"results.csv", "formation_errors.csv", "stats.csv", "report.md", "tables.tex", "benchmark.log"})
    EXPECT_GT(x.count(f) ? x.at(f).size() : 0u, 200u) << a << "/" << f << " is missing or nearly empty";
  for (const auto& [name, text] : x) {
    const auto it = y.find(name);
    if (it == y.end()) continue;
    EXPECT_TRUE(text == it->second) << name << " differs between " << a << " and " << b;
  }
}

bool mpi_built_in() {
#if defined(LCFORM_WITH_MPI) && LCFORM_WITH_MPI
  return true;
#else
  return false;
#endif
}

/// mpirun with the flags a test machine needs: --oversubscribe (more ranks
/// than cores) and, as root (containers, CI), --allow-run-as-root.
std::vector<std::string> mpirun(int ranks) {
  std::vector<std::string> args = {"mpirun", "--oversubscribe", "-np", std::to_string(ranks)};
  if (::geteuid() == 0) args.push_back("--allow-run-as-root");
  return args;
}

}  // namespace

TEST(CompareDistributed, JobsShardsMergeAndMpiGiveTheSameOutputs) {
  const fs::path dir = test_dir("distributed-same");
  ASSERT_EQ(run(compare({"--jobs", "1", "--out", (dir / "jobs1").string()})), 0);
  ASSERT_EQ(run(compare({"--jobs", "2", "--out", (dir / "jobs2").string()})), 0);
  // Two shards (each in its own process, the second on two threads), then merged.
  ASSERT_EQ(run(compare({"--shard", "2/2", "--jobs", "2", "--out", (dir / "shard2").string()})), 0);
  ASSERT_EQ(run(compare({"--shard", "1/2", "--jobs", "1", "--out", (dir / "shard1").string()})), 0);
  for (const char* s : {"shard1", "shard2"}) {
    EXPECT_TRUE(fs::exists(dir / s / "shard.json")) << s;
    EXPECT_FALSE(fs::exists(dir / s / "report.md")) << s << ": a shard holds its rows, not a report";
  }
  // Shard 1 holds the family seeds 0, 2, 4, 6 (round robin), every method on each: 12 of the 24 rows.
  const std::string rows1 = read_text(dir / "shard1" / "results.csv");
  EXPECT_EQ(std::count(rows1.begin(), rows1.end(), '\n'), 1 + 12);
  EXPECT_NE(rows1.find("\nlimit_cycle,single_obstacle,0,"), std::string::npos);
  EXPECT_EQ(rows1.find("\nlimit_cycle,single_obstacle,1,"), std::string::npos);
  std::string said;
  ASSERT_EQ(run({kLcform, "merge", (dir / "shard2").string(), (dir / "shard1").string(), "--out",
                 (dir / "merged").string(), "--no-plots"},
                &said),
            0)
      << said;
  EXPECT_NE(said.find("2 shard(s), 24 episodes"), std::string::npos) << said;
  expect_same_outputs(dir / "jobs1", dir / "jobs2");
  expect_same_outputs(dir / "jobs1", dir / "merged");
  // The timing columns are there, and they are the shards' own.
  EXPECT_EQ(fields(read_text(dir / "merged" / "results.csv").substr(0, 2000)).size() > 30, true);
  // The library's run_suite, written by write_compare: the same files.
  {
    const Suite suite = load_suite_file(kSmoke, strategies());
    write_compare(dir / "library", suite, run_suite(suite, strategies(), 2), CompareWriteOptions{false});
    expect_same_outputs(dir / "jobs1", dir / "library");
  }
  if (!mpi_built_in()) {
    std::string out;
    EXPECT_EQ(run(compare({"--mpi", "--out", (dir / "mpi").string()}), &out), 2);
    EXPECT_NE(out.find("built without MPI"), std::string::npos) << out;
    GTEST_SKIP() << "lcform was built without MPI (LCFORM_WITH_MPI=OFF): mpirun -np 2 --mpi not checked";
  }
  std::vector<std::string> args = mpirun(2);
  for (const std::string& a : compare({"--mpi", "--out", (dir / "mpi").string()})) args.push_back(a);
  std::string out;
  ASSERT_EQ(run(args, &out), 0) << out;
  expect_same_outputs(dir / "jobs1", dir / "mpi");
}

TEST(CompareDistributed, MpiRanksWithDifferentPluginBuildsAreRefused) {
  if (!mpi_built_in()) GTEST_SKIP() << "lcform was built without MPI";
  const fs::path dir = test_dir("distributed-plugins");
  // Two builds of one plugin: the same code, one byte more in the second file.
  fs::copy_file(LCFORM_TEST_TRACKER_PLUGIN, dir / "a.so");
  fs::copy_file(LCFORM_TEST_TRACKER_PLUGIN, dir / "b.so");
  std::ofstream(dir / "b.so", std::ios::binary | std::ios::app) << 'x';
  // One rank each (mpirun's MPMD form: rank 0 runs the first command, rank 1 the second).
  std::vector<std::string> args = mpirun(1);
  auto rank = [&](const char* plugin) {
    for (const std::string& a : compare({"--plugin", (dir / plugin).string(), "--mpi", "--out", (dir / "out").string()}))
      args.push_back(a);
  };
  rank("a.so");
  args.insert(args.end(), {":", "-np", "1"});
  rank("b.so");
  std::string out;
  EXPECT_EQ(run(args, &out), 2) << out;
  EXPECT_NE(out.find("rank 1"), std::string::npos) << out;
  EXPECT_NE(out.find("every rank must load the same plugin builds"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "out")) << "nothing is written";
}

TEST(CompareDistributed, MergeRefusesForeignDuplicatedAndMissingShardsNamingThem) {
  const fs::path dir = test_dir("distributed-refused");
  const std::string s1 = (dir / "shard1").string(), s2 = (dir / "shard2").string();
  ASSERT_EQ(run(compare({"--shard", "1/2", "--out", s1})), 0);
  ASSERT_EQ(run(compare({"--shard", "2/2", "--out", s2})), 0);
  // Shard 2 of another suite: the same file with another seed.
  const std::string other = (dir / "other-suite").string();
  ASSERT_EQ(run(compare({"--shard", "2/2", "--set", "seed=8", "--out", other})), 0);
  // Shard 2 written by another version of lcform.
  const std::string old_version = (dir / "other-version").string();
  fs::copy(s2, old_version, fs::copy_options::recursive);
  {
    std::string json = read_text(fs::path(old_version) / "shard.json");
    json = std::regex_replace(json, std::regex("\"version\": \"[^\"]*\""), "\"version\": \"0.0.1 (0123456789ab)\"");
    std::ofstream(fs::path(old_version) / "shard.json") << json;
  }
  // Shard 2 run with another build of a plugin: its file hash in shard.json differs.
  const std::string other_plugin = (dir / "other-plugin").string();
  fs::copy(s2, other_plugin, fs::copy_options::recursive);
  {
    std::string json = read_text(fs::path(other_plugin) / "shard.json");
    json = std::regex_replace(json, std::regex("\"plugins\": \\[\\]"),
                              "\"plugins\": [{\"path\": \"/x/libp.so\", \"file_hash\": \"0123456789abcdef\"}]");
    std::ofstream(fs::path(other_plugin) / "shard.json") << json;
  }
  const std::string copy = (dir / "shard1-copy").string();
  fs::copy(s1, copy, fs::copy_options::recursive);
  const fs::path out = dir / "merged";
  struct Case {
    std::vector<std::string> shards;
    std::vector<std::string> said;  // each must appear in the error output
  };
  const std::vector<Case> cases = {
      {{s1, other}, {other, "another suite", "hash"}},
      {{s1, old_version}, {old_version, "was written by lcform 0.0.1 (0123456789ab)"}},
      {{s1, other_plugin}, {other_plugin, "ran with other plugins"}},
      {{s1, copy, s2}, {copy, s1, "duplicate"}},
      {{s1}, {"shard 2/2", "is missing"}},
      {{s2}, {"shard 1/2", "is missing"}},
      {{s1, (dir / "nothing-here").string()}, {"nothing-here", "not a folder"}},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {kLcform, "merge"};
    args.insert(args.end(), c.shards.begin(), c.shards.end());
    args.insert(args.end(), {"--out", out.string(), "--no-plots"});
    std::string said;
    EXPECT_EQ(run(args, &said), 2) << said;
    for (const std::string& s : c.said) EXPECT_NE(said.find(s), std::string::npos) << "'" << s << "' not in: " << said;
    EXPECT_NE(said.find("nothing was written"), std::string::npos) << said;
    EXPECT_FALSE(fs::exists(out)) << said;
  }
  // A row edited by hand (a number written longer than its shortest form reads back the same, yet is not what
  // lcform wrote) is refused, named by file and line.
  const fs::path edited = dir / "edited";
  fs::copy(s2, edited, fs::copy_options::recursive);
  {
    std::string csv = read_text(edited / "results.csv");
    // Row 2's path length (column 9) gets a trailing zero: the same double, not the same text.
    std::size_t at = csv.find('\n') + 1;
    for (int column = 0; column < 8; ++column) at = csv.find(',', at) + 1;
    ASSERT_NE(csv[at], ',');
    const std::size_t cell_end = csv.find(',', at);
    ASSERT_NE(cell_end, std::string::npos);
    csv.insert(cell_end, 1, '0');
    std::ofstream(edited / "results.csv") << csv;
  }
  std::string said;
  EXPECT_EQ(run({kLcform, "merge", s1, edited.string(), "--out", out.string(), "--no-plots"}, &said), 2) << said;
  EXPECT_NE(said.find((edited / "results.csv").string() + "' line 2"), std::string::npos) << said;
  EXPECT_NE(said.find("does not read back as written"), std::string::npos) << said;
  EXPECT_FALSE(fs::exists(out));
  // The two shards themselves merge.
  EXPECT_EQ(run({kLcform, "merge", s1, s2, "--out", out.string(), "--no-plots", "-q"}, &said), 0) << said;
}

TEST(CompareDistributed, ResumeAfterAKillGivesTheOutputsOfAnUnbrokenRun) {
  const fs::path dir = test_dir("distributed-resume");
  const fs::path out = dir / "killed";
  // 8 seeds a family: 96 episodes, a few seconds on one thread.
  const auto args = compare({"--seeds", "8", "--jobs", "1", "--out", out.string()});
  const pid_t pid = spawn(args, dir / "killed.log");
  ASSERT_GT(pid, 0);
  // Wait until some episodes are in the journal, then kill it outright.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  fs::path journal;
  std::size_t journalled = 0;
  while (std::chrono::steady_clock::now() < deadline && journalled < 10) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind("killed.lcform-staging-", 0) == 0) journal = e.path() / "journal";
    if (journal.empty()) continue;
    const std::string text = read_text(journal);
    journalled = 0;
    for (auto p = text.find("{\"e\":"); p != std::string::npos; p = text.find("{\"e\":", p + 1)) ++journalled;
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it could be killed: " << read_text(dir / "killed.log");
  ASSERT_GE(journalled, 10u);
  EXPECT_FALSE(fs::exists(out)) << "a killed run wrote no outputs";
  ASSERT_TRUE(fs::exists(journal));
  // Another write to the same destination (here `lcform run`) removes leftovers of killed writes, but never a
  // staging folder that holds a journal: the run lands in `killed`, the journal stays beside it.
  {
    std::string said;
    ASSERT_EQ(run({kLcform, "run", std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml", "--no-plots",
                   "--out", out.string()},
                  &said),
              0)
        << said;
    EXPECT_TRUE(fs::exists(journal)) << "the journal of the killed run was removed by another write";
    EXPECT_TRUE(fs::exists(out / "summary.json"));
  }
  // A record cut short (as a kill in the middle of a write leaves it) is dropped on resume.
  {
    std::ofstream(journal, std::ios::app) << "{\"e\": 95, \"row\": \"ompl_path,u_tr";
  }
  std::string said;
  auto resume = compare({"--seeds", "8", "--jobs", "2", "--out", out.string(), "--resume"});
  resume.erase(std::find(resume.begin(), resume.end(), "--quiet"));
  ASSERT_EQ(run(resume, &said), 0) << said;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(said, m, std::regex("resuming smoke: ([0-9]+) of 96 episodes done"))) << said;
  const int done = std::stoi(m[1]);
  EXPECT_GE(done, 10);
  EXPECT_LT(done, 96);
  EXPECT_NE(said.find(std::to_string(done) + " from the journal"), std::string::npos) << said;
  // The staging folder (and its journal) is gone, the outputs are an unbroken run's.
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".lcform-staging-"), std::string::npos) << e.path();
  ASSERT_EQ(run(compare({"--seeds", "8", "--jobs", "2", "--out", (dir / "unbroken").string()})), 0);
  expect_same_outputs(dir / "unbroken", out);
  // --resume with nothing to resume starts from the first episode.
  const fs::path fresh = dir / "fresh";
  auto first = compare({"--shard", "1/4", "--out", fresh.string(), "--resume"});
  first.erase(std::find(first.begin(), first.end(), "--quiet"));
  ASSERT_EQ(run(first, &said), 0) << said;
  EXPECT_NE(said.find("no journal of this run to resume"), std::string::npos) << said;
}

TEST(CompareDistributed, ClusterScriptsRunTheShardsMergeAndMpiForms) {
  const fs::path dir = test_dir("distributed-cluster");
  const std::string scripts = std::string(LCFORM_SOURCE_DIR) + "/experiments/cluster";
  // A stand-in for sbatch that records what it was given and answers with a job id.
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  {
    std::ofstream sbatch(bin / "sbatch");
    sbatch << "#!/bin/bash\necho \"$@\" >> " << (dir / "sbatch.log").string()
           << "\nn=$(wc -l < " << (dir / "sbatch.log").string() << ")\necho $((1000 + n))\n";
  }
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  const std::string out = (dir / "smoke").string();
  const std::string env = "PATH=" + bin.string() + ":$PATH LCFORM=" + kLcform + " ";
  const std::string log = " >> " + (dir / "scripts.log").string() + " 2>&1";
  ASSERT_EQ(std::system((env + scripts + "/submit_shards.sh " + kSmoke + " 2 " + out + " -- --no-plots" + log).c_str()), 0)
      << read_text(dir / "scripts.log");
  const std::string submitted = read_text(dir / "sbatch.log");
  EXPECT_NE(submitted.find("--array=1-2 --export=ALL,LCFORM_SHARDS=2 " + scripts + "/shard.sbatch " + kSmoke + " " + out +
                           " --no-plots"),
            std::string::npos)
      << submitted;
  EXPECT_NE(submitted.find("--dependency=afterok:1001 " + scripts + "/merge.sbatch " + out + " 2"), std::string::npos)
      << submitted;
  // The tasks as SLURM would run them, then the merge.
  for (const char* k : {"2", "1"})
    ASSERT_EQ(std::system((env + "SLURM_ARRAY_TASK_ID=" + k + " SLURM_ARRAY_TASK_COUNT=2 bash " + scripts +
                           "/shard.sbatch " + kSmoke + " " + out + " --no-plots" + log)
                              .c_str()),
              0)
        << read_text(dir / "scripts.log");
  // The merge draws the figures (the shards draw none): the PNG files are a one-process run's, byte for byte.
  ASSERT_EQ(std::system((env + "bash " + scripts + "/merge.sbatch " + out + " 2 -q" + log).c_str()), 0)
      << read_text(dir / "scripts.log");
  ASSERT_EQ(run({kLcform, "compare", kSmoke, "--quiet", "--out", (dir / "one").string()}), 0);
  EXPECT_TRUE(fs::exists(fs::path(out) / "success_rates.png"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "paths_u_trap.png"));
  expect_same_outputs(dir / "one", out);
  if (!mpi_built_in()) GTEST_SKIP() << "lcform was built without MPI: mpi.sbatch not run";
  std::string launcher;
  for (const std::string& a : mpirun(2)) launcher += a + " ";
  ASSERT_EQ(std::system((env + "MPIRUN='" + launcher + "' bash " + scripts + "/mpi.sbatch " + kSmoke + " " +
                         (dir / "mpi").string() + " --no-plots" + log)
                            .c_str()),
            0)
      << read_text(dir / "scripts.log");
  expect_same_outputs(dir / "one", dir / "mpi", false);
}
