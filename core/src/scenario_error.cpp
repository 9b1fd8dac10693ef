#include "lcform/core/scenario_error.hpp"

#include <sstream>

namespace lcform {

std::string_view to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::syntax: return "syntax error";
    case ErrorKind::unknown_key: return "unknown key";
    case ErrorKind::wrong_type: return "wrong type";
    case ErrorKind::missing_key: return "missing key";
    case ErrorKind::out_of_range: return "out of range";
    case ErrorKind::unknown_strategy: return "unknown strategy";
    case ErrorKind::infeasible: return "infeasible";
    case ErrorKind::io: return "cannot read";
  }
  return "error";
}

std::string ScenarioIssue::message() const {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ":" << line << ":" << column;
  s << ": ";
  if (!key.empty()) s << "key '" << key << "': ";
  s << to_string(kind) << ": " << reason;
  return s.str();
}

namespace {
std::string join_messages(const std::vector<ScenarioIssue>& issues) {
  std::string all;
  for (const ScenarioIssue& issue : issues) {
    if (!all.empty()) all += "\n";
    all += issue.message();
  }
  return all;
}
}  // namespace

ScenarioError::ScenarioError(std::vector<ScenarioIssue> issues)
    : std::runtime_error(join_messages(issues)), issues_(std::move(issues)) {}

}  // namespace lcform
