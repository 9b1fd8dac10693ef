// Core knows no strategy by name (registry.hpp): no identifier and no string
// literal of lcform_core or lcform_collision (core/, core/collision among it)
// names a registered strategy, formation preset or fault, or an option that
// belongs to few strategies. What core needs to know of a strategy comes from
// the registry's declarations (roles, the dropout fallback, the generator's
// mode names, the check hooks).
//
// The rule, per C++ token outside comments:
// - an identifier, and each word of a string or character literal (a run of
//   letters, digits and '_'), is split into lower-case components at '_' and
//   at case changes (LimitCycle, limit_cycle and LIMIT_CYCLE all give
//   "limit", "cycle"; digits stay with their component: l12);
// - a watched name is caught where its components occur contiguously in the
//   token's: limit_cycle_margin, LimitCycle and kLimitCycleDefault for the
//   strategy limit_cycle; kDetMin for the option det_min; a watched name of one
//   component only where a component is exactly it (KanayamaError for
//   kanayama, not kanayamas);
// - watched: every strategy's name (the registry's references, trackers,
//   formation laws, filters, faults and formation presets), and every option
//   name of two components or more that belongs to few strategies (k_l,
//   k_psi, psi_deg, l_a, l_b, det_min, r_v, release_angle_deg,
//   cluster_max_radius...): declared (its description in a parameter table)
//   fewer than kManyDeclarations times. One declaration shared by code is one
//   (det_min of the two distance laws' singularity options, the options of
//   the six OMPL planner types); a formation preset's copy of its law's gain
//   is a second. An option that many strategies declare each in its own
//   words is generic (speed). An option of one component (l, k, delta, gain,
//   rate, frame, mode, clearance, cluster, points...) is not watched: each is
//   an ordinary word or one of the paper's symbols, which core uses in its
//   own sense (a recorded step's `frame`, the safety monitor's `clearance`,
//   the distance `l` of formation.csv's kinds); the test prints them.
// - exempt, each listed below with its reason: words of the scenario format
//   (and of core's interfaces) that a strategy or option also uses, and
//   generic option names that many strategies share.
// A self-check feeds the scanner a synthetic source with violations and
// asserts that each is found, and that the lookalikes are not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

namespace fs = std::filesystem;

/// One token of a C++ source that the guard compares: an identifier, or one
/// word of a string or character literal.
struct Token {
  std::string text;
  bool literal = false;
  int line = 0;
};

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

/// The words (identifier-like runs) of a literal's text.
void literal_words(const std::string& text, int line, std::vector<Token>* out) {
  for (std::size_t i = 0; i < text.size();) {
    if (!ident_start(text[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && ident_char(text[j])) ++j;
    out->push_back({text.substr(i, j - i), true, line});
    i = j;
  }
}

/// Tokenizes C++: skips // and /* */ comments, reads string literals
/// (prefixes u8, u, U, L; raw strings R"delim(...)delim") and character
/// literals into words, skips numbers (1e-9, 0x1F, 1'000), keeps identifiers.
std::vector<Token> cpp_tokens(const std::string& s) {
  std::vector<Token> out;
  int line = 1;
  auto advance_to = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to && k < s.size(); ++k) line += s[k] == '\n';
  };
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      const std::size_t end = s.find("*/", i + 2);
      const std::size_t stop = end == std::string::npos ? s.size() : end + 2;
      advance_to(i, stop);
      i = stop;
      continue;
    }
    if (c == '"' || c == '\'') {  // an ordinary string or character literal
      std::string text;
      std::size_t j = i + 1;
      for (; j < s.size() && s[j] != c && s[j] != '\n'; ++j) {
        if (s[j] == '\\' && j + 1 < s.size()) ++j;
        text += s[j];
      }
      literal_words(text, line, &out);
      advance_to(i, j + 1);
      i = j + 1;
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) != 0 ||
        (c == '.' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])) != 0)) {
      std::size_t j = i + 1;
      while (j < s.size() && (ident_char(s[j]) || s[j] == '.' || s[j] == '\'' ||
                              ((s[j] == '+' || s[j] == '-') && (s[j - 1] == 'e' || s[j - 1] == 'E' || s[j - 1] == 'p' || s[j - 1] == 'P'))))
        ++j;
      i = j;
      continue;
    }
    if (ident_start(c)) {
      std::size_t j = i;
      while (j < s.size() && ident_char(s[j])) ++j;
      const std::string word = s.substr(i, j - i);
      if (j < s.size() && s[j] == '"' && (word == "R" || word == "u8R" || word == "uR" || word == "UR" || word == "LR")) {
        // Raw string: R"delim( ... )delim"
        const std::size_t open = s.find('(', j);
        const std::string delim = s.substr(j + 1, open - j - 1);
        const std::string close = ")" + delim + "\"";
        const std::size_t end = s.find(close, open);
        const std::size_t stop = end == std::string::npos ? s.size() : end + close.size();
        literal_words(s.substr(open + 1, (end == std::string::npos ? s.size() : end) - open - 1), line, &out);
        advance_to(i, stop);
        i = stop;
        continue;
      }
      if (j < s.size() && (s[j] == '"' || s[j] == '\'') && (word == "u8" || word == "u" || word == "U" || word == "L")) {
        i = j;  // an encoding prefix: the literal follows
        continue;
      }
      out.push_back({word, false, line});
      i = j;
      continue;
    }
    line += c == '\n';
    ++i;
  }
  return out;
}

/// Lower-case components of a name: split at '_' and at case changes
/// (kDetMin -> k, det, min; HTTPServer -> http, server; l23 -> l23).
std::vector<std::string> components(const std::string& name) {
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '_') {
      flush();
      continue;
    }
    const bool upper = std::isupper(static_cast<unsigned char>(c)) != 0;
    if (upper && !cur.empty()) {
      const char prev = name[i - 1];
      const bool prev_lower = std::islower(static_cast<unsigned char>(prev)) != 0 || std::isdigit(static_cast<unsigned char>(prev)) != 0;
      const bool next_lower = i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1])) != 0;
      if (prev_lower || (std::isupper(static_cast<unsigned char>(prev)) != 0 && next_lower)) flush();
    }
    cur += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  flush();
  return out;
}

/// A name the guard looks for, and what it is.
struct Watched {
  std::string name;
  std::string what;  // "strategy", "option of X", ...
};

/// Whether `token` names `w` by the rule at the top of this file.
bool names(const std::string& token, const Watched& w) {
  const std::vector<std::string> t = components(token), n = components(w.name);
  if (n.empty() || n.size() > t.size()) return false;
  for (std::size_t i = 0; i + n.size() <= t.size(); ++i)
    if (std::equal(n.begin(), n.end(), t.begin() + static_cast<std::ptrdiff_t>(i))) return true;
  return false;
}

/// Every violation in `source`: "line L: token (what)".
std::vector<std::string> violations(const std::string& source, const std::vector<Watched>& watched) {
  std::vector<std::string> out;
  for (const Token& t : cpp_tokens(source))
    for (const Watched& w : watched)
      if (names(t.text, w))
        out.push_back("line " + std::to_string(t.line) + ": " + (t.literal ? "literal word \"" : "identifier `") + t.text +
                      (t.literal ? "\"" : "`") + " names the " + w.what + " '" + w.name + "'");
  return out;
}

bool found(const std::vector<std::string>& v, const std::string& token) {
  for (const std::string& s : v)
    if (s.find(token) != std::string::npos) return true;
  return false;
}

TEST(CoreNamesNoStrategy, TheScannerFindsWhatItMust) {
  const std::vector<Watched> watched = {
      {"limit_cycle", "strategy"}, {"kanayama", "strategy"}, {"det_min", "option"}, {"r_v", "option"}};
  const std::string source = R"src(
// limit_cycle and r_v in a comment are fine; so is det_min in /* this */ one
/* a block comment: LimitCycle kanayama
   delta */
constexpr double kDetMinDefault = 0.05;
enum class Mode { LimitCycle, to_target };
double limit_cycle_margin = 1e-9, r_v_auto = 2.5e+3;
int cycle_enter = 0, limit = 1, kanayamas = 1'000, det_minimum = 0x1F;
const char* message = "give r_v > 0 (or delta)";
const char* other = "l_rate_max, the cycle_leave trigger, a limit-cycle field, over_v";
const char quote = '"'; const char* after_quote = "KanayamaError";
auto raw = R"x(raw text "with" det_min)x";
)src";
  const std::vector<std::string> v = violations(source, watched);
  std::string all;
  for (const std::string& s : v) all += s + "\n";
  EXPECT_TRUE(found(v, "`kDetMinDefault`")) << all;      // camel case, contiguous components
  EXPECT_TRUE(found(v, "`LimitCycle`")) << all;          // an enum value
  EXPECT_TRUE(found(v, "`limit_cycle_margin`")) << all;  // snake case, a prefix
  EXPECT_TRUE(found(v, "`r_v_auto`")) << all;
  EXPECT_TRUE(found(v, "\"r_v\"")) << all;               // a word of a message
  EXPECT_TRUE(found(v, "\"KanayamaError\"")) << all;     // after a character literal that holds a quote
  EXPECT_TRUE(found(v, "\"det_min\"")) << all;           // inside a raw string
  // Lookalikes that name nothing: a trigger, one component of a name, a
  // longer component, prose, numbers, comments (lines 2 to 4).
  EXPECT_FALSE(found(v, "cycle_enter")) << all;
  EXPECT_FALSE(found(v, "`limit`")) << all;
  EXPECT_FALSE(found(v, "kanayamas")) << all;
  EXPECT_FALSE(found(v, "det_minimum")) << all;
  EXPECT_FALSE(found(v, "cycle_leave")) << all;
  EXPECT_FALSE(found(v, "over_v")) << all;
  EXPECT_FALSE(found(v, "line 2:")) << all;
  EXPECT_FALSE(found(v, "line 3:")) << all;
  EXPECT_FALSE(found(v, "line 4:")) << all;
  EXPECT_EQ(v.size(), 7u) << all;
  EXPECT_EQ(components("HTTPServerLimitCycle"), (std::vector<std::string>{"http", "server", "limit", "cycle"}));
}

// An option name declared this many times (distinct descriptions) is generic.
constexpr std::size_t kManyDeclarations = 3;

TEST(CoreNamesNoStrategy, NoStrategyOrOptionNameInCoreSources) {
  const StrategyRegistry& r = experiments::strategies();
  std::set<std::string> strategies;
  std::map<std::string, std::set<std::string>> option_owners;        // option -> the strategies that declare it
  std::map<std::string, std::set<std::string>> option_declarations;  // option -> its descriptions
  auto add = [&](const auto& registry) {
    for (const auto& [name, entry] : registry.entries()) {
      strategies.insert(name);
      for (const ParamInfo& p : entry.params) {
        option_owners[p.name].insert(name);
        option_declarations[p.name].insert(p.description);
      }
    }
  };
  add(r.references);
  add(r.trackers);
  add(r.formations);
  add(r.faults);
  add(r.filters);
  for (const auto& [name, preset] : r.formation_presets) {
    strategies.insert(name);
    for (const ParamInfo& p : preset.params) {
      option_owners[p.name].insert(name);
      option_declarations[p.name].insert(p.description);
    }
  }
  // The exemptions, each with its reason.
  std::map<std::string, std::string> exempt;
  // The shapes and motions of the scenario format (world.obstacles[i].type,
  // motion.type), also analytic references' names.
  for (const char* w : {"circle", "line", "waypoints"}) exempt[w] = "an obstacle shape or motion of the scenario format";
  // The fault kinds are the keys of the scenario's `faults:` map, which core reads.
  for (const auto& [name, entry] : r.faults.entries()) exempt[name] = "a key of the scenario's faults: map";
  // Keys of the scenario format that a strategy's option of the same name
  // mirrors: the simulation's stuck check (simulation.stuck_window,
  // stuck_progress; the potential field's own), a robot's limit
  // (limits.wheel_speed_max; the actuation fault's clamp), a heading in
  // degrees (a pose's map form {position, heading_deg}; also the scenario
  // families' keys), the world's obstacles that have a `motion:` (the limit
  // cycle's option moving_obstacles turns on its reaction to them).
  for (const char* w : {"stuck_window", "stuck_progress", "wheel_speed_max", "heading_deg", "moving_obstacles"})
    exempt[w] = "a word of the scenario format";
  // What core's interfaces ask of every strategy of a kind, which a
  // strategy's options of those names set: a safety filter's
  // (safety_filter.hpp: sensing_range(), max_neighbours(), sees_team_mates()),
  // a reference generator's (GeneratorSpecs::replan_period).
  for (const char* w : {"sensing_range", "max_neighbours", "team_mates", "replan_period"})
    exempt[w] = "a notion of a core interface";
  // Generic option names that many strategies share (a speed [m/s], a
  // radius [m], a gain k [1/s]).
  for (const char* w : {"speed", "radius", "k"}) exempt[w] = "a generic option name many strategies share";

  std::vector<Watched> watched;
  std::vector<std::string> one_word;  // options not watched (one component), printed
  for (const std::string& s : strategies)
    if (!exempt.count(s)) watched.push_back({s, "strategy"});
  for (const auto& [option, owners] : option_owners) {
    if (exempt.count(option) || strategies.count(option) || option_declarations[option].size() >= kManyDeclarations) continue;
    if (components(option).size() < 2) {
      one_word.push_back(option);
      continue;
    }
    std::string of;
    for (const std::string& o : owners) of += (of.empty() ? "" : " and ") + o;
    watched.push_back({option, "option of " + of});
  }
  std::string listed;
  for (const std::string& w : one_word) listed += " " + w;
  std::printf("one-word options, not watched:%s\n", listed.c_str());
  // The registry is the one `lcform run` uses: the paper's strategy and its
  // options are among the watched names (the guard is not empty).
  auto watches = [&](const std::string& n) {
    return std::any_of(watched.begin(), watched.end(), [&](const Watched& w) { return w.name == n; });
  };
  for (const char* n : {"limit_cycle", "kanayama", "separation_bearing", "separation_separation", "consensus", "k_l",
                        "k_psi", "psi_deg", "l_a", "l_b", "det_min", "r_v", "release_angle_deg", "cluster_max_radius"})
    EXPECT_TRUE(watches(n)) << n << " is not watched";
  ASSERT_GT(watched.size(), 40u);

  int files = 0;
  std::size_t tokens = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(LCFORM_SOURCE_DIR) / "core")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".cpp" && ext != ".hpp" && ext != ".h") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    ++files;
    tokens += cpp_tokens(text.str()).size();
    for (const std::string& v : violations(text.str(), watched))
      ADD_FAILURE() << fs::relative(entry.path(), LCFORM_SOURCE_DIR).string() << " " << v;
  }
  EXPECT_GT(files, 60);      // the scan saw core/ and core/collision
  EXPECT_GT(tokens, 30000u);
}

}  // namespace
}  // namespace lcform
