// The rows of results.csv and formation_errors.csv and the files of paths/,
// written one episode at a time and read back exactly: every number is the
// shortest text that reads back as the same double (format.hpp), so the
// outputs rebuilt from rows (merged shards, the journal of a long or resumed
// run) are those of the run itself, bit for bit. Private to src/compare.
#pragma once

#include <cstddef>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "lcform/experiments/compare.hpp"

namespace lcform::experiments::detail {

/// results.csv's header line (with its line break).
std::string results_header();
/// One episode's row of results.csv (with its line break).
std::string results_row(const Suite& suite, const EpisodeResult& e);
/// formation_errors.csv's header line, and one episode's rows (one per follower and constraint).
std::string formation_errors_header();
std::string formation_error_rows(const Suite& suite, const EpisodeResult& e);

/// paths/<family>_<seed>.world.json and paths/<family>_<seed>_<method>.csv (names relative to paths/).
std::string world_file_name(const Suite& suite, int family, int seed_index);
std::string path_file_name(const Suite& suite, const EpisodeResult& e);
/// The saved path of an episode as paths/ holds it: t,robot,x,y.
std::string path_csv(const EpisodeResult& e);

/// RFC 4180 records from a stream (quoted fields may hold commas, quotes and
/// line breaks), one record at a time.
class CsvReader {
 public:
  explicit CsvReader(std::istream& in) : in_(in) {}
  /// The next record's fields; false at the end of the input. Throws
  /// std::runtime_error for a quote that is never closed.
  bool next(std::vector<std::string>* fields);
  /// The line the last record started on (1-based), and its text as read (with its line break).
  std::size_t line() const { return record_line_; }
  const std::string& raw() const { return raw_; }

 private:
  std::istream& in_;
  std::size_t line_ = 1;
  std::size_t record_line_ = 0;
  std::string raw_;
};

/// An episode read back from its results.csv fields (in results_header()'s
/// order), so that results_row() of it gives the same text. Throws
/// std::runtime_error saying which field is wrong.
EpisodeResult parse_results_row(const Suite& suite, const std::vector<std::string>& fields);
/// One formation_errors.csv record: its constraint and the episode it
/// belongs to (method and family indices, seed index). Throws std::runtime_error.
void parse_formation_error(const Suite& suite, const std::vector<std::string>& fields, ConstraintError* out,
                           int* method, int* family, int* seed_index);

/// The method and family indices of names (-1 if none has it).
int method_index(const Suite& suite, const std::string& name);
int family_index(const Suite& suite, const std::string& name);

}  // namespace lcform::experiments::detail
