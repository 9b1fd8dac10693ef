// Errors in scenario files: each names the file, the key (as a path such as
// `robots[1].radius`), the kind of error and the reason, with the line and
// column where the YAML parser knows them.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace lcform {

enum class ErrorKind {
  syntax,            // malformed YAML
  unknown_key,       // a key the format does not have
  wrong_type,        // e.g. a string where a number is needed
  missing_key,       // a required key is absent
  out_of_range,      // a number outside its declared range, NaN or infinite
  unknown_strategy,  // a `type:` no registry knows
  infeasible,        // well-formed but physically impossible (geometry, graph)
  io,                // the file cannot be read
};

std::string_view to_string(ErrorKind kind);

struct ScenarioIssue {
  std::string file;
  std::string key;   // path of the offending key; empty for the whole file
  ErrorKind kind = ErrorKind::syntax;
  std::string reason;
  int line = -1;     // 1-based, -1 if unknown
  int column = -1;

  std::string message() const;
};

/// Thrown by the loader with every issue it found (at least one).
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<ScenarioIssue> issues);
  const std::vector<ScenarioIssue>& issues() const { return issues_; }

 private:
  std::vector<ScenarioIssue> issues_;
};

}  // namespace lcform
