// Writing a run's outputs all or nothing: everything goes into a staging
// folder beside the destination, and only a complete set is moved into place
// (a rename on the same file system). On any failure the staging folder is
// removed and the destination is left as it was.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "csv_writers.hpp"
#include "lcform/experiments/run.hpp"

extern char** environ;

namespace lcform::experiments {

namespace fs = std::filesystem;

namespace {

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string python_interpreter() {
  if (const char* p = std::getenv("LCFORM_PYTHON")) return p;
  // Debian's interpreter has Debian's matplotlib, whatever python3 is first on PATH.
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

std::string plot_script() {
  if (const char* p = std::getenv("LCFORM_PLOT_SCRIPT")) return p;
  return std::string(LCFORM_SOURCE_DIR) + "/experiments/plot/plot_run.py";
}

}  // namespace

void draw_figures(const fs::path& run_dir) {
  const std::string python = python_interpreter();
  const std::string script = plot_script();
  const std::string dir = run_dir.string();
  std::vector<char*> argv = {const_cast<char*>(python.c_str()), const_cast<char*>(script.c_str()),
                             const_cast<char*>(dir.c_str()), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + python + " to draw the figures (set LCFORM_PYTHON, or use --no-plots)");
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("drawing the figures failed (" + python + " " + script +
                             "; needs matplotlib: apt-get install python3-matplotlib, or use --no-plots)");
}

void write_run(const fs::path& dir, const RunResult& run, const WriteOptions& options) {
  const fs::path target = fs::absolute(dir).lexically_normal();
  const fs::path parent = target.parent_path();
  fs::create_directories(parent);
  const fs::path staging = parent / (target.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(staging);
  fs::create_directories(staging);
  try {
    write_trajectory_csv(staging / "trajectory.csv", run);
    write_leader_csv(staging / "leader.csv", run);
    write_formation_csv(staging / "formation.csv", run);
    write_text(staging / "scenario.resolved.yaml", run.resolved_yaml);
    write_text(staging / "summary.json", summary_json(run));
    if (options.figures) draw_figures(staging);
    // Swap the complete set into place.
    const fs::path old = parent / (target.filename().string() + ".old-" + std::to_string(::getpid()));
    const bool had_old = fs::exists(target);
    if (had_old) fs::rename(target, old);
    try {
      fs::rename(staging, target);
    } catch (...) {
      if (had_old) fs::rename(old, target);
      throw;
    }
    if (had_old) fs::remove_all(old);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw;
  }
}

}  // namespace lcform::experiments
