#include "assemble.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "rows.hpp"

namespace lcform::experiments::detail {

std::string episode_name(const Suite& suite, const SuitePlan& plan, std::size_t episode) {
  const std::size_t g = plan.group_of(episode);
  return suite.methods[static_cast<std::size_t>(plan.method_of(episode))].name + "/" +
         suite.families[static_cast<std::size_t>(plan.family(g))].name + "/" + std::to_string(plan.seed_index(g));
}

ResultsBuilder::ResultsBuilder(const Suite& suite, const SuitePlan& plan, std::vector<std::size_t> episodes)
    : suite_(suite), plan_(plan), expected_(std::move(episodes)), given_(expected_.size(), false) {
  results_.episodes.resize(expected_.size());
}

std::size_t ResultsBuilder::slot(std::size_t episode) const {
  const auto it = std::lower_bound(expected_.begin(), expected_.end(), episode);
  return it != expected_.end() && *it == episode ? static_cast<std::size_t>(it - expected_.begin()) : std::string::npos;
}

bool ResultsBuilder::has(std::size_t episode) const {
  const std::size_t s = slot(episode);
  return s != std::string::npos && given_[s];
}

std::size_t ResultsBuilder::add_row(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  CsvReader reader(in);
  std::vector<std::string> fields;
  if (!reader.next(&fields) || reader.raw() != text) throw std::runtime_error(where + ": not one results.csv row");
  return add_row(text, fields, where);
}

std::size_t ResultsBuilder::add_row(const std::string& text, const std::vector<std::string>& fields,
                                    const std::string& where) {
  EpisodeResult e;
  try {
    e = parse_results_row(suite_, fields);
  } catch (const std::exception& err) {
    throw std::runtime_error(where + ": " + err.what());
  }
  const std::size_t episode = plan_.episode(e.method, plan_.group(e.family, e.seed_index));
  const std::size_t s = slot(episode);
  if (s == std::string::npos) throw std::runtime_error(where + ": episode " + episode_name(suite_, plan_, episode) + " is not expected here");
  if (given_[s]) throw std::runtime_error(where + ": episode " + episode_name(suite_, plan_, episode) + " is given twice");
  if (results_row(suite_, e) != text)
    throw std::runtime_error(where + ": the row of " + episode_name(suite_, plan_, episode) +
                             " does not read back as written (another version of lcform, or an edited file)");
  // Formation errors follow in their own rows; the row's own list starts empty.
  results_.episodes[s] = std::move(e);
  given_[s] = true;
  ++added_;
  return episode;
}

void ResultsBuilder::add_formation_row(const std::string& raw, const std::vector<std::string>& fields, const std::string& where) {
  ConstraintError c;
  int method = 0, family = 0, seed_index = 0;
  try {
    parse_formation_error(suite_, fields, &c, &method, &family, &seed_index);
  } catch (const std::exception& err) {
    throw std::runtime_error(where + ": " + err.what());
  }
  if (seed_index < 0 || seed_index >= suite_.families[static_cast<std::size_t>(family)].seeds)
    throw std::runtime_error(where + ": seed_index " + std::to_string(seed_index) + " is no seed of the family");
  const std::size_t episode = plan_.episode(method, plan_.group(family, seed_index));
  const std::size_t s = slot(episode);
  if (s == std::string::npos || !given_[s])
    throw std::runtime_error(where + ": a formation error of " + episode_name(suite_, plan_, episode) +
                             ", whose results.csv row is not there");
  EpisodeResult& e = results_.episodes[s];
  EpisodeResult one;
  one.method = method;
  one.family = family;
  one.seed_index = seed_index;
  one.formation_errors.push_back(c);
  if (formation_error_rows(suite_, one) != raw)
    throw std::runtime_error(where + ": a formation error of " + episode_name(suite_, plan_, episode) +
                             " does not read back as written");
  e.formation_errors.push_back(std::move(c));
}

void ResultsBuilder::add_formation_rows(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  CsvReader reader(in);
  std::vector<std::string> fields;
  while (reader.next(&fields)) {
    if (reader.raw() == formation_errors_header()) continue;
    add_formation_row(reader.raw(), fields, where + " line " + std::to_string(reader.line()));
  }
}

std::vector<std::size_t> ResultsBuilder::missing(std::size_t limit) const {
  std::vector<std::size_t> out;
  for (std::size_t s = 0; s < expected_.size() && out.size() < limit; ++s)
    if (!given_[s]) out.push_back(expected_[s]);
  return out;
}

SuiteResults ResultsBuilder::finish() {
  if (added_ != expected_.size()) {
    std::string names;
    for (const std::size_t e : missing(5)) names += (names.empty() ? "" : ", ") + episode_name(suite_, plan_, e);
    throw std::runtime_error(std::to_string(expected_.size() - added_) + " episode(s) missing (" + names +
                             (expected_.size() - added_ > 5 ? ", ..." : "") + ")");
  }
  // The worlds, as the report reads them, from any method's row of each family seed.
  results_.worlds.assign(suite_.families.size(), {});
  for (std::size_t j = 0; j < suite_.families.size(); ++j)
    results_.worlds[j].resize(static_cast<std::size_t>(suite_.families[j].seeds));
  for (const EpisodeResult& e : results_.episodes) {
    FamilyWorld& w = results_.worlds[static_cast<std::size_t>(e.family)][static_cast<std::size_t>(e.seed_index)];
    w.attempt = e.world_attempt;
    w.valid = !e.world_invalid;
    if (e.world_invalid) w.invalid_reason = e.reason;
  }
  return std::move(results_);
}

}  // namespace lcform::experiments::detail
