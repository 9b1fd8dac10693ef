#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace lcform::detail {

std::string child_key(const std::string& parent, std::string_view name) {
  return parent.empty() ? std::string(name) : parent + "." + std::string(name);
}

std::string index_key(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string type_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    default: return "undefined";
  }
}
}  // namespace

std::optional<std::string> closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string YamlReader::file_for(const std::string& key) const {
  // A key set on the command line (or under one that was) is reported as such.
  for (const std::string& o : overridden_) {
    if (key == o || key.rfind(o + ".", 0) == 0 || key.rfind(o + "[", 0) == 0)
      return file_ + " (--set " + o + ")";
  }
  return file_;
}

void YamlReader::error(const std::string& key, ErrorKind kind, const std::string& reason, const YAML::Node* at) {
  ScenarioIssue issue;
  issue.file = file_for(key);
  issue.key = key;
  issue.kind = kind;
  issue.reason = reason;
  if (at != nullptr && at->IsDefined() && at->Mark().line >= 0) {
    issue.line = at->Mark().line + 1;
    issue.column = at->Mark().column + 1;
  }
  issues_.push_back(std::move(issue));
}

bool YamlReader::check_map(const YAML::Node& node, const std::string& key, const std::vector<std::string>& allowed) {
  if (!node.IsMap()) {
    error(key, ErrorKind::wrong_type, "expected a map, got " + type_name(node), &node);
    return false;
  }
  for (const auto& item : node) {
    if (!item.first.IsScalar()) {
      error(key, ErrorKind::wrong_type, "a key of this map is " + type_name(item.first) + ", not a name", &item.first);
      continue;
    }
    const std::string name = item.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string reason = "'" + name + "' is not a key here";
      if (const auto guess = closest_match(name, allowed)) reason += " (did you mean '" + *guess + "'?)";
      std::string known;
      for (const std::string& a : allowed) known += (known.empty() ? "" : ", ") + a;
      reason += "; known keys: " + known;
      error(child_key(key, name), ErrorKind::unknown_key, reason, &item.first);
    }
  }
  return true;
}

bool YamlReader::check_sequence(const YAML::Node& node, const std::string& key) {
  if (!node.IsSequence()) {
    error(key, ErrorKind::wrong_type, "expected a list, got " + type_name(node), &node);
    return false;
  }
  return true;
}

std::optional<double> YamlReader::number(const YAML::Node& node, const std::string& key, Range range) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
    error(key, ErrorKind::wrong_type, "expected a number, got " + type_name(node), &node);
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    error(key, ErrorKind::out_of_range, "must be a finite number, got " + node.Scalar(), &node);
    return std::nullopt;
  }
  if (!range.contains(value)) {
    error(key, ErrorKind::out_of_range, "must be " + range.describe() + ", got " + node.Scalar(), &node);
    return std::nullopt;
  }
  return value;
}

std::optional<std::string> YamlReader::text(const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) {
    error(key, ErrorKind::wrong_type, "expected a name, got " + type_name(node), &node);
    return std::nullopt;
  }
  return node.Scalar();
}

std::optional<bool> YamlReader::boolean(const YAML::Node& node, const std::string& key) {
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
    error(key, ErrorKind::wrong_type, "expected true or false, got " + type_name(node), &node);
    return std::nullopt;
  }
  return value;
}

std::optional<std::vector<double>> YamlReader::numbers(const YAML::Node& node, const std::string& key, std::size_t n) {
  if (!node.IsSequence() || node.size() != n) {
    error(key, ErrorKind::wrong_type,
          "expected a list of " + std::to_string(n) + " numbers, got " + type_name(node) +
              (node.IsSequence() ? " of " + std::to_string(node.size()) : std::string()),
          &node);
    return std::nullopt;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = number(node[i], index_key(key, i), Range::any());
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  return out;
}

std::optional<Vec2> YamlReader::point(const YAML::Node& node, const std::string& key) {
  const auto v = numbers(node, key, 2);
  if (!v) return std::nullopt;
  return Vec2{(*v)[0], (*v)[1]};
}

std::optional<std::vector<Vec2>> YamlReader::points(const YAML::Node& node, const std::string& key) {
  if (!check_sequence(node, key)) return std::nullopt;
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const auto p = point(node[i], index_key(key, i));
    if (!p) return std::nullopt;
    out.push_back(*p);
  }
  return out;
}

void YamlReader::optional_number(const YAML::Node& map, const std::string& map_key, const char* name, Range range,
                                 double* out) {
  const YAML::Node n = map[name];
  if (!n) return;
  if (const auto v = number(n, child_key(map_key, name), range)) *out = *v;
}

std::optional<double> YamlReader::required_number(const YAML::Node& map, const std::string& map_key,
                                                  const char* name, Range range) {
  const YAML::Node n = map[name];
  if (!n) {
    error(child_key(map_key, name), ErrorKind::missing_key, "required, must be " + range.describe(), &map);
    return std::nullopt;
  }
  return number(n, child_key(map_key, name), range);
}

std::optional<ParamValue> YamlReader::param(const YAML::Node& node, const std::string& key, const ParamInfo& info) {
  switch (info.kind) {
    case ParamKind::real: {
      const auto v = number(node, key, info.range);
      if (v) return ParamValue{*v};
      return std::nullopt;
    }
    case ParamKind::integer: {
      const auto v = number(node, key, info.range);
      if (!v) return std::nullopt;
      if (std::floor(*v) != *v) {
        error(key, ErrorKind::wrong_type, "expected a whole number, got " + node.Scalar(), &node);
        return std::nullopt;
      }
      return ParamValue{*v};
    }
    case ParamKind::boolean: {
      const auto v = boolean(node, key);
      if (v) return ParamValue{*v};
      return std::nullopt;
    }
    case ParamKind::point: {
      const auto v = point(node, key);
      if (v) return ParamValue{*v};
      return std::nullopt;
    }
    case ParamKind::point_list: {
      const auto v = points(node, key);
      if (v) return ParamValue{*v};
      return std::nullopt;
    }
    case ParamKind::text: {
      const auto v = text(node, key);
      if (!v) return std::nullopt;
      if (v->find_first_not_of(" \t") == std::string::npos) {
        error(key, ErrorKind::out_of_range, "must not be empty", &node);
        return std::nullopt;
      }
      if (!info.choices.empty() && std::find(info.choices.begin(), info.choices.end(), *v) == info.choices.end()) {
        std::string known;
        for (const std::string& c : info.choices) known += (known.empty() ? "" : ", ") + c;
        std::string reason = "must be one of " + known + ", got '" + *v + "'";
        if (const auto guess = closest_match(*v, info.choices)) reason += " (did you mean '" + *guess + "'?)";
        error(key, ErrorKind::out_of_range, reason, &node);
        return std::nullopt;
      }
      if (info.robot_name && std::find(robot_names_.begin(), robot_names_.end(), *v) == robot_names_.end()) {
        std::string reason = "no robot named '" + *v + "'";
        if (const auto guess = closest_match(*v, robot_names_)) reason += " (did you mean '" + *guess + "'?)";
        error(key, ErrorKind::infeasible, reason, &node);
        return std::nullopt;
      }
      return ParamValue{*v};
    }
    case ParamKind::real_list: {
      std::vector<double> out;
      if (node.IsMap() && !info.map_form.empty()) {
        // The map form: each key fills its elements, times its factor.
        std::vector<std::string> keys;
        for (const MapFormKey& k : info.map_form) keys.push_back(k.key);
        if (!check_map(node, key, keys)) return std::nullopt;
        out.assign(info.list_size, 0.0);
        std::vector<int> filled(info.list_size, -1);
        bool ok = true;
        for (std::size_t m = 0; m < info.map_form.size(); ++m) {
          const MapFormKey& k = info.map_form[m];
          const YAML::Node v = node[k.key];
          if (!v) continue;
          const auto x = number(v, child_key(key, k.key), info.range);
          if (!x) { ok = false; continue; }
          for (std::size_t e : k.elements) {
            if (filled[e] >= 0) {
              error(child_key(key, k.key), ErrorKind::infeasible,
                    "give either " + info.map_form[static_cast<std::size_t>(filled[e])].key + " or " + k.key, &node);
              ok = false;
            }
            filled[e] = static_cast<int>(m);
            out[e] = *x * k.factor;
          }
        }
        if (!ok) return std::nullopt;
        return ParamValue{out};
      }
      if (!node.IsSequence() || node.size() == 0 || (info.list_size > 0 && node.size() != info.list_size)) {
        error(key, ErrorKind::wrong_type,
              (info.list_size > 0 ? "expected a list of " + std::to_string(info.list_size) + " numbers"
                                  : std::string("expected a non-empty list of numbers")) +
                  (info.map_form.empty() ? std::string() : " or a map") + ", got " + type_name(node) +
                  (node.IsSequence() ? " of " + std::to_string(node.size()) : std::string()),
              &node);
        return std::nullopt;
      }
      bool ok = true;
      for (std::size_t i = 0; i < node.size(); ++i) {
        const auto x = number(node[i], index_key(key, i), info.range);
        if (x) out.push_back(*x);
        else ok = false;
      }
      if (!ok) return std::nullopt;
      return ParamValue{out};
    }
    case ParamKind::records: {
      if (node.IsNull()) return ParamValue{make_records({})};
      if (!check_sequence(node, key)) return std::nullopt;
      std::vector<std::string> allowed;
      for (const ParamInfo& f : info.fields) allowed.push_back(f.name);
      std::vector<ParamValues> items;
      bool ok = true;
      for (std::size_t i = 0; i < node.size(); ++i) {
        const std::string ikey = index_key(key, i);
        const YAML::Node item = node[i];
        if (!check_map(item, ikey, allowed)) { ok = false; continue; }
        ParamValues values = default_values(info.fields);
        for (const ParamInfo& f : info.fields) {
          const YAML::Node v = item[f.name];
          if (!v) {
            // A field without a usable default (a robot's name) is required.
            if (f.required || f.robot_name || (f.kind == ParamKind::text && f.choices.empty())) {
              error(child_key(ikey, f.name), ErrorKind::missing_key,
                    "required: " + f.description + (f.kind == ParamKind::real ? ", " + f.range.describe() : std::string()),
                    &item);
              ok = false;
            }
            continue;
          }
          if (const auto x = param(v, child_key(ikey, f.name), f)) values[f.name] = *x;
          else ok = false;
        }
        items.push_back(std::move(values));
      }
      if (!ok) return std::nullopt;
      return ParamValue{make_records(std::move(items))};
    }
  }
  return std::nullopt;
}

}  // namespace lcform::detail
