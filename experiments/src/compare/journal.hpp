// The journal of a suite's run: its results streamed to the staging folder
// as episodes finish, so that a suite of any length is held on disk, not in
// memory, and a killed run continues where it stopped (`--resume`). Private
// to src/compare.
//
// The file `journal` (the name the output folders reserve for a resumable
// command: a staging folder holding one is never removed by another write)
// is JSON Lines, appended with one write per record:
//   {"lcform_journal": 1, "version", "suite_hash", "shard", "episodes", "suite"}   the header, first
//   {"w": group, "file": "<family>_<seed>.world.json", "text": ...}               a saved world (plot seeds)
//   {"e": episode, "row": <results.csv row>, "fe": <formation_errors.csv rows>, "path": <paths/ csv>}
// in the order episodes finish. A record cut short by a kill is the last
// line and is dropped on resume (that episode runs again); the final outputs
// are rebuilt from the records (ResultsBuilder), so they are those of an
// unbroken run. The file is locked (an open-file-description lock, which
// NFS also honours) while a process writes it: a journal in use is never resumed.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "assemble.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "engine.hpp"
#include "plan.hpp"

namespace lcform::experiments::detail {

// The name output_folder.hpp reserves for a resumable command's state.
inline constexpr const char* kJournalFile = kJournalName;

struct JournalHeader {
  std::string version;       // lcform_build_version()
  std::string suite_hash;    // suite_hash()
  std::string suite_name;
  ShardSpec shard;
  std::size_t episodes = 0;  // in the slice
  nlohmann::json suite;      // suite_to_json()
};

/// The journal is locked by a running process.
class JournalBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Journal {
 public:
  /// A new journal in `folder` holding `header`; locked. Throws std::runtime_error.
  static std::unique_ptr<Journal> create(const std::filesystem::path& folder, const JournalHeader& header);
  /// Reads only the header of the journal in `folder` (no lock); throws std::runtime_error.
  static JournalHeader read_header(const std::filesystem::path& folder);
  /// Opens the journal in `folder` to continue it: locks it (JournalBusy if
  /// another process holds it), adds every complete record to `builder`
  /// and cuts off a record left unfinished by a kill. Throws std::runtime_error
  /// for a journal that is not one (or not this suite's: `builder` refuses its rows).
  static std::unique_ptr<Journal> resume(const std::filesystem::path& folder, ResultsBuilder& builder);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  const JournalHeader& header() const { return header_; }
  const std::filesystem::path& file() const { return file_; }
  /// Appends whole records (each a line) with one write. Throws std::runtime_error.
  void append(const std::string& records);
  /// The journal's folder was renamed (the file stays open and locked).
  void moved_to(const std::filesystem::path& folder) { file_ = folder / kJournalFile; }
  /// Closes and removes the file (the run's outputs are complete).
  void remove();

 private:
  Journal() = default;
  std::filesystem::path file_;
  int fd_ = -1;
  JournalHeader header_;
};

/// The record of a finished episode (one line).
std::string episode_record(const Suite& suite, std::size_t episode, const EpisodeResult& e);
/// The record of a group's world when its file is saved (plot seeds), else empty.
std::string world_record(const Suite& suite, const SuitePlan& plan, std::size_t group, const FamilyWorld& world);
/// Adds the records in `lines` (one or more lines) to `builder`; throws std::runtime_error naming `where`.
void add_records(ResultsBuilder& builder, const std::string& lines, const std::string& where);

/// The sink of a run: every world and episode goes to the journal and the
/// builder (the same records, read back as a resume would read them).
class JournalSink : public EpisodeSink {
 public:
  JournalSink(const Suite& suite, const SuitePlan& plan, Journal& journal, ResultsBuilder& builder,
              ProgressCallback progress, std::size_t total)
      : suite_(suite), plan_(plan), journal_(journal), builder_(builder), progress_(std::move(progress)), total_(total) {}
  void world(std::size_t group, const FamilyWorld& world) override;
  void episode(std::size_t index, EpisodeResult&& e) override;
  /// Records that another process ran (an MPI rank's), as they came.
  void records(const std::string& lines, const std::string& where);

 private:
  const Suite& suite_;
  const SuitePlan& plan_;
  Journal& journal_;
  ResultsBuilder& builder_;
  ProgressCallback progress_;
  std::size_t total_;
};

}  // namespace lcform::experiments::detail
