// lcform writes only into folders it made and replaces only what it wrote
// (issue 9; experiments/include/lcform/experiments/output_folder.hpp). Each
// case runs the `lcform` program on a destination that is not lcform's and
// asserts exit code 2, a message naming the path and saying what to do, and
// that nothing in the sandbox changed (a checksum of the whole tree before
// and after); the cases that may write assert that the user's decoy folder
// is untouched.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"
#include "lcform/experiments/output_folder.hpp"

namespace lcform {
namespace {

using namespace lcform::test;

const std::string kRun = "run '" + paper_scenario() + "' --no-plots -q";

/// The command must refuse `out` (exit 2, the path named, what to do) and change nothing in `box`.
void expect_refused(const fs::path& box, const std::string& out, const std::string& why, const std::string& env = "") {
  SCOPED_TRACE(out);
  const std::uint64_t before = tree_checksum(box);
  const CommandResult r = run_lcform(kRun + " --out '" + out + "'", box, env);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("'" + out + "'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("choose another --out, or remove it by hand"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing was run or written"), std::string::npos) << r.err;
  EXPECT_EQ(tree_checksum(box), before) << "the sandbox changed";
}

TEST(OutputFolders, AnUnrelatedFolderIsRefusedAndKept) {
  const fs::path box = sandbox("unrelated");
  make_decoy(box / "mine");
  expect_refused(box, "mine", "is a folder that lcform did not write");
  // Also one written by a version of lcform before manifests: the same files, no manifest.
  fs::create_directories(box / "old_run");
  std::ofstream(box / "old_run" / "trajectory.csv") << "t,robot\n";
  expect_refused(box, "old_run", "has no .lcform-manifest.json");
  // An empty folder is no output folder of lcform either.
  fs::create_directories(box / "empty");
  expect_refused(box, "empty", "did not write");
}

TEST(OutputFolders, FilesLinksDevicesAndSpecialFoldersAreRefused) {
  const fs::path box = sandbox("special");
  make_decoy(box / "decoy");
  std::ofstream(box / "a_file.txt") << "keep me\n";
  fs::create_symlink("decoy", box / "link_to_folder");
  fs::create_symlink("a_file.txt", box / "link_to_file");
  fs::create_symlink("nowhere", box / "dangling");
  expect_refused(box, "a_file.txt", "is a file, not a folder");
  expect_refused(box, "link_to_folder", "is a symbolic link");
  expect_refused(box, "link_to_file", "is a symbolic link");
  expect_refused(box, "dangling", "is a symbolic link");
  expect_refused(box, "/dev/null", "is a device");
  expect_refused(box, ".", "is the current folder");
  expect_refused(box, "decoy/..", "is the current folder");
  expect_refused(box, "..", "holds the current folder");
  expect_refused(box, "/", "is the root folder");
  // The home folder (HOME pointed at a decoy, so no real home is at stake).
  expect_refused(box, (box / "decoy").string(), "is the home folder", "HOME='" + (box / "decoy").string() + "' ");
  EXPECT_TRUE(fs::exists("/dev/null"));
}

TEST(OutputFolders, AFileOrFolderInsideAnEarlierRunIsRefused) {
  const fs::path box = sandbox("inside_run");
  make_decoy(box / "decoy");
  const CommandResult first = run_lcform(kRun + " --out run1", box);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  expect_refused(box, "run1/trajectory.csv", "is a file, not a folder");
  expect_refused(box, "run1/sub", "would be a new folder inside the output folder");
}

TEST(OutputFolders, AnOutputFolderOfLcformIsReplacedOnlyWhileItHoldsOnlyItsFiles) {
  const fs::path box = sandbox("replace");
  make_decoy(box / "decoy");
  const std::uint64_t decoy = tree_checksum(box / "decoy");
  ASSERT_EQ(run_lcform(kRun + " --out run", box).exit_code, 0);
  // The manifest names lcform, the command and every file written.
  const nlohmann::json m = nlohmann::json::parse(read_text(box / "run" / experiments::kManifestName));
  EXPECT_EQ(m["lcform"], "output folder");
  EXPECT_NE(m["command"].get<std::string>().find("--out run"), std::string::npos);
  std::vector<std::string> files = m["files"];
  EXPECT_EQ(files, (std::vector<std::string>{"formation.csv", "leader.csv", "scenario.resolved.yaml", "summary.json",
                                             "trajectory.csv"}));
  // Replaced: a second run writes a complete new set.
  const CommandResult again = run_lcform(kRun + " --out run --set simulation.dt=0.005", box);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(read_text(box / "run" / "scenario.resolved.yaml").find("dt: 0.005"), std::string::npos);
  // A file of the user's inside it: refused, and the file kept.
  std::ofstream(box / "run" / "my_notes.txt") << "mine\n";
  expect_refused(box, "run", "holds 1 file(s) that lcform did not write ('my_notes.txt')");
  fs::remove(box / "run" / "my_notes.txt");
  // A folder of the user's inside it, or a listed file turned into a link: refused.
  fs::create_directories(box / "run" / "extra");
  expect_refused(box, "run", "'extra'");
  fs::remove(box / "run" / "extra");
  fs::remove(box / "run" / "leader.csv");
  fs::create_symlink("../decoy/notes.txt", box / "run" / "leader.csv");
  expect_refused(box, "run", "'leader.csv'");
  // No leftovers beside it, and the user's folder as it was.
  for (const auto& e : fs::directory_iterator(box))
    EXPECT_EQ(e.path().filename().string().find(".lcform-"), std::string::npos) << e.path();
  EXPECT_EQ(tree_checksum(box / "decoy"), decoy);
}

TEST(OutputFolders, ANameCannotEscapeTheOutputFolder) {
  const fs::path box = sandbox("escape");
  make_decoy(box / "victim");
  const std::uint64_t before = tree_checksum(box);
  const CommandResult r = run_lcform(kRun + " --set name=../victim", box);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("key 'name'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("output folder"), std::string::npos) << r.err;
  EXPECT_EQ(tree_checksum(box), before);
  // The default folder is out/<name>, inside the working folder.
  const CommandResult ok = run_lcform(kRun + " --set name=mine", box);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(box / "out" / "mine" / "trajectory.csv"));
}

/// A staging folder as a killed write of `pid` on `host` leaves it.
fs::path fake_leftover(const fs::path& parent, const std::string& name, const std::string& host, long pid, bool journal,
                       const std::string& token) {
  const fs::path dir = parent / (name + ".lcform-staging-" + host + "-" + std::to_string(pid) + "-" + token);
  fs::create_directories(dir);
  std::ofstream(dir / experiments::kStagingMarkerName) << "staging\n";
  std::ofstream(dir / "trajectory.csv") << "t,robot\n0,r1\n";  // truncated
  if (journal) std::ofstream(dir / experiments::kJournalName) << "episode 17\n";
  return dir;
}

std::string this_host() {
  char buf[256] = {};
  ::gethostname(buf, sizeof buf - 1);
  std::string h(buf);
  for (char& c : h)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.')) c = '_';
  return h.empty() ? "host" : h;
}

/// The id of a process that has ended (a child reaped at once).
long dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST(OutputFolders, LeftoversOfKilledWritesAreRemovedOnlyWhenSafe) {
  const fs::path box = sandbox("leftovers");
  const std::string host = this_host();
  const long gone = dead_pid();
  ASSERT_NE(::kill(static_cast<pid_t>(gone), 0), 0);
  const fs::path removable = fake_leftover(box, "run", host, gone, false, "0000000000000001");
  const fs::path resumable = fake_leftover(box, "run", host, gone, true, "0000000000000002");  // holds a journal
  const fs::path alive = fake_leftover(box, "run", host, static_cast<long>(::getpid()), false, "0000000000000003");  // lives
  const fs::path elsewhere = fake_leftover(box, "run", "other_host", gone, false, "0000000000000004");  // another host's
  const fs::path other_destination = fake_leftover(box, "runner", host, gone, false, "0000000000000005");  // not this one
  const CommandResult r = run_lcform(kRun + " --out run", box);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(removable));
  EXPECT_TRUE(fs::exists(resumable / experiments::kJournalName));
  EXPECT_TRUE(fs::exists(alive / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(elsewhere / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(other_destination / "trajectory.csv"));
  // A folder that only looks like a staging folder (no marker) is not lcform's: kept.
  const fs::path lookalike = box / ("run.lcform-staging-" + host + "-" + std::to_string(gone) + "-fedcba9876543210");
  make_decoy(lookalike);
  ASSERT_EQ(run_lcform(kRun + " --out run", box).exit_code, 0);
  EXPECT_TRUE(fs::exists(lookalike / "notes.txt"));
}

TEST(OutputFolders, AKilledRunLeavesItsDestinationAsItWas) {
  // A long run killed while it writes its files (as soon as its staging
  // folder appears): the destination keeps the earlier complete run, the
  // staging folder is left, and the next write to the destination removes it.
  const fs::path box = sandbox("killed");
  ASSERT_EQ(run_lcform(kRun + " --out run", box).exit_code, 0);
  const std::uint64_t before = tree_checksum(box / "run");
  const std::string long_run = "run '" + paper_scenario() +
                               "' --no-plots -q --set simulation.duration=4000 --set world.target=null "
                               "--set simulation.stuck_window=0 --set 'leader.reference={type: circle, radius: 2}' --out run";
  const std::string command = "cd '" + box.string() + "' && { '" + lcform_program().string() + "' " + long_run +
                              " >/dev/null 2>&1 & pid=$!; i=0; "
                              "while ! ls -d run.lcform-staging-* >/dev/null 2>&1 && [ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); done; "
                              "kill -9 $pid; wait $pid 2>/dev/null; exit 0; }";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(tree_checksum(box / "run"), before) << "the earlier run changed";
  int left = 0;
  for (const auto& e : fs::directory_iterator(box)) left += e.path().filename().string().find(".lcform-staging-") != std::string::npos;
  EXPECT_EQ(left, 1) << "the killed write left no staging folder (killed too late?)";
  ASSERT_EQ(run_lcform(kRun + " --out run", box).exit_code, 0);
  for (const auto& e : fs::directory_iterator(box))
    EXPECT_EQ(e.path().filename().string().find(".lcform-staging-"), std::string::npos) << e.path();
}

TEST(OutputFolders, PlotRedrawsOnlyIntoAnOutputFolderOfARun) {
  const fs::path box = sandbox("plot");
  make_decoy(box / "decoy");
  const std::uint64_t before = tree_checksum(box);
  for (const char* dir : {"decoy", "missing", "decoy/notes.txt"}) {
    const CommandResult r = run_lcform(std::string("plot ") + dir, box);
    EXPECT_EQ(r.exit_code, 2) << dir << ": " << r.err;
    EXPECT_NE(r.err.find(dir), std::string::npos) << r.err;
  }
  EXPECT_EQ(tree_checksum(box), before);
  ASSERT_EQ(run_lcform(kRun + " --out run", box).exit_code, 0);
  const CommandResult drawn = run_lcform("plot run", box);
  ASSERT_EQ(drawn.exit_code, 0) << drawn.err;
  // The figures are in the manifest, so lcform may replace the folder again.
  const nlohmann::json m = nlohmann::json::parse(read_text(box / "run" / experiments::kManifestName));
  const std::vector<std::string> files = m["files"];
  EXPECT_NE(std::find(files.begin(), files.end(), "paths.png"), files.end());
  EXPECT_EQ(experiments::output_folder_problem(box / "run"), "");
  EXPECT_EQ(run_lcform(kRun + " --out run", box).exit_code, 0);
}

}  // namespace
}  // namespace lcform
