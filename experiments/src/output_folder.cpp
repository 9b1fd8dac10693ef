#include "lcform/experiments/output_folder.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace lcform::experiments {

namespace fs = std::filesystem;

void write_folder_atomically(const fs::path& dir, const std::function<void(const fs::path& staging)>& fill) {
  const fs::path target = fs::absolute(dir).lexically_normal();
  const fs::path parent = target.parent_path();
  fs::create_directories(parent);
  const std::string pid = std::to_string(::getpid());
  const fs::path staging = parent / (target.filename().string() + ".partial-" + pid);
  fs::remove_all(staging);
  fs::create_directories(staging);
  try {
    fill(staging);
    // Swap the complete set into place.
    const fs::path old = parent / (target.filename().string() + ".old-" + pid);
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

void write_text_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

namespace {

std::string python_interpreter() {
  if (const char* p = std::getenv("LCFORM_PYTHON")) return p;
  // Debian's interpreter has Debian's matplotlib, whatever python3 is first on PATH.
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

}  // namespace

void write_file_atomically(const fs::path& path, const std::function<void(const fs::path& staging)>& fill) {
  const fs::path target = fs::absolute(path).lexically_normal();
  fs::create_directories(target.parent_path());
  const fs::path staging =
      target.parent_path() / (target.stem().string() + ".partial-" + std::to_string(::getpid()) + target.extension().string());
  fs::remove(staging);
  try {
    fill(staging);
    if (!fs::is_regular_file(staging)) throw std::runtime_error("nothing was written for " + target.string());
    fs::rename(staging, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove(staging, ignored);
    throw;
  }
}

void run_figure_script(const std::string& script_name, const char* override_variable, const fs::path& folder,
                       const std::vector<std::string>& extra_args) {
  const std::string python = python_interpreter();
  const char* override_path = override_variable != nullptr ? std::getenv(override_variable) : nullptr;
  const std::string script =
      override_path != nullptr ? override_path : std::string(LCFORM_SOURCE_DIR) + "/experiments/plot/" + script_name;
  const std::string dir = folder.string();
  std::vector<char*> argv = {const_cast<char*>(python.c_str()), const_cast<char*>(script.c_str()),
                             const_cast<char*>(dir.c_str())};
  for (const std::string& a : extra_args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw std::runtime_error("cannot start " + python + " to draw the figures (set LCFORM_PYTHON, or use --no-plots)");
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("drawing the figures failed (" + python + " " + script +
                             "; needs matplotlib: apt-get install python3-matplotlib, or use --no-plots)");
}

}  // namespace lcform::experiments
