// A suite's results rebuilt from rows: the journal of a run (one process,
// resumed, or collected over MPI ranks) and the shards that `lcform merge`
// joins go through this one builder, so each output is the same function
// of the same rows whichever way the episodes ran. Private to src/compare.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "lcform/experiments/compare.hpp"
#include "plan.hpp"

namespace lcform::experiments::detail {

class ResultsBuilder {
 public:
  /// `episodes`: the episode indices expected (a slice of the plan), ascending.
  ResultsBuilder(const Suite& suite, const SuitePlan& plan, std::vector<std::size_t> episodes);

  /// One results.csv row (its text, with its line break, and its fields).
  /// Throws std::runtime_error (prefixed by `where`) for a row that is not
  /// one of this suite's expected episodes, one already given, or one that
  /// does not give its own text back.
  /// Returns the episode's index.
  std::size_t add_row(const std::string& text, const std::vector<std::string>& fields, const std::string& where);
  /// The same from the row's text alone.
  std::size_t add_row(const std::string& text, const std::string& where);
  /// formation_errors.csv records (with the header or without), each added to its episode; same checks.
  void add_formation_rows(const std::string& text, const std::string& where);
  void add_formation_row(const std::string& raw, const std::vector<std::string>& fields, const std::string& where);
  /// A file of paths/.
  void add_path_file(const std::string& name, std::string text) { results_.path_files[name] = std::move(text); }

  bool has(std::size_t episode) const;
  /// A given episode (has(episode)).
  const EpisodeResult& episode(std::size_t episode) const { return results_.episodes[slot(episode)]; }
  const Suite& suite() const { return suite_; }
  const SuitePlan& plan() const { return plan_; }
  std::size_t count() const { return added_; }
  /// The expected episodes not given yet (at most `limit`).
  std::vector<std::size_t> missing(std::size_t limit) const;
  /// The results, in episode order, with the worlds rebuilt from the rows
  /// (valid, attempt, invalid_reason). Throws std::runtime_error when any
  /// expected episode is missing.
  SuiteResults finish();

 private:
  std::size_t slot(std::size_t episode) const;  // index into results_.episodes, or npos

  const Suite& suite_;
  const SuitePlan& plan_;
  std::vector<std::size_t> expected_;
  std::vector<bool> given_;
  std::size_t added_ = 0;
  SuiteResults results_;
};

/// "method/family/seed" of an episode, for messages.
std::string episode_name(const Suite& suite, const SuitePlan& plan, std::size_t episode);

}  // namespace lcform::experiments::detail
