// Core knows no strategy by name (registry.hpp): no source file of
// lcform_core or lcform_collision holds the name of a registered strategy,
// formation preset or fault as a string literal, nor the name of one of
// their options. What core needs to know of a strategy comes from the
// registry's declarations (roles, the dropout fallback, checks).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

namespace fs = std::filesystem;

/// Every quoted string literal of the C++ files under `root`, with its file.
std::vector<std::pair<std::string, std::string>> literals_under(const fs::path& root) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".cpp" && ext != ".hpp") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s[i] == '/' && i + 1 < s.size() && s[i + 1] == '/') {  // a comment: to the end of the line
        while (i < s.size() && s[i] != '\n') ++i;
        continue;
      }
      if (s[i] == '\'') {  // a character literal ('"' among them)
        i += s[i + 1] == '\\' ? 3 : 2;
        continue;
      }
      if (s[i] != '"') continue;
      std::string literal;
      for (++i; i < s.size() && s[i] != '"'; ++i) {
        if (s[i] == '\\') ++i;
        if (i < s.size()) literal += s[i];
      }
      out.push_back({literal, entry.path().string()});
    }
  }
  return out;
}

TEST(CoreNamesNoStrategy, NoStrategyOrOptionNameInCoreSources) {
  const StrategyRegistry& r = experiments::strategies();
  std::set<std::string> names;
  auto add = [&](const auto& registry) {
    for (const auto& [name, entry] : registry.entries()) {
      names.insert(name);
      for (const ParamInfo& p : entry.params) names.insert(p.name);
    }
  };
  add(r.references);
  add(r.trackers);
  add(r.formations);
  add(r.faults);
  add(r.filters);
  for (const auto& [name, preset] : r.formation_presets) {
    names.insert(name);
    for (const ParamInfo& p : preset.params) names.insert(p.name);
  }
  // Words of the scenario format itself that a strategy or option also uses,
  // which core reads as format keys, not as a strategy's: the obstacle shape
  // `circle` (also an analytic reference), the reference mode `limit_cycle`
  // of leader.csv (also the generator), a robot's limit `wheel_speed_max`
  // (also the actuation fault's clamp), the simulation's stuck check
  // `stuck_window`, `stuck_progress` (also the potential field's own), the
  // obstacle motion `waypoints` (also an analytic reference).
  const std::set<std::string> format_words = {"circle", "limit_cycle", "wheel_speed_max", "stuck_window",
                                               "stuck_progress", "radius", "center", "points", "time", "robot", "waypoints",
                                               "mode", "speed", "l", "latency", "dt"};
  ASSERT_GT(names.size(), 20u);
  int checked = 0;
  for (const fs::path& root : {fs::path(LCFORM_SOURCE_DIR) / "core"}) {
    for (const auto& [literal, file] : literals_under(root)) {
      ++checked;
      if (format_words.count(literal)) continue;
      EXPECT_EQ(names.count(literal), 0u) << file << " names the strategy or option \"" << literal << "\"";
    }
  }
  EXPECT_GT(checked, 200);  // the scan saw the core's literals
}

}  // namespace
}  // namespace lcform
