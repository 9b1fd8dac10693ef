// `--set key.path=value` overrides, applied to the YAML tree before the
// loader validates it, so an override gets exactly the checks the file gets.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "lcform/core/scenario_io.hpp"
#include "lcform/core/yaml_reader.hpp"

namespace lcform {

namespace {

constexpr std::uint64_t kMaxListIndex = 1000000000;

struct PathStep {
  std::string key;     // map key, or empty for a list item
  long index = -1;     // list index, when key is empty and name is
  std::string name;    // list item by name (its `name:` or `robot:`), when key is empty
};

bool is_name_char(unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; }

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
    steps.push_back({path.substr(i, j - i), -1, ""});
    i = j;
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) throw fail("unclosed '['");
      const std::string inside = path.substr(i + 1, close - i - 1);
      if (!inside.empty() && std::all_of(inside.begin(), inside.end(), [](unsigned char c) { return std::isdigit(c); })) {
        // No list of a file is longer than the caps (README "Caps"): an index
        // beyond 10^9 is refused here, before any number overflows.
        const std::optional<std::uint64_t> index = parse_uint64(inside);
        if (!index || *index > kMaxListIndex)
          throw set_error(path, ErrorKind::out_of_range,
                          "list index " + inside + " is too large (at most " + std::to_string(kMaxListIndex) + ")");
        steps.push_back({"", static_cast<long>(*index), ""});
      } else if (!inside.empty() && std::all_of(inside.begin(), inside.end(), is_name_char)) {
        steps.push_back({"", -1, inside});  // the item whose name (or robot) is `inside`
      } else {
        throw fail("a list item is [index] or [name] (letters, digits, _ and -), got '" + inside + "'");
      }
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
  Override o{text.substr(0, eq), text.substr(eq + 1), ""};
  parse_path(o.path);  // validates the syntax now, before anything runs
  return o;
}

static void apply_override(YAML::Node& root, const Override& o, const std::string& file) {
  {
    YAML::Node value;
    try {
      value = parse_yaml(o.value, "--set " + o.path);
    } catch (const ScenarioError& e) {
      throw set_error(o.path, ErrorKind::syntax, "value '" + o.value + "' is not valid YAML: " + e.issues().front().reason);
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
        walked += "[" + (step.name.empty() ? std::to_string(step.index) : step.name) + "]";
        if (!cur.IsSequence())
          throw set_error(o.path, ErrorKind::wrong_type, "'" + walked + "' indexes a key of " + file + " that is not a list");
        if (!step.name.empty()) {
          // An item by name: the one map item whose `name:` (robots, obstacles) or
          // `robot:` (formation followers) is the name; so a key survives reordering.
          long found = -1;
          std::string names;
          for (std::size_t k = 0; k < cur.size(); ++k) {
            const YAML::Node item = cur[k];
            if (!item.IsMap()) continue;
            for (const char* field : {"name", "robot"}) {
              const YAML::Node f = item[field];
              if (!f || !f.IsScalar()) continue;
              names += (names.empty() ? "" : ", ") + f.Scalar();
              if (f.Scalar() == step.name) {
                if (found >= 0 && found != static_cast<long>(k))
                  throw set_error(o.path, ErrorKind::infeasible, "two items of " + walked + " are named '" + step.name + "'");
                found = static_cast<long>(k);
              }
              break;
            }
          }
          if (found < 0)
            throw set_error(o.path, ErrorKind::infeasible,
                            "no item named '" + step.name + "' in the list at " + walked + " of " + file +
                                (names.empty() ? std::string(" (its items have no name)") : " (names: " + names + ")"));
          if (last) {
            cur[found] = value;
          } else {
            YAML::Node next = cur[found];
            cur.reset(next);
          }
          continue;
        }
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

void apply_overrides(YAML::Node& root, const std::vector<Override>& overrides, const std::string& file) {
  for (const Override& o : overrides) {
    try {
      apply_override(root, o, file);
    } catch (const ScenarioError& e) {
      if (o.source.empty()) throw;
      // A key from a --params file: the message names that file, not --set.
      std::vector<ScenarioIssue> issues = e.issues();
      for (ScenarioIssue& i : issues)
        if (i.file == "--set") i.file = o.source + " (" + o.path + ", applied to " + file + ")";
      throw ScenarioError(std::move(issues));
    }
  }
}

std::vector<Override> load_params_file(const std::string& path) {
  auto fail = [&](const std::string& key, ErrorKind kind, const std::string& reason, int line = -1, int column = -1) {
    return ScenarioError({ScenarioIssue{path, key, kind, reason, line, column}});
  };
  // The one reader: a regular file of bounded size, one document, no key twice.
  const YAML::Node root = parse_yaml(read_input_file(path), path);
  if (root.IsNull()) return {};
  if (!root.IsMap())
    throw fail("", ErrorKind::wrong_type, "a parameter file is a map of scenario keys to values (key.path: value), as tuned.yaml");
  std::vector<Override> out;
  for (const auto& item : root) {
    if (!item.first.IsScalar()) throw fail("", ErrorKind::wrong_type, "a key of the map is not a key path", item.first.Mark().line + 1);
    const std::string key = item.first.Scalar();
    try {
      out.push_back(parse_override(key + "=" + dump_yaml(item.second, true)));  // quoted text stays quoted
    } catch (const ScenarioError& e) {
      throw fail(key, e.issues().front().kind, e.issues().front().reason, item.first.Mark().line + 1,
                 item.first.Mark().column + 1);
    }
    out.back().source = path;
  }
  return out;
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
