// `--set key.path=value` overrides, applied to the YAML tree before the
// loader validates it, so an override gets exactly the checks the file gets.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>

#include "lcform/core/scenario_io.hpp"

namespace lcform {

namespace {

struct PathStep {
  std::string key;     // map key, or empty for a list index
  long index = -1;     // list index, when key is empty
};

ScenarioError set_error(const std::string& key, ErrorKind kind, const std::string& reason) {
  ScenarioIssue issue;
  issue.file = "--set";
  issue.key = key;
  issue.kind = kind;
  issue.reason = reason;
  return ScenarioError({issue});
}

std::vector<PathStep> parse_path(const std::string& path) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  auto fail = [&](const std::string& why) {
    return set_error(path, ErrorKind::syntax, why + " (syntax: key.sub[2].name=value)");
  };
  while (i < path.size()) {
    std::size_t j = i;
    while (j < path.size() && path[j] != '.' && path[j] != '[') ++j;
    if (j == i) throw fail("empty key at position " + std::to_string(i));
    steps.push_back({path.substr(i, j - i), -1});
    i = j;
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) throw fail("unclosed '['");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
        throw fail("list index must be a whole number, got '" + digits + "'");
      steps.push_back({"", std::stol(digits)});
      i = close + 1;
    }
    if (i < path.size()) {
      if (path[i] != '.') throw fail("expected '.' or '[' at position " + std::to_string(i));
      ++i;
      if (i == path.size()) throw fail("path ends with '.'");
    }
  }
  return steps;
}

}  // namespace

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw set_error(text, ErrorKind::syntax, "expected key.path=value, got '" + text + "'");
  Override o{text.substr(0, eq), text.substr(eq + 1)};
  parse_path(o.path);  // validates the syntax now, before anything runs
  return o;
}

void apply_overrides(YAML::Node& root, const std::vector<Override>& overrides, const std::string& file) {
  for (const Override& o : overrides) {
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      throw set_error(o.path, ErrorKind::syntax, "value '" + o.value + "' is not valid YAML: " + e.msg);
    }
    const std::vector<PathStep> steps = parse_path(o.path);
    YAML::Node cur = root;
    std::string walked;
    for (std::size_t s = 0; s < steps.size(); ++s) {
      const PathStep& step = steps[s];
      const bool last = s + 1 == steps.size();
      if (!step.key.empty()) {
        walked += (walked.empty() ? "" : ".") + step.key;
        if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap())
          throw set_error(o.path, ErrorKind::wrong_type, "'" + walked + "' is below a key of " + file + " that is not a map");
        if (last) {
          cur[step.key] = value;
        } else {
          YAML::Node next = cur[step.key];
          cur.reset(next);
        }
      } else {
        walked += "[" + std::to_string(step.index) + "]";
        if (!cur.IsSequence())
          throw set_error(o.path, ErrorKind::wrong_type, "'" + walked + "' indexes a key of " + file + " that is not a list");
        if (step.index >= static_cast<long>(cur.size()))
          throw set_error(o.path, ErrorKind::out_of_range,
                          "index " + std::to_string(step.index) + " is past the end of a list of " +
                              std::to_string(cur.size()) + " in " + file);
        if (last) {
          cur[step.index] = value;
        } else {
          YAML::Node next = cur[step.index];
          cur.reset(next);
        }
      }
    }
  }
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = digits[h & 0xF];
  return out;
}

}  // namespace lcform
