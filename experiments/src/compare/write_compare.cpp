// Writing a suite's outputs all or nothing, as write_run does for one run:
// everything goes into a staging folder beside the destination and only a
// complete set (plots included) is moved into place.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "format.hpp"
#include "lcform/experiments/compare.hpp"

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
  if (const char* p = std::getenv("LCFORM_COMPARE_PLOT_SCRIPT")) return p;
  return std::string(LCFORM_SOURCE_DIR) + "/experiments/plot/plot_compare.py";
}

/// paths/<family>_<seed index>_<method>.csv (t, robot, x, y of every robot)
/// and paths/<family>_<seed index>.world.json for the seeds that kept a path.
void write_paths(const fs::path& dir, const Suite& suite, const SuiteResults& results) {
  fs::create_directories(dir);
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    const int kept = std::min(suite.plot_seeds, suite.families[j].seeds);
    for (int k = 0; k < kept; ++k)
      write_text(dir / (suite.families[j].name + "_" + std::to_string(k) + ".world.json"),
                 world_json(results.worlds[j][static_cast<std::size_t>(k)]));
  }
  for (const EpisodeResult& e : results.episodes) {
    if (e.path.empty()) continue;
    std::ostringstream csv;
    csv << "t,robot,x,y\n";
    for (const PathSample& p : e.path)
      csv << detail::num(p.t) << ',' << p.robot << ',' << detail::num(p.x) << ',' << detail::num(p.y) << '\n';
    write_text(dir / (suite.families[static_cast<std::size_t>(e.family)].name + "_" + std::to_string(e.seed_index) +
                      "_" + suite.methods[static_cast<std::size_t>(e.method)].name + ".csv"),
               csv.str());
  }
}

}  // namespace

void draw_compare_figures(const fs::path& dir) {
  const std::string python = python_interpreter();
  const std::string script = plot_script();
  const std::string folder = dir.string();
  std::vector<char*> argv = {const_cast<char*>(python.c_str()), const_cast<char*>(script.c_str()),
                             const_cast<char*>(folder.c_str()), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + python + " to draw the plots (set LCFORM_PYTHON, or use --no-plots)");
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("drawing the plots failed (" + python + " " + script +
                             "; needs matplotlib: apt-get install python3-matplotlib, or use --no-plots)");
}

void write_compare(const fs::path& dir, const Suite& suite, const SuiteResults& results,
                   const CompareWriteOptions& options) {
  const fs::path target = fs::absolute(dir).lexically_normal();
  const fs::path parent = target.parent_path();
  fs::create_directories(parent);
  const fs::path staging = parent / (target.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(staging);
  fs::create_directories(staging);
  try {
    write_text(staging / "results.csv", results_csv(suite, results));
    write_text(staging / "report.md", report_markdown(suite, results));
    write_text(staging / "benchmark.log", benchmark_log(suite, results));
    write_paths(staging / "paths", suite, results);
    if (options.figures) draw_compare_figures(staging);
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
