#include "lcform/core/yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "lcform/core/scenario_io.hpp"

namespace lcform {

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

std::string size_text(std::uint64_t bytes) {
  char buf[48];
  if (bytes >= (1ull << 20)) std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1 << 20));
  else std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(bytes));
  return buf;
}

std::string kind_problem(const struct stat& st, std::uint64_t max_bytes) {
  if (S_ISDIR(st.st_mode)) return "is a directory, not a file";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "is a device, not a regular file";
  if (S_ISFIFO(st.st_mode)) return "is a pipe (FIFO), not a regular file";
  if (S_ISSOCK(st.st_mode)) return "is a socket, not a regular file";
  if (!S_ISREG(st.st_mode)) return "is not a regular file";
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes)
    return "is " + size_text(static_cast<std::uint64_t>(st.st_size)) + ", larger than the " + size_text(max_bytes) +
           " an input file may have";
  return {};
}

ScenarioError io_error(const std::string& path, const std::string& reason) {
  return ScenarioError({ScenarioIssue{path, "", ErrorKind::io, reason, -1, -1}});
}

/// A plain YAML number (the core schema's decimal float and int forms):
/// [-+]? ( \.[0-9]+ | [0-9]+ ( \.[0-9]* )? ) ( [eE] [-+]? [0-9]+ )?
/// (by hand: std::regex costs microseconds per number, and a file may hold millions).
bool number_syntax(std::string_view s) {
  std::size_t i = 0;
  auto digits = [&] {
    const std::size_t start = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    return i - start;
  };
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
  if (i < s.size() && s[i] == '.') {
    ++i;
    if (digits() == 0) return false;
  } else {
    if (digits() == 0) return false;
    if (i < s.size() && s[i] == '.') {
      ++i;
      digits();
    }
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

enum class NumberParse { ok, not_a_number, not_finite, beyond_double };

NumberParse parse_number(const std::string& s, double* out) {
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return NumberParse::not_finite;
  for (const char* inf : {".inf", ".Inf", ".INF"}) {
    if (s == inf || s == std::string("+") + inf || s == std::string("-") + inf) return NumberParse::not_finite;
  }
  if (s.size() > 400 || !number_syntax(s)) return NumberParse::not_a_number;
  const char* first = s.data() + (s[0] == '+' ? 1 : 0);
  const auto [end, ec] = std::from_chars(first, s.data() + s.size(), *out);
  if (ec == std::errc::result_out_of_range) return NumberParse::beyond_double;
  if (ec != std::errc() || end != s.data() + s.size()) return NumberParse::not_a_number;
  return NumberParse::ok;
}

/// Quoted scalars carry the non-specific tag "!"; an explicit tag other than
/// !!int / !!float (e.g. !!str) also says "this is not a number".
bool tagged_as_text(const YAML::Node& n) {
  const std::string& tag = n.Tag();
  return !(tag.empty() || tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int" ||
           tag == "tag:yaml.org,2002:bool");
}

/// Every map of the tree, iteratively (no recursion on deep input): a key
/// given twice is an error at its second place.
void check_duplicate_keys(const YAML::Node& root, const std::string& file) {
  std::vector<std::pair<YAML::Node, std::string>> todo{{root, ""}};  // node, its key path
  while (!todo.empty()) {
    const YAML::Node n = todo.back().first;
    const std::string path = std::move(todo.back().second);
    todo.pop_back();
    if (n.IsSequence()) {
      std::size_t i = 0;
      for (const YAML::Node& item : n) todo.emplace_back(item, index_key(path, i++));
    } else if (n.IsMap()) {
      std::map<std::string, int> seen;  // scalar key -> line
      for (const auto& kv : n) {
        if (kv.first.IsScalar()) {
          const auto [it, fresh] = seen.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
          if (!fresh) {
            const YAML::Mark m = kv.first.Mark();
            throw ScenarioError({ScenarioIssue{file, child_key(path, kv.first.Scalar()), ErrorKind::syntax,
                                               "the key '" + kv.first.Scalar() + "' is given twice in one map (first on line " +
                                                   std::to_string(it->second) + "): give each key once",
                                               m.line + 1, m.column + 1}});
          }
          todo.emplace_back(kv.second, child_key(path, kv.first.Scalar()));
        } else {
          todo.emplace_back(kv.first, path);
          todo.emplace_back(kv.second, path);
        }
      }
    }
  }
}

/// Counts documents without building them.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
  std::vector<YAML::Mark> starts;
};

/// Where a second YAML document starts, if `text` has one. Only a text with a
/// line that begins with a document marker (--- or ...) can have one, so only
/// such a text is parsed again here. (Not YAML::LoadAll: yaml-cpp 0.7 loops
/// forever, allocating, on a stray ',' at the top level.)
std::optional<YAML::Mark> second_document(const std::string& text) {
  bool marker = false;
  for (std::size_t pos = 0; pos < text.size() && !marker;) {
    if ((text.compare(pos, 3, "---") == 0 || text.compare(pos, 3, "...") == 0) &&
        (pos + 3 == text.size() || text[pos + 3] == ' ' || text[pos + 3] == '\n' || text[pos + 3] == '\r' ||
         text[pos + 3] == '\t'))
      marker = true;
    const std::size_t nl = text.find('\n', pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
  }
  if (!marker) return std::nullopt;
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentCounter counter;
  try {
    // Two documents are enough to know; the bound also stops a parser that
    // would not advance.
    for (int k = 0; k < 2 && parser.HandleNextDocument(counter); ++k) {
    }
  } catch (const YAML::Exception& e) {
    if (counter.starts.size() >= 1) return e.mark;  // an error in a later document: one is too many
    return std::nullopt;  // YAML::Load saw the same text and reported nothing: nothing more to say
  }
  if (counter.starts.size() >= 2) return counter.starts[1];
  return std::nullopt;
}

}  // namespace

std::string describe_node(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: {
      std::string s = n.Scalar();
      if (s.size() > 60) s = s.substr(0, 57) + "...";
      if (n.Tag() == "!") return "the quoted text '" + s + "'";
      if (!n.Tag().empty() && n.Tag() != "?") return "'" + s + "' tagged " + n.Tag();
      return "'" + s + "'";
    }
    default: return "undefined";
  }
}

std::string input_file_problem(const std::string& path, std::uint64_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return "does not exist";
    return std::string("cannot be read: ") + std::strerror(errno);
  }
  return kind_problem(st, max_bytes);
}

std::string read_input_file(const std::string& path, std::uint64_t max_bytes) {
  // O_NONBLOCK: opening a FIFO does not wait for a writer; it is refused below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) throw io_error(path, "does not exist");
    throw io_error(path, std::string("cannot be opened: ") + std::strerror(errno));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw io_error(path, std::string("cannot read the file: ") + std::strerror(errno));
  if (const std::string why = kind_problem(st, max_bytes); !why.empty()) throw io_error(path, why);
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));
  std::size_t got = 0;
  while (true) {
    if (got == text.size()) {
      // The file grew while read: take what fits the cap, refuse more.
      if (text.size() >= max_bytes) {
        char probe;
        const ssize_t extra = ::read(fd, &probe, 1);
        if (extra > 0) throw io_error(path, "grew beyond the " + size_text(max_bytes) + " an input file may have");
        break;
      }
      text.resize(std::min<std::uint64_t>(max_bytes, text.size() + 65536));
    }
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw io_error(path, std::string("cannot read the file: ") + std::strerror(errno));
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  // An upper bound of the items before yaml-cpp builds them: every item but
  // the first follows one of these (a flow separator, a key's colon, a
  // block entry's dash, a line break).
  std::uint64_t items = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    items += c == ',' || c == ':' || c == '[' || c == '{' || c == '\n' ||
             (c == '-' && (i + 1 == text.size() || text[i + 1] == ' ' || text[i + 1] == '\n'));
  }
  if (items > kMaxYamlItems)
    throw ScenarioError({ScenarioIssue{file, "", ErrorKind::out_of_range,
                                       "holds about " + std::to_string(items) + " YAML items, more than the " +
                                           std::to_string(kMaxYamlItems) + " accepted (10^6 obstacles are about 10^7)",
                                       -1, -1}});
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError({ScenarioIssue{file, "", ErrorKind::syntax, e.msg, e.mark.line + 1, e.mark.column + 1}});
  }
  if (const std::optional<YAML::Mark> second = second_document(text)) {
    ScenarioIssue issue{file, "", ErrorKind::syntax,
                        "more than one YAML document (a second one starts after '---'): a file holds one document",
                        -1, -1};
    if (second->line >= 0) {
      issue.line = second->line + 1;
      issue.column = second->column + 1;
    }
    throw ScenarioError({issue});
  }
  check_duplicate_keys(root, file);
  return root;
}

namespace {

void emit(YAML::Emitter& out, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map:
      out << YAML::BeginMap;
      for (const auto& kv : n) {
        out << YAML::Key;
        emit(out, kv.first);
        out << YAML::Value;
        emit(out, kv.second);
      }
      out << YAML::EndMap;
      break;
    case YAML::NodeType::Sequence:
      out << YAML::BeginSeq;
      for (const YAML::Node& item : n) emit(out, item);
      out << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      if (n.Tag() == "!") out << YAML::DoubleQuoted << n.Scalar();
      else if (!n.Tag().empty() && n.Tag() != "?") out << YAML::VerbatimTag(n.Tag()) << n.Scalar();
      else out << n.Scalar();
      break;
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      out << YAML::Null;
      break;
  }
}

}  // namespace

std::string dump_yaml(const YAML::Node& node, bool flow) {
  YAML::Emitter out;
  if (flow) out << YAML::Flow;
  emit(out, node);
  return out.c_str();
}

std::optional<std::uint64_t> parse_uint64(std::string_view text) {
  if (text.empty() || text.size() > 20) return std::nullopt;
  for (char c : text)
    if (c < '0' || c > '9') return std::nullopt;
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string path_name_problem(std::string_view name) {
  if (name.empty()) return "a name is needed (it names the output folder)";
  if (name.size() > 100) return "at most 100 characters (it names the output folder)";
  if (name[0] == '.' || name[0] == '-') return "must not start with '.' or '-' (it names the output folder)";
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == '+' || c == '-';
    if (!ok) return "letters, digits and _ . + - only (it names the output folder)";
  }
  return {};
}

std::optional<std::string> closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  if (word.size() > 200) return best;  // not a misspelling; and keeps the edit distance cheap
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string YamlReader::file_for(const std::string& key, ErrorKind kind) const {
  // A key set on the command line or in a --params file (or under one that
  // was, or one that such a key created) is reported as such.
  for (const std::string& o : overridden_) {
    const bool under = key == o || key.rfind(o + ".", 0) == 0 || key.rfind(o + "[", 0) == 0;
    const bool above = kind == ErrorKind::unknown_key && !key.empty() && (o.rfind(key + ".", 0) == 0 || o.rfind(key + "[", 0) == 0);
    if (!under && !above) continue;
    const auto source = sources_.find(o);
    if (source != sources_.end()) return source->second + " (" + o + ", applied to " + file_ + ")";
    return file_ + " (--set " + o + ")";
  }
  return file_;
}

void YamlReader::error(const std::string& key, ErrorKind kind, const std::string& reason, const YAML::Node* at) {
  issues_.push_back(issue(key, kind, reason, at));
}

ScenarioIssue YamlReader::issue(const std::string& key, ErrorKind kind, const std::string& reason,
                                const YAML::Node* at) const {
  ScenarioIssue issue;
  issue.file = file_for(key, kind);
  issue.key = key;
  issue.kind = kind;
  issue.reason = reason;
  // A key set with --set has no line in the file (its node's mark is in the --set value).
  if (at != nullptr && at->IsDefined() && at->Mark().line >= 0 && issue.file == file_) {
    issue.line = at->Mark().line + 1;
    issue.column = at->Mark().column + 1;
  }
  return issue;
}

bool YamlReader::check_map(const YAML::Node& node, const std::string& key, const std::vector<std::string>& allowed) {
  if (!node.IsMap()) {
    error(key, ErrorKind::wrong_type, "expected a map, got " + describe_node(node), &node);
    return false;
  }
  for (const auto& item : node) {
    if (!item.first.IsScalar()) {
      error(key, ErrorKind::wrong_type, "a key of this map is " + describe_node(item.first) + ", not a name", &item.first);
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

bool YamlReader::check_sequence(const YAML::Node& node, const std::string& key, std::size_t max_size) {
  if (!node.IsSequence()) {
    error(key, ErrorKind::wrong_type, "expected a list, got " + describe_node(node), &node);
    return false;
  }
  if (node.size() > max_size) {
    error(key, ErrorKind::out_of_range,
          "a list of " + std::to_string(node.size()) + " items; at most " + std::to_string(max_size) + " are accepted",
          &node);
    return false;
  }
  return true;
}

std::optional<double> YamlReader::number(const YAML::Node& node, const std::string& key, Range range) {
  if (!node.IsScalar()) {
    error(key, ErrorKind::wrong_type, "expected a number, got " + describe_node(node), &node);
    return std::nullopt;
  }
  const std::string& s = node.Scalar();
  if (tagged_as_text(node)) {
    error(key, ErrorKind::wrong_type,
          "expected a number, got " + describe_node(node) + " (a quoted or !!str value is text: write the number plainly)",
          &node);
    return std::nullopt;
  }
  double value = 0.0;
  switch (parse_number(s, &value)) {
    case NumberParse::ok: break;
    case NumberParse::not_a_number:
      error(key, ErrorKind::wrong_type, "expected a number, got " + describe_node(node), &node);
      return std::nullopt;
    case NumberParse::not_finite:
      error(key, ErrorKind::out_of_range, "must be a finite number, got " + s, &node);
      return std::nullopt;
    case NumberParse::beyond_double:
      error(key, ErrorKind::out_of_range,
            "the number " + s + " is beyond the range of a double (about 1e-308 to 1.8e308 in magnitude)", &node);
      return std::nullopt;
  }
  if (!range.contains(value)) {
    error(key, ErrorKind::out_of_range, "must be " + range.describe() + ", got " + s, &node);
    return std::nullopt;
  }
  return value;
}

std::optional<long long> YamlReader::integer(const YAML::Node& node, const std::string& key, Range range) {
  const auto v = number(node, key, Range::any());
  if (!v) return std::nullopt;
  if (std::floor(*v) != *v) {
    error(key, ErrorKind::wrong_type, "expected a whole number, got " + node.Scalar(), &node);
    return std::nullopt;
  }
  if (!range.contains(*v)) {
    error(key, ErrorKind::out_of_range, "must be " + range.describe() + ", got " + node.Scalar(), &node);
    return std::nullopt;
  }
  return static_cast<long long>(*v);
}

std::optional<std::uint64_t> YamlReader::seed(const YAML::Node& node, const std::string& key) {
  std::optional<std::uint64_t> v;
  if (node.IsScalar() && !tagged_as_text(node)) v = parse_uint64(node.Scalar());
  if (!v) error(key, ErrorKind::wrong_type, "expected a whole number 0 to 18446744073709551615 (2^64 - 1), got " +
                                                describe_node(node), &node);
  return v;
}

std::optional<std::string> YamlReader::text(const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) {
    error(key, ErrorKind::wrong_type, "expected text, got " + describe_node(node), &node);
    return std::nullopt;
  }
  return node.Scalar();
}

std::optional<std::string> YamlReader::path_name(const YAML::Node& node, const std::string& key) {
  auto v = text(node, key);
  if (!v) return std::nullopt;
  if (const std::string why = path_name_problem(*v); !why.empty()) {
    error(key, ErrorKind::out_of_range, "'" + *v + "': " + why, &node);
    return std::nullopt;
  }
  return v;
}

std::optional<bool> YamlReader::boolean(const YAML::Node& node, const std::string& key) {
  bool value = false;
  if (!node.IsScalar() || tagged_as_text(node) || !YAML::convert<bool>::decode(node, value)) {
    error(key, ErrorKind::wrong_type, "expected true or false, got " + describe_node(node), &node);
    return std::nullopt;
  }
  return value;
}

std::optional<std::vector<double>> YamlReader::numbers(const YAML::Node& node, const std::string& key, std::size_t n,
                                                       Range range) {
  if (!node.IsSequence() || node.size() != n) {
    error(key, ErrorKind::wrong_type,
          "expected a list of " + std::to_string(n) + " numbers, got " + describe_node(node) +
              (node.IsSequence() ? " of " + std::to_string(node.size()) : std::string()),
          &node);
    return std::nullopt;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) {
    const auto v = number(node[i], index_key(key, i), range);
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  return out;
}

std::optional<Vec2> YamlReader::point(const YAML::Node& node, const std::string& key, Range range) {
  const auto v = numbers(node, key, 2, range);
  if (!v) return std::nullopt;
  return Vec2{(*v)[0], (*v)[1]};
}

std::optional<std::vector<Vec2>> YamlReader::points(const YAML::Node& node, const std::string& key, Range range,
                                                    std::size_t max_size) {
  if (!check_sequence(node, key, max_size)) return std::nullopt;
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const auto p = point(node[i], index_key(key, i), range);
    if (!p) return std::nullopt;
    out.push_back(*p);
  }
  return out;
}

std::vector<Override> YamlReader::overrides(const YAML::Node& node, const std::string& key) {
  std::vector<Override> out;
  if (!node.IsSequence()) {
    error(key, ErrorKind::wrong_type, "expected a list of \"key.path=value\" overrides, got " + describe_node(node), &node);
    return out;
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item_key = index_key(key, i);
    const YAML::Node item = node[i];
    const auto t = text(item, item_key);
    if (!t) continue;
    try {
      out.push_back(parse_override(*t));
    } catch (const ScenarioError& e) {
      for (const ScenarioIssue& issue : e.issues()) error(item_key, issue.kind, issue.reason, &item);
    }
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
      const auto v = integer(node, key, info.range);
      if (v) return ParamValue{static_cast<double>(*v)};
      return std::nullopt;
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
      const auto v = points(node, key, Range::any(), 1000000);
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
                  (info.map_form.empty() ? std::string() : " or a map") + ", got " + describe_node(node) +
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

}  // namespace lcform
