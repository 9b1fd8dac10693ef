// The journal of a run (journal.hpp).
#include "journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "rows.hpp"

namespace lcform::experiments::detail {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json header_json(const JournalHeader& h) {
  return {{"lcform_journal", 1},     {"version", h.version},   {"suite_hash", h.suite_hash},
          {"suite_name", h.suite_name}, {"shard", h.shard.text()}, {"episodes", h.episodes},
          {"suite", h.suite}};
}

JournalHeader header_from(const std::string& line, const fs::path& file) {
  const json j = json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("lcform_journal", 0) != 1)
    throw std::runtime_error(file.string() + " is not a journal of lcform compare");
  JournalHeader h;
  try {
    h.version = j.at("version").get<std::string>();
    h.suite_hash = j.at("suite_hash").get<std::string>();
    h.suite_name = j.at("suite_name").get<std::string>();
    if (!parse_shard(j.at("shard").get<std::string>(), &h.shard)) throw std::runtime_error("bad shard");
    h.episodes = j.at("episodes").get<std::size_t>();
    h.suite = j.at("suite");
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": its header is not a journal's (" + e.what() + ")");
  }
  return h;
}

void write_all(int fd, const std::string& text, const fs::path& file) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("cannot write " + file.string() + ": " + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}

/// An exclusive lock on the whole file, held until the descriptor is closed.
bool lock(int fd) {
  struct flock l {};
  l.l_type = F_WRLCK;
  l.l_whence = SEEK_SET;
  return ::fcntl(fd, F_OFD_SETLK, &l) == 0;
}

}  // namespace

std::unique_ptr<Journal> Journal::create(const fs::path& folder, const JournalHeader& header) {
  std::unique_ptr<Journal> j(new Journal);
  j->file_ = folder / kJournalFile;
  j->header_ = header;
  j->fd_ = ::open(j->file_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
  if (j->fd_ < 0) throw std::runtime_error("cannot create " + j->file_.string() + ": " + std::strerror(errno));
  if (!lock(j->fd_)) throw std::runtime_error("cannot lock " + j->file_.string() + ": " + std::strerror(errno));
  j->append(header_json(header).dump() + "\n");
  return j;
}

JournalHeader Journal::read_header(const fs::path& folder) {
  const fs::path file = folder / kJournalFile;
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line) || in.eof()) throw std::runtime_error(file.string() + " has no header");
  return header_from(line, file);
}

std::unique_ptr<Journal> Journal::resume(const fs::path& folder, ResultsBuilder& builder) {
  std::unique_ptr<Journal> j(new Journal);
  j->file_ = folder / kJournalFile;
  j->fd_ = ::open(j->file_.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  if (j->fd_ < 0) throw std::runtime_error("cannot open " + j->file_.string() + ": " + std::strerror(errno));
  if (!lock(j->fd_)) {
    if (errno == EAGAIN || errno == EACCES)
      throw JournalBusy(j->file_.string() + " is being written by a running lcform compare");
    throw std::runtime_error("cannot lock " + j->file_.string() + ": " + std::strerror(errno));
  }
  std::ifstream in(j->file_, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || in.eof()) throw std::runtime_error(j->file_.string() + " has no header");
  j->header_ = header_from(line, j->file_);
  std::uint64_t good = line.size() + 1;  // bytes of complete records
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    const bool complete = !in.eof();  // ended by a line break
    const std::string where = j->file_.string() + " line " + std::to_string(number);
    if (!complete) break;  // a record cut short by a kill: dropped, its episode runs again
    add_records(builder, line + "\n", where);
    good += line.size() + 1;
  }
  if (::ftruncate(j->fd_, static_cast<off_t>(good)) != 0)
    throw std::runtime_error("cannot cut the unfinished record off " + j->file_.string() + ": " + std::strerror(errno));
  return j;
}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(const std::string& records) {
  if (fd_ < 0) throw std::runtime_error(file_.string() + " is closed");
  write_all(fd_, records, file_);
}

void Journal::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::error_code ignored;
  fs::remove(file_, ignored);
}

std::string episode_record(const Suite& suite, std::size_t episode, const EpisodeResult& e) {
  json j = {{"e", episode}, {"row", results_row(suite, e)}, {"fe", formation_error_rows(suite, e)}};
  if (!e.path.empty()) j["path"] = path_csv(e);
  return j.dump() + "\n";
}

std::string world_record(const Suite& suite, const SuitePlan& plan, std::size_t group, const FamilyWorld& world) {
  const int j = plan.family(group), k = plan.seed_index(group);
  if (k >= suite.plot_seeds) return {};
  return json({{"w", group}, {"file", world_file_name(suite, j, k)}, {"text", world_json(world)}}).dump() + "\n";
}

void add_records(ResultsBuilder& builder, const std::string& lines, const std::string& where) {
  std::size_t start = 0;
  while (start < lines.size()) {
    const std::size_t end = lines.find('\n', start);
    if (end == std::string::npos) throw std::runtime_error(where + ": a record without its line break");
    const json j = json::parse(lines.begin() + static_cast<std::ptrdiff_t>(start),
                               lines.begin() + static_cast<std::ptrdiff_t>(end), nullptr, false);
    start = end + 1;
    if (j.is_discarded() || !j.is_object()) throw std::runtime_error(where + ": not a journal record");
    try {
      if (j.contains("e")) {
        const std::size_t episode = builder.add_row(j.at("row").get<std::string>(), where);
        if (j.at("e").get<std::size_t>() != episode) throw std::runtime_error(where + ": the record's episode is not its row's");
        builder.add_formation_rows(j.at("fe").get<std::string>(), where);
        if (j.contains("path"))
          builder.add_path_file(path_file_name(builder.suite(), builder.episode(episode)), j.at("path").get<std::string>());
      } else if (j.contains("w")) {
        // The file's name is the group's (never a name from the file).
        const std::size_t g = j.at("w").get<std::size_t>();
        const SuitePlan& plan = builder.plan();
        if (g >= plan.groups()) throw std::runtime_error(where + ": no such family seed");
        builder.add_path_file(world_file_name(builder.suite(), plan.family(g), plan.seed_index(g)),
                              j.at("text").get<std::string>());
      } else {
        throw std::runtime_error(where + ": neither an episode nor a world");
      }
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(where + ": not a journal record (" + e.what() + ")");
    }
  }
}

void JournalSink::world(std::size_t group, const FamilyWorld& world) {
  const std::string record = world_record(suite_, plan_, group, world);
  if (record.empty()) return;
  journal_.append(record);
  add_records(builder_, record, journal_.file().string());
}

void JournalSink::episode(std::size_t index, EpisodeResult&& e) {
  const std::string record = episode_record(suite_, index, e);
  journal_.append(record);
  add_records(builder_, record, journal_.file().string());
  if (progress_) progress_(builder_.count(), total_);
}

void JournalSink::records(const std::string& lines, const std::string& where) {
  journal_.append(lines);
  add_records(builder_, lines, where);
  if (progress_) progress_(builder_.count(), total_);
}

}  // namespace lcform::experiments::detail
