// The staging folder of a resumable compare run (run_folder.hpp).
#include "run_folder.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "journal.hpp"

namespace lcform::experiments::detail {

namespace fs = std::filesystem;

namespace {

constexpr const char* kStagingInfix = ".lcform-staging-";

fs::path normal(const fs::path& dir) {
  fs::path p = fs::absolute(dir).lexically_normal();
  if (!p.has_filename() && p != p.root_path()) p = p.parent_path();
  return p;
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "host";
  std::string host(buf);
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

fs::path staging_name(const fs::path& target) {
  return target.parent_path() / (target.filename().string() + kStagingInfix + host_name() + "-" +
                                 std::to_string(::getpid()) + "-" + random_token());
}

}  // namespace

fs::path new_staging_folder(const fs::path& dir) {
  const fs::path target = normal(dir);
  fs::create_directories(target.parent_path());
  const fs::path staging = staging_name(target);
  fs::create_directory(staging);
  return staging;
}

std::vector<fs::path> journal_folders(const fs::path& dir) {
  const fs::path target = normal(dir);
  const std::string prefix = target.filename().string() + kStagingInfix;
  std::vector<std::pair<fs::file_time_type, fs::path>> found;
  std::error_code ec;
  for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    std::error_code e2;
    if (!fs::is_directory(fs::symlink_status(it->path(), e2))) continue;
    const fs::path journal = it->path() / kJournalFile;
    if (!fs::is_regular_file(fs::symlink_status(journal, e2))) continue;
    found.emplace_back(fs::last_write_time(journal, e2), it->path());
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<fs::path> out;
  for (auto& [t, p] : found) out.push_back(std::move(p));
  return out;
}

StagingOwner staging_owner(const fs::path& folder) {
  StagingOwner o;
  const std::string name = folder.filename().string();
  const std::size_t at = name.rfind(kStagingInfix);
  if (at == std::string::npos) return o;
  const std::string rest = name.substr(at + std::string(kStagingInfix).size());  // <host>-<pid>-<token>
  const std::size_t last = rest.rfind('-');
  if (last == std::string::npos || last == 0) return o;
  const std::size_t before = rest.rfind('-', last - 1);
  if (before == std::string::npos) return o;
  o.host = rest.substr(0, before);
  o.pid = std::strtol(rest.substr(before + 1, last - before - 1).c_str(), nullptr, 10);
  o.this_host = o.host == host_name();
  o.alive = o.this_host && o.pid > 0 && (::kill(static_cast<pid_t>(o.pid), 0) == 0 || errno != ESRCH);
  return o;
}

fs::path claim_staging_folder(const fs::path& dir, const fs::path& folder) {
  const fs::path claimed = staging_name(normal(dir));
  std::error_code ec;
  fs::rename(folder, claimed, ec);
  if (ec) throw std::runtime_error("cannot take over " + folder.string() + ": " + ec.message());
  return claimed;
}

void commit_staging_folder(const fs::path& dir, const fs::path& staging) {
  const fs::path target = normal(dir);
  const fs::path old = target.parent_path() / (target.filename().string() + ".old-" + std::to_string(::getpid()));
  const bool had_old = fs::exists(target);
  if (had_old) fs::rename(target, old);
  try {
    fs::rename(staging, target);
  } catch (...) {
    if (had_old) fs::rename(old, target);
    throw;
  }
  if (had_old) fs::remove_all(old);
}

}  // namespace lcform::experiments::detail
