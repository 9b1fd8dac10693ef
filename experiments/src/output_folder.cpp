// Output folders (output_folder.hpp): the manifest, the checks of a
// destination, the staging folder and its move into place, leftovers of
// killed writes, and the figure scripts.
#include "lcform/experiments/output_folder.hpp"

#include <fcntl.h>
#include <pwd.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <vector>

#include "lcform/experiments/data_files.hpp"

extern char** environ;

namespace lcform::experiments {

namespace fs = std::filesystem;

namespace {

std::string& output_command() {
  static std::string command = "lcform";
  return command;
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "host";
  std::string host(buf);
  // Only characters that are safe in a file name (and no '-', which separates the parts).
  for (char& c : host)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.')) c = '_';
  return host.empty() ? "host" : host;
}

std::string random_token() {
  std::random_device device;
  const std::uint64_t bits = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(bits));
  return buf;
}

/// `dir` made absolute and lexically normal, without a trailing slash.
fs::path normal(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (!p.has_filename() && p != p.root_path()) p = p.parent_path();
  return p;
}

[[noreturn]] void refuse(const fs::path& shown, const std::string& why) {
  throw OutputRefused("the output folder '" + shown.string() + "' " + why +
                      ". lcform writes only into folders it made and replaces only what it wrote: choose another "
                      "--out, or remove it by hand");
}

struct Manifest {
  bool found = false;
  std::string problem;          // non-empty: not a manifest of lcform
  std::set<std::string> files;  // relative paths
  std::set<std::string> folders;
};

Manifest read_manifest(const fs::path& dir) {
  Manifest m;
  const fs::path file = dir / kManifestName;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(file, ec);
  if (ec || !fs::exists(st)) return m;
  m.found = true;
  if (!fs::is_regular_file(st) || fs::file_size(file, ec) > (16u << 20)) {
    m.problem = std::string("has a ") + kManifestName + " that is not lcform's";
    return m;
  }
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("lcform", std::string()) != "output folder" ||
      !j.contains("files") || !j["files"].is_array()) {
    m.problem = std::string("has a ") + kManifestName + " that is not lcform's";
    return m;
  }
  for (const auto& f : j["files"])
    if (f.is_string()) m.files.insert(f.get<std::string>());
  if (j.contains("folders") && j["folders"].is_array())
    for (const auto& f : j["folders"])
      if (f.is_string()) m.folders.insert(f.get<std::string>());
  return m;
}

/// Entries under `dir` that `m` does not list (symbolic links and other
/// non-files always count), at most `limit` of them, and their count.
std::vector<std::string> unlisted_entries(const fs::path& dir, const Manifest& m, std::size_t limit, std::size_t* count) {
  std::vector<std::string> out;
  *count = 0;
  std::vector<fs::path> todo{dir};
  while (!todo.empty()) {
    const fs::path here = todo.back();
    todo.pop_back();
    std::error_code ec;
    for (fs::directory_iterator it(here, ec), end; !ec && it != end; it.increment(ec)) {
      const fs::path rel = it->path().lexically_relative(dir);
      const std::string name = rel.generic_string();
      const fs::file_status st = it->symlink_status(ec);
      bool listed = false;
      if (fs::is_symlink(st)) {
        listed = false;
      } else if (fs::is_directory(st)) {
        listed = m.folders.count(name) > 0;
        if (listed) todo.push_back(it->path());
      } else if (fs::is_regular_file(st)) {
        listed = m.files.count(name) > 0 || name == kManifestName;
      }
      if (!listed) {
        ++*count;
        if (out.size() < limit) out.push_back(name);
      }
    }
  }
  return out;
}

/// Every file and folder under `dir`, relative, for its manifest.
void list_tree(const fs::path& dir, std::vector<std::string>* files, std::vector<std::string>* folders) {
  for (fs::recursive_directory_iterator it(dir), end; it != end; ++it) {
    const std::string name = it->path().lexically_relative(dir).generic_string();
    const fs::file_status st = it->symlink_status();
    if (fs::is_directory(st)) folders->push_back(name);
    else if (name != kManifestName) files->push_back(name);
  }
  std::sort(files->begin(), files->end());
  std::sort(folders->begin(), folders->end());
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_manifest(const fs::path& dir, const std::vector<std::string>& files, const std::vector<std::string>& folders) {
  nlohmann::json j;
  j["lcform"] = "output folder";
  j["version"] = LCFORM_VERSION;
  j["command"] = output_command();
  j["host"] = host_name();
  j["written"] = utc_now();
  j["note"] = "written by lcform; it replaces this folder only while it holds nothing but these files";
  j["files"] = files;
  j["folders"] = folders;
  write_text_file(dir / kManifestName, j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

/// `inner` is `outer` or lies below it (both canonical).
bool inside(const fs::path& inner, const fs::path& outer) {
  const std::string i = inner.string(), o = outer.string();
  return i == o || (i.size() > o.size() && i.compare(0, o.size(), o) == 0 && (o.back() == '/' || i[o.size()] == '/'));
}

/// Removes, from an old output folder, the files and folders its manifest
/// lists (never anything else), then the folder if it is empty. True if it is gone.
bool remove_listed(const fs::path& dir) {
  const Manifest m = read_manifest(dir);
  std::error_code ec;
  if (m.found && m.problem.empty()) {
    for (const std::string& f : m.files) {
      const fs::path p = dir / f;
      if (fs::is_regular_file(fs::symlink_status(p, ec))) fs::remove(p, ec);
    }
    std::vector<std::string> folders(m.folders.begin(), m.folders.end());
    std::sort(folders.begin(), folders.end(), [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
    for (const std::string& f : folders) fs::remove(dir / f, ec);  // only if empty
    fs::remove(dir / kManifestName, ec);
  }
  fs::remove(dir, ec);  // only if empty
  return !fs::exists(fs::symlink_status(dir, ec));
}

/// What is left of an old folder after remove_listed is the user's: kept, beside.
void keep_unlisted(const fs::path& old, const fs::path& target) {
  const fs::path kept = target.parent_path() / (target.filename().string() + ".lcform-unlisted-" + random_token());
  std::error_code ec;
  fs::rename(old, kept, ec);
  std::cerr << "warning: files that appeared in '" << target.string()
            << "' while lcform replaced it were kept in '" << (ec ? old : kept).string() << "'\n";
}

bool process_gone(long pid) { return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

/// The host and process id of a staging suffix `<host>-<pid>-<token>`; false if it is not one.
bool parse_owner(const std::string& rest, std::string* host, long* pid) {
  const std::size_t last = rest.rfind('-');
  if (last == std::string::npos || last == 0) return false;
  const std::size_t before = rest.rfind('-', last - 1);
  if (before == std::string::npos) return false;
  const std::string pid_text = rest.substr(before + 1, last - before - 1);
  char* pid_end = nullptr;
  *pid = std::strtol(pid_text.c_str(), &pid_end, 10);
  *host = rest.substr(0, before);
  return !pid_text.empty() && *pid_end == '\0' && last + 1 < rest.size();
}

fs::path fresh_staging_path(const fs::path& target) {
  const std::string suffix = host_name() + "-" + std::to_string(::getpid()) + "-" + random_token();
  return target.parent_path() / (target.filename().string() + ".lcform-staging-" + suffix);
}

/// Leftovers of killed writes to `target`: staging folders (and old folders
/// of an interrupted swap) of this host whose process is gone and that hold
/// no journal.
void remove_leftovers(const fs::path& target) {
  const fs::path parent = target.parent_path();
  const std::string name = target.filename().string();
  const std::string host = host_name();
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string entry = it->path().filename().string();
    bool staging = false;
    std::string rest;
    for (const char* kind : {".lcform-staging-", ".lcform-old-"}) {
      const std::string prefix = name + kind;
      if (entry.size() > prefix.size() && entry.compare(0, prefix.size(), prefix) == 0) {
        staging = std::string(kind) == ".lcform-staging-";
        rest = entry.substr(prefix.size());
      }
    }
    if (rest.empty()) continue;
    std::string their_host;
    long pid = 0;
    if (!parse_owner(rest, &their_host, &pid) || their_host != host || !process_gone(pid)) continue;
    std::error_code e2;
    if (!fs::is_directory(fs::symlink_status(it->path(), e2))) continue;
    if (fs::exists(fs::symlink_status(it->path() / kJournalName, e2))) continue;  // a resumable command's state
    if (staging) {
      if (fs::exists(fs::symlink_status(it->path() / kStagingMarkerName, e2))) fs::remove_all(it->path(), e2);
    } else {
      remove_listed(it->path());
    }
  }
}

}  // namespace

void set_output_command(const std::string& command) { output_command() = command; }

fs::path make_staging_folder(const fs::path& dir) {
  const fs::path target = normal(dir);
  fs::create_directories(target.parent_path());
  const fs::path staging = fresh_staging_path(target);
  fs::create_directory(staging);
  write_text_file(staging / kStagingMarkerName, "lcform staging folder for " + target.string() + "\n");
  return staging;
}

std::string output_folder_problem(const fs::path& dir) {
  const Manifest m = read_manifest(dir);
  if (!m.found)
    return std::string("is a folder that lcform did not write (it has no ") + kManifestName +
           "; folders written before lcform kept manifests have none either)";
  if (!m.problem.empty()) return m.problem;
  std::size_t count = 0;
  const std::vector<std::string> extra = unlisted_entries(dir, m, 3, &count);
  if (count == 0) return {};
  std::string names;
  for (const std::string& e : extra) names += (names.empty() ? "'" : ", '") + e + "'";
  return "holds " + std::to_string(count) + " file(s) that lcform did not write (" + names +
         (count > extra.size() ? ", ..." : "") + ")";
}

void check_output_destination(const fs::path& dir) {
  if (dir.empty()) throw OutputRefused("the output folder is empty: give --out a folder name");
  const fs::path target = normal(dir);
  std::error_code ec;
  if (target == target.root_path()) refuse(dir, "is the root folder");
  const fs::path cwd = fs::weakly_canonical(fs::current_path(ec), ec);
  const fs::path canonical = fs::weakly_canonical(target, ec);
  if (!cwd.empty() && inside(cwd, canonical))
    refuse(dir, same_file(cwd, canonical) ? "is the current folder" : "holds the current folder");
  std::vector<fs::path> homes;
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') homes.emplace_back(h);
  if (const passwd* pw = ::getpwuid(::getuid()); pw != nullptr && pw->pw_dir != nullptr) homes.emplace_back(pw->pw_dir);
  for (const fs::path& home : homes) {
    const fs::path h = fs::weakly_canonical(home, ec);
    if (!h.empty() && inside(h, canonical)) refuse(dir, same_file(h, canonical) ? "is the home folder" : "holds the home folder");
  }
  struct stat st {};
  if (::lstat(target.c_str(), &st) != 0) {
    if (errno != ENOENT && errno != ENOTDIR) refuse(dir, std::string("cannot be examined (") + std::strerror(errno) + ")");
    // A new folder: not inside another output folder (that one would then
    // hold a file its manifest does not list).
    for (fs::path p = target.parent_path(); !p.empty(); p = p.parent_path()) {
      if (fs::exists(fs::symlink_status(p, ec))) {
        if (read_manifest(p).found)
          refuse(dir, "would be a new folder inside the output folder '" + p.string() + "' of an earlier command");
        break;
      }
      if (p == p.root_path()) break;
    }
    return;
  }
  if (S_ISLNK(st.st_mode)) {
    const fs::path to = fs::read_symlink(target, ec);
    refuse(dir, "is a symbolic link" + (ec ? std::string() : " (to '" + to.string() + "')"));
  }
  if (S_ISREG(st.st_mode)) refuse(dir, "is a file, not a folder");
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) refuse(dir, "is a device, not a folder");
  if (!S_ISDIR(st.st_mode)) refuse(dir, "is not a folder (a pipe or socket)");
  if (const std::string why = output_folder_problem(target); !why.empty()) refuse(dir, why);
}

void move_staging_folder_into_place(const fs::path& dir, const fs::path& staging) {
  const fs::path target = normal(dir);
  const fs::path parent = target.parent_path();
  const std::string suffix = staging.filename().string().substr(target.filename().string().size() + 16);
  std::error_code gone;
  fs::remove(staging / kStagingMarkerName, gone);
  std::vector<std::string> files, folders;
  list_tree(staging, &files, &folders);
  write_manifest(staging, files, folders);
  // Again, just before the move: the destination may have changed meanwhile.
  check_output_destination(dir);
  struct stat st {};
  if (::lstat(target.c_str(), &st) != 0) {
    if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) != 0) {
      if (errno != EINVAL && errno != ENOSYS)
        throw std::runtime_error("cannot move the results into " + target.string() + ": " + std::strerror(errno));
      fs::rename(staging, target);  // a file system without renameat2 flags
    }
    return;
  }
  // Swap the complete set into place: the destination never goes missing.
  fs::path old = staging;
  if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS)
      throw std::runtime_error("cannot move the results into " + target.string() + ": " + std::strerror(errno));
    old = parent / (target.filename().string() + ".lcform-old-" + suffix);
    fs::rename(target, old);
    try {
      fs::rename(staging, target);
    } catch (...) {
      fs::rename(old, target);
      throw;
    }
  }
  // `old` now holds the earlier folder: remove what its manifest lists, keep anything else.
  if (!remove_listed(old)) keep_unlisted(old, target);
}

void write_folder_atomically(const fs::path& dir, const std::function<void(const fs::path& staging)>& fill) {
  check_output_destination(dir);
  const fs::path target = normal(dir);
  fs::create_directories(target.parent_path());
  remove_leftovers(target);
  const fs::path staging = make_staging_folder(target);
  try {
    fill(staging);
    // Throws only while `staging` is still the staging folder (nothing after the move throws).
    move_staging_folder_into_place(dir, staging);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw;
  }
}

void remove_staging_leftovers(const fs::path& dir) { remove_leftovers(normal(dir)); }

StagingOwner staging_owner(const fs::path& dir, const fs::path& folder) {
  StagingOwner o;
  const std::string prefix = normal(dir).filename().string() + ".lcform-staging-";
  const std::string name = folder.filename().string();
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return o;
  if (!parse_owner(name.substr(prefix.size()), &o.host, &o.pid)) return o;
  o.found = true;
  o.this_host = o.host == host_name();
  o.alive = o.this_host && o.pid > 0 && !process_gone(o.pid);
  return o;
}

std::vector<fs::path> journal_staging_folders(const fs::path& dir) {
  const fs::path target = normal(dir);
  std::vector<fs::path> out;
  std::error_code ec;
  for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    if (!staging_owner(target, it->path()).found) continue;
    std::error_code e2;
    if (!fs::is_directory(fs::symlink_status(it->path(), e2))) continue;
    if (fs::is_regular_file(fs::symlink_status(it->path() / kJournalName, e2))) out.push_back(it->path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

fs::path take_over_staging_folder(const fs::path& dir, const fs::path& folder) {
  const fs::path taken = fresh_staging_path(normal(dir));
  std::error_code ec;
  fs::rename(folder, taken, ec);
  if (ec) throw std::runtime_error("cannot take over " + folder.string() + ": " + ec.message());
  return taken;
}

void add_to_manifest(const fs::path& dir, const std::vector<std::string>& added) {
  const Manifest m = read_manifest(dir);
  if (!m.found || !m.problem.empty()) throw OutputRefused("'" + dir.string() + "' is not an output folder of lcform");
  std::set<std::string> files = m.files;
  files.insert(added.begin(), added.end());
  std::ifstream in(dir / kManifestName);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(text.str());
  j["files"] = std::vector<std::string>(files.begin(), files.end());
  const fs::path tmp = dir / (std::string(kManifestName) + ".tmp-" + random_token());
  write_text_file(tmp, j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  fs::rename(tmp, dir / kManifestName);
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

/// The last `count` non-empty lines of `text`.
std::string tail_lines(const std::string& text, std::size_t count) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
  std::string out;
  for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i)
    out += (out.empty() ? "" : "\n") + lines[i];
  return out;
}

}  // namespace

void write_file_atomically(const fs::path& path, const std::function<void(const fs::path& staging)>& fill) {
  const fs::path target = normal(path);
  const fs::path parent = target.parent_path();
  const std::string name = target.filename().string();
  // Only what lcform wrote is replaced: an existing file must be listed in
  // the manifest of the output folder it lies in.
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  const Manifest m = read_manifest(parent);
  const bool in_output_folder = m.found && m.problem.empty();
  if (fs::exists(st)) {
    if (fs::is_symlink(st)) refuse(path, "is a symbolic link");
    if (fs::is_directory(st)) refuse(path, "is a folder, not a file");
    if (!fs::is_regular_file(st)) refuse(path, "is a device or another special file");
    if (!in_output_folder || m.files.count(name) == 0)
      refuse(path, "is a file that lcform did not write (it is listed in no output folder's manifest)");
  }
  fs::create_directories(parent);
  const fs::path staging = parent / (target.stem().string() + ".lcform-staging-" + host_name() + "-" +
                                     std::to_string(::getpid()) + "-" + random_token() + target.extension().string());
  try {
    fill(staging);
    if (!fs::is_regular_file(staging)) throw std::runtime_error("nothing was written for " + target.string());
    fs::rename(staging, target);
  } catch (...) {
    fs::remove(staging, ec);
    throw;
  }
  if (in_output_folder && m.files.count(name) == 0) add_to_manifest(parent, {name});
}

void run_figure_script(const std::string& script_name, const char* override_variable, const fs::path& folder,
                       const std::vector<std::string>& extra_args) {
  const std::string python = python_interpreter();
  const char* override_path = override_variable != nullptr ? std::getenv(override_variable) : nullptr;
  const std::string script =
      override_path != nullptr ? override_path : data_file("plot/" + script_name).string();
  const std::string dir = folder.string();
  std::vector<char*> argv = {const_cast<char*>(python.c_str()), const_cast<char*>(script.c_str()),
                             const_cast<char*>(dir.c_str())};
  for (const std::string& a : extra_args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // The script's error output goes to a temporary file, so that a failure
  // says what went wrong (not a guess).
  char errors_path[] = "/tmp/lcform-plot-XXXXXX";
  const int errors_fd = ::mkstemp(errors_path);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  if (errors_fd >= 0) posix_spawn_file_actions_adddup2(&actions, errors_fd, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  std::string errors;
  auto read_errors = [&] {
    if (errors_fd < 0) return;
    ::lseek(errors_fd, 0, SEEK_SET);
    char buf[4096];
    ssize_t n = 0;
    while ((n = ::read(errors_fd, buf, sizeof buf)) > 0 && errors.size() < (1u << 20)) errors.append(buf, static_cast<std::size_t>(n));
    ::close(errors_fd);
    ::unlink(errors_path);
  };
  if (rc != 0) {
    read_errors();
    throw std::runtime_error("cannot start " + python + " to draw the figures (set LCFORM_PYTHON, or use --no-plots)");
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  read_errors();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string why = tail_lines(errors, 3);
    std::string hint = "use --no-plots to skip the figures";
    if (errors.find("No module named 'matplotlib'") != std::string::npos ||
        errors.find("No module named 'numpy'") != std::string::npos)
      hint = "needs matplotlib and numpy: apt-get install python3-matplotlib python3-numpy, or use --no-plots";
    throw std::runtime_error("drawing the figures failed (" + python + " " + script + ")" +
                             (why.empty() ? std::string() : ":\n" + why) + "\n" + hint);
  }
}

}  // namespace lcform::experiments
