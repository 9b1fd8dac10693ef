// Typed reading of a YAML tree with error collection: each accessor checks
// the type and range of one key and records an issue naming the file, the
// key path and the line instead of throwing, so that a scenario's problems
// are all reported at once. Private to lcform_core.
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/scenario_error.hpp"

namespace lcform::detail {

std::string child_key(const std::string& parent, std::string_view name);
std::string index_key(const std::string& parent, std::size_t index);

/// The closest of `candidates` to `word` by edit distance, if close enough.
std::optional<std::string> closest_match(std::string_view word, const std::vector<std::string>& candidates);

class YamlReader {
 public:
  YamlReader(std::string file, std::set<std::string> overridden)
      : file_(std::move(file)), overridden_(std::move(overridden)) {}

  void error(const std::string& key, ErrorKind kind, const std::string& reason, const YAML::Node* at = nullptr);
  bool ok() const { return issues_.empty(); }
  std::vector<ScenarioIssue>& issues() { return issues_; }

  /// True if `node` is a map; records unknown keys (with a "did you mean").
  bool check_map(const YAML::Node& node, const std::string& key, const std::vector<std::string>& allowed);
  bool check_sequence(const YAML::Node& node, const std::string& key);

  std::optional<double> number(const YAML::Node& node, const std::string& key, Range range);
  std::optional<std::string> text(const YAML::Node& node, const std::string& key);
  std::optional<bool> boolean(const YAML::Node& node, const std::string& key);
  std::optional<Vec2> point(const YAML::Node& node, const std::string& key);
  std::optional<std::vector<Vec2>> points(const YAML::Node& node, const std::string& key);
  /// A list of exactly `n` numbers.
  std::optional<std::vector<double>> numbers(const YAML::Node& node, const std::string& key, std::size_t n);

  /// Reads an optional member of `map` into `*out` (kept as is when absent).
  void optional_number(const YAML::Node& map, const std::string& map_key, const char* name, Range range, double* out);
  /// A required member: records missing_key when absent.
  std::optional<double> required_number(const YAML::Node& map, const std::string& map_key, const char* name, Range range);

  /// A declared parameter of a strategy.
  std::optional<ParamValue> param(const YAML::Node& node, const std::string& key, const ParamInfo& info);
  /// The robots' names, for parameters that name a robot (ParamInfo::robot_name).
  void set_robot_names(std::vector<std::string> names) { robot_names_ = std::move(names); }

 private:
  std::string file_for(const std::string& key) const;
  std::string file_;
  std::set<std::string> overridden_;
  std::vector<ScenarioIssue> issues_;
  std::vector<std::string> robot_names_;
};

}  // namespace lcform::detail
