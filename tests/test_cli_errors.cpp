// Every input that is not a valid file or option ends with exit code 2 and a
// message naming the file (or option), the key and the reason, for run,
// validate, compare, tune and plot; CLI11's own exit codes never leak out,
// nothing aborts, hangs or exhausts the machine (issue 9). Each case runs
// the `lcform` program in a sandbox with a decoy folder and asserts that
// nothing in the sandbox changed.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

namespace lcform {
namespace {

using namespace lcform::test;

struct Case {
  std::string args;    // shell text after `lcform`
  std::string expect;  // a part of the message (the file, key or option, and the reason)
  std::string expect2 = "";
};

/// Every case exits with 2, says `expect`, and leaves the sandbox as it was.
void expect_bad_input(const fs::path& box, const Case& c) {
  SCOPED_TRACE(c.args);
  const std::uint64_t before = tree_checksum(box);
  const CommandResult r = run_lcform(c.args, box);
  EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal;
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
  if (!c.expect2.empty()) {
    EXPECT_NE(r.err.find(c.expect2), std::string::npos) << r.err;
  }
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_EQ(tree_checksum(box), before) << "the sandbox changed";
}

fs::path source(const std::string& rel) { return fs::path(LCFORM_SOURCE_DIR) / rel; }

const std::string kPaper = "'" + paper_scenario() + "'";
const std::string kSuite = "'" + source("experiments/suites/smoke.yaml").string() + "'";
const std::string kTuning = "'" + source("experiments/tuning/paper_gains.yaml").string() + "'";
const std::string kHugeIndex = "'robots[99999999999999999999].pose=[0,0,0]'";

TEST(CliErrors, FilesThatAreNotRegularFilesAreRefusedBeforeTheyAreRead) {
  const fs::path box = sandbox("not_files");
  make_decoy(box / "decoy");
  ASSERT_EQ(::mkfifo((box / "pipe.yaml").c_str(), 0600), 0);
  // A sparse file beyond the 128 MiB cap (no disk is used).
  { std::ofstream(box / "huge.yaml") << "name: x\n"; }
  fs::resize_file(box / "huge.yaml", 200ull << 20);
  for (const char* command : {"run", "validate", "compare", "tune"}) {
    const std::string c = command;
    expect_bad_input(box, {c + " decoy", "decoy: cannot read: is a directory, not a file"});
    expect_bad_input(box, {c + " missing.yaml", "missing.yaml: cannot read: does not exist"});
    expect_bad_input(box, {c + " /dev/zero", "/dev/zero: cannot read: is a device"});
    expect_bad_input(box, {c + " pipe.yaml", "pipe.yaml: cannot read: is a pipe"});
    expect_bad_input(box, {c + " huge.yaml", "huge.yaml: cannot read: is 200.0 MiB, larger than the 128.0 MiB"});
  }
}

TEST(CliErrors, OptionsAreCheckedWithExitCodeTwo) {
  const fs::path box = sandbox("options");
  make_decoy(box / "decoy");
  const std::vector<Case> cases = {
      {"run " + kPaper + " --seed -1", "--seed", "got '-1'"},
      {"run " + kPaper + " --seed 18446744073709551616", "--seed", "2^64 - 1"},
      {"run " + kPaper + " --seed 1e3", "--seed", "got '1e3'"},
      {"run " + kPaper + " --seed ''", "--seed", "got ''"},
      {"run " + kPaper + " --max-output lots", "--max-output"},
      {"run " + kPaper + " --no-such-option", "no-such-option"},
      {"run", "scenario"},
      {"", "A subcommand is required"},
      {"frobnicate", "no command 'frobnicate'"},
      {"compare " + kSuite + " --jobs -1", "--jobs", "got -1"},
      {"compare " + kSuite + " --jobs 100000", "--jobs"},
      {"compare " + kSuite + " --jobs many", "--jobs"},
      {"compare " + kSuite + " --seeds 0", "--seeds", "got 0"},
      {"compare " + kSuite + " --seeds -5", "--seeds"},
      {"compare " + kSuite + " --seeds 2000000000", "--seeds", "10"},
      {"compare " + kSuite + " --seeds 99999999999999999999999", "--seeds"},
      {"plot", "dir"},
  };
  for (const Case& c : cases) expect_bad_input(box, c);
}

TEST(CliErrors, HelpExitsWithZero) {
  const fs::path box = sandbox("help");
  for (const char* args : {"--help", "run --help", "validate --help", "compare --help", "tune --help", "plot --help"}) {
    const CommandResult r = run_lcform(args, box);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args;
  }
}

TEST(CliErrors, AListIndexBeyondALongIsABadOverrideEverywhere) {
  const fs::path box = sandbox("huge_index");
  make_decoy(box / "decoy");
  const std::string reason = "list index 99999999999999999999 is too large";
  for (const Case& c : std::vector<Case>{
           {"run " + kPaper + " --set " + kHugeIndex, reason},
           {"validate " + kPaper + " --set " + kHugeIndex, reason},
           {"compare " + kSuite + " --set " + kHugeIndex, reason},
           {"compare " + kSuite + " --scenario-set " + kHugeIndex, reason},
           {"tune " + kTuning + " --set " + kHugeIndex, reason},
           {"validate " + kTuning + " --set " + kHugeIndex, reason},
       })
    expect_bad_input(box, c);
}

TEST(CliErrors, TheSeedTakesTheWholeRange) {
  const fs::path box = sandbox("seed_range");
  const CommandResult r =
      run_lcform("run " + kPaper + " --seed 18446744073709551615 --no-plots -q --set simulation.duration=1 --set "
                 "simulation.settling_time=0.5 --set world.target=null --set 'leader.reference={type: circle, radius: 2}' "
                 "--out run",
                 box);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json s = nlohmann::json::parse(read_text(box / "run" / "summary.json"));
  EXPECT_EQ(s["provenance"]["seed"].get<std::uint64_t>(), 18446744073709551615ull);
}

TEST(CliErrors, ARunTooLargeForTheOutputCapIsRefusedBeforeItStarts) {
  const fs::path box = sandbox("output_cap");
  make_decoy(box / "decoy");
  // The case: 5e7 steps of the paper's 3 robots, about 26 GB recorded.
  expect_bad_input(box, {"run " + kPaper + " --set simulation.duration=50 --set simulation.dt=1e-6",
                         "key 'simulation.record_every'", "above the cap of 4 GB"});
  // The cap follows --max-output, and the estimate names what to change.
  const std::string small = "run " + kPaper + " --no-plots -q --out run --max-output 1M";
  expect_bad_input(box, {small, "raise simulation.record_every (now 1)", "shorten simulation.duration"});
  const CommandResult fits = run_lcform(small + " --set simulation.record_every=100", box);
  EXPECT_EQ(fits.exit_code, 0) << fits.err;
  const CommandResult raised = run_lcform("run " + kPaper + " --no-plots -q --out run --max-output 100M", box);
  EXPECT_EQ(raised.exit_code, 0) << raised.err;
}

#if !defined(__SANITIZE_ADDRESS__) && !defined(__has_feature)
#define LCFORM_TEST_ULIMIT 1
#elif defined(__has_feature)
#if !__has_feature(address_sanitizer)
#define LCFORM_TEST_ULIMIT 1
#endif
#endif

#ifdef LCFORM_TEST_ULIMIT
TEST(CliErrors, RunningOutOfMemoryIsAMessageNotAnAbort) {
  // A run within the output cap but not within the memory the process may
  // have (ulimit -v): the recorder's allocation fails mid-run and says so.
  const fs::path box = sandbox("out_of_memory");
  make_decoy(box / "decoy");
  const std::uint64_t decoy = tree_checksum(box / "decoy");
  const fs::path out = box / "run.stdout", err = box / "run.stderr";
  const std::string command = "cd '" + box.string() + "' && ulimit -v 300000 && '" + lcform_program().string() +
                              "' run " + kPaper +
                              " --no-plots -q --out run --set simulation.dt=0.0005 --set simulation.duration=1000 "
                              "--set world.target=null --set simulation.stuck_window=0 "
                              "--set 'leader.reference={type: circle, radius: 2}' >'" + out.string() + "' 2>'" +
                              err.string() + "'";
  const int status = std::system(command.c_str());
  const std::string message = read_text(err);
  ASSERT_TRUE(WIFEXITED(status)) << "killed: " << message;
  EXPECT_EQ(WEXITSTATUS(status), 1) << message;
  EXPECT_NE(message.find("out of memory"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(box / "run"));
  EXPECT_EQ(tree_checksum(box / "decoy"), decoy);
}

TEST(CliErrors, WhatNoCommandHandlesIsAnInternalErrorNotAnAbort) {
  // A valid file of 8 * 10^4 obstacles needs about 400 MB while yaml-cpp parses
  // it; under a 300 MB limit its allocation fails where no command expects
  // it, and the top-level handler reports it (exit 1), never std::terminate.
  const fs::path box = sandbox("internal_error");
  {
    std::ofstream f(box / "many.yaml");
    f << "name: many\nworld:\n  target: [1, 0]\n  obstacles:\n";
    for (int i = 0; i < 80000; ++i) f << "    - {center: [" << 10 + i % 1000 << ", " << 10 + i / 1000 << "], radius: 0.1}\n";
    f << "robots: [{name: r1, pose: [0, 0, 0]}]\nleader: {reference: {type: line}, tracking: {type: kanayama}}\n";
  }
  const std::string command = "cd '" + box.string() + "' && ulimit -v 300000 && '" + lcform_program().string() +
                              "' validate many.yaml >/dev/null 2>err.txt";
  const int status = std::system(command.c_str());
  const std::string message = read_text(box / "err.txt");
  ASSERT_TRUE(WIFEXITED(status)) << "killed: " << message;
  EXPECT_EQ(WEXITSTATUS(status), 1) << message;
  EXPECT_EQ(message.rfind("internal error: out of memory", 0), 0u) << message;
}
#endif

}  // namespace
}  // namespace lcform
