// The one YAML reader of lcform: scenario, suite and tuning files (and the
// values of `--set`) are all read through it, so that every file gets the
// same strictness and the same messages (file:line:column, the key, the
// reason, and "did you mean" for a misspelt key).
//
// Strict reading:
//  - a file is read only if it is a regular file no larger than
//    kMaxInputFileBytes (a directory, a device such as /dev/zero, a FIFO or a
//    socket is refused before anything is read);
//  - a file holds exactly one YAML document; no map has a key twice;
//  - a number is a plain YAML number: a quoted string ("0.01", '2') or an
//    explicit !!str where a number goes is an error, as is a number beyond
//    the range of a double (1e999);
//  - seeds are whole numbers 0 .. 2^64-1 in decimal digits, nothing else.
//
// Each accessor checks the type and range of one key and records an issue
// instead of throwing, so that all of a file's problems are reported at once.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/scenario_error.hpp"

namespace lcform {

struct Override;

/// The largest input file read [bytes]: 128 MiB. It fits 10^5 robots in a
/// chain (13 MB) and 10^6 circle obstacles written in full with 6 decimals
/// (73 MB); what a parsed file holds in memory is bounded by kMaxYamlItems.
inline constexpr std::uint64_t kMaxInputFileBytes = 128ull << 20;

/// Empty if `path` is a regular file (symbolic links followed) of at most
/// `max_bytes`; else why not ("is a directory", "is a device", "is larger than ...").
std::string input_file_problem(const std::string& path, std::uint64_t max_bytes = kMaxInputFileBytes);

/// Reads a whole input file after the checks of input_file_problem (made on
/// the opened file, so a FIFO never blocks). Throws ScenarioError (kind io)
/// naming the file and the reason.
std::string read_input_file(const std::string& path, std::uint64_t max_bytes = kMaxInputFileBytes);

/// The most YAML items (scalars, lists, maps) a text may hold, counted from
/// its structure characters before it is parsed: yaml-cpp keeps about 500
/// bytes per item, so this bounds a parsed file to about 6 GB. 10^6 circle
/// obstacles are about 10^7 items.
inline constexpr std::uint64_t kMaxYamlItems = 12000000;

/// Parses YAML text strictly: one document (an empty text is a null node),
/// no duplicate key in any map, at most kMaxYamlItems items. Throws
/// ScenarioError (kind syntax) naming `file`, the line and the column.
YAML::Node parse_yaml(const std::string& text, const std::string& file);

/// A node as YAML text that reads back the same: unlike YAML::Dump, a
/// quoted scalar stays quoted and an explicit tag stays (so "0.5" is still
/// text, not a number, when the text is read again).
/// `flow`: on one line ({a: 1, b: [2, 3]}).
std::string dump_yaml(const YAML::Node& node, bool flow = false);

/// A whole number 0 .. 2^64-1 written in decimal digits only (no sign, no
/// fraction, no exponent, no spaces); nullopt otherwise.
std::optional<std::uint64_t> parse_uint64(std::string_view text);

/// Empty if `name` may become a file or folder name (a scenario, suite or
/// tuning name names the default output folder): 1 to 100 characters of
/// letters, digits and _ . + -, not starting with '.' or '-'. Else why not.
std::string path_name_problem(std::string_view name);

std::string child_key(const std::string& parent, std::string_view name);
std::string index_key(const std::string& parent, std::size_t index);

/// The closest of `candidates` to `word` by edit distance, if close enough.
std::optional<std::string> closest_match(std::string_view word, const std::vector<std::string>& candidates);

/// "expected ..., got <what node is>": a short description of a node for messages.
std::string describe_node(const YAML::Node& node);

class YamlReader {
 public:
  /// `overridden`: the key paths set on the command line (--set); an issue
  /// under one of them names the override instead of a line of the file.
  explicit YamlReader(std::string file, std::set<std::string> overridden = {})
      : file_(std::move(file)), overridden_(std::move(overridden)) {}

  /// Where an overridden key came from, when not --set: the --params file
  /// that set it, so that an issue under it names that file.
  void set_override_source(const std::string& path, const std::string& source) { sources_[path] = source; }

  /// An issue at `key` (naming the file, or the --set that set the key), not recorded.
  ScenarioIssue issue(const std::string& key, ErrorKind kind, const std::string& reason,
                      const YAML::Node* at = nullptr) const;
  /// Records an issue.
  void error(const std::string& key, ErrorKind kind, const std::string& reason, const YAML::Node* at = nullptr);
  void error(const std::string& key, ErrorKind kind, const std::string& reason, const YAML::Node& at) {
    error(key, kind, reason, &at);
  }
  bool ok() const { return issues_.empty(); }
  std::vector<ScenarioIssue>& issues() { return issues_; }
  const std::string& file() const { return file_; }

  /// True if `node` is a map; records unknown keys (with a "did you mean").
  bool check_map(const YAML::Node& node, const std::string& key, const std::vector<std::string>& allowed);
  /// True if `node` is a list of at most `max_size` items (else records why).
  bool check_sequence(const YAML::Node& node, const std::string& key, std::size_t max_size = SIZE_MAX);

  std::optional<double> number(const YAML::Node& node, const std::string& key, Range range);
  /// A whole number in `range`.
  std::optional<long long> integer(const YAML::Node& node, const std::string& key, Range range);
  /// A seed: 0 .. 2^64-1 (parse_uint64).
  std::optional<std::uint64_t> seed(const YAML::Node& node, const std::string& key);
  std::optional<std::string> text(const YAML::Node& node, const std::string& key);
  /// Text that becomes a path (path_name_problem).
  std::optional<std::string> path_name(const YAML::Node& node, const std::string& key);
  std::optional<bool> boolean(const YAML::Node& node, const std::string& key);
  /// [x, y]; each coordinate in `range` (any finite number by default).
  std::optional<Vec2> point(const YAML::Node& node, const std::string& key, Range range = Range::any());
  std::optional<std::vector<Vec2>> points(const YAML::Node& node, const std::string& key, Range range = Range::any(),
                                          std::size_t max_size = SIZE_MAX);
  /// A list of exactly `n` numbers, each in `range`.
  std::optional<std::vector<double>> numbers(const YAML::Node& node, const std::string& key, std::size_t n,
                                             Range range = Range::any());
  /// A list of "key.path=value" overrides (the --set grammar).
  std::vector<Override> overrides(const YAML::Node& node, const std::string& key);

  /// Reads an optional member of `map` into `*out` (kept as is when absent).
  void optional_number(const YAML::Node& map, const std::string& map_key, const char* name, Range range, double* out);
  /// A required member: records missing_key when absent.
  std::optional<double> required_number(const YAML::Node& map, const std::string& map_key, const char* name, Range range);

  /// A declared parameter of a strategy.
  std::optional<ParamValue> param(const YAML::Node& node, const std::string& key, const ParamInfo& info);
  /// The robots' names, for parameters that name a robot (ParamInfo::robot_name).
  void set_robot_names(std::vector<std::string> names) { robot_names_ = std::move(names); }

 private:
  std::string file_for(const std::string& key, ErrorKind kind) const;
  std::string file_;
  std::set<std::string> overridden_;
  std::map<std::string, std::string> sources_;  // override path -> --params file (absent: --set)
  std::vector<ScenarioIssue> issues_;
  std::vector<std::string> robot_names_;
};

}  // namespace lcform
