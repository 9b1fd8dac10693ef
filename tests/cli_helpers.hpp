// Helpers of the command-line tests: run the `lcform` program in a sandbox
// folder and take its exit code, standard output and error; checksum a
// folder tree (names, kinds, modes, contents, link targets) to show that a
// command changed nothing it should not have.
#pragma once

#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <algorithm>

namespace lcform::test {

namespace fs = std::filesystem;

struct CommandResult {
  int exit_code = -1;     // -1: killed by a signal
  int signal = 0;
  std::string out;
  std::string err;
};

inline fs::path lcform_program() { return fs::path(LCFORM_BINARY_DIR) / "lcform"; }

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A fresh, empty folder for one test.
inline fs::path sandbox(const std::string& name) {
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / "cli" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Runs `lcform <args>` in `cwd` (through /bin/sh: `args` is shell text),
/// with `env` (e.g. "HOME=/x ") before it.
inline CommandResult run_lcform(const std::string& args, const fs::path& cwd, const std::string& env = "") {
  const fs::path out = cwd.parent_path() / (cwd.filename().string() + ".stdout");
  const fs::path err = cwd.parent_path() / (cwd.filename().string() + ".stderr");
  const std::string command = "cd '" + cwd.string() + "' && " + env + "'" + lcform_program().string() + "' " + args +
                              " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(command.c_str());
  CommandResult r;
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = read_text(out);
  r.err = read_text(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

/// FNV-1a 64 of a tree: every entry's relative path, kind, permission bits,
/// and a file's bytes or a link's target, in sorted order. Symbolic links
/// are not followed.
inline std::uint64_t tree_checksum(const fs::path& root) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&h](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
    h ^= 0xff;
    h *= 1099511628211ull;
  };
  std::vector<fs::path> entries;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(root, ec))) return 0;
  for (fs::recursive_directory_iterator it(root, fs::directory_options::none, ec), end; !ec && it != end; it.increment(ec))
    entries.push_back(it->path());
  std::sort(entries.begin(), entries.end());
  for (const fs::path& p : entries) {
    struct stat st {};
    ::lstat(p.c_str(), &st);
    add(p.lexically_relative(root).string());
    add(std::to_string(st.st_mode));
    // Large (sparse) inputs of the tests by size and time, the rest by content.
    if (S_ISREG(st.st_mode) && st.st_size > (16 << 20)) add(std::to_string(st.st_size) + "@" + std::to_string(st.st_mtime));
    else if (S_ISREG(st.st_mode)) add(read_text(p));
    if (S_ISLNK(st.st_mode)) add(fs::read_symlink(p, ec).string());
  }
  return h;
}

/// A folder of the user's files, to be left exactly as it is.
inline void make_decoy(const fs::path& dir) {
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "notes.txt") << "the user's notes\n";
  std::ofstream(dir / "data.csv") << "a,b\n1,2\n";
  std::ofstream(dir / "sub" / "thesis.tex") << "\\documentclass{article}\n";
}

inline std::string paper_scenario() { return std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml"; }

}  // namespace lcform::test
