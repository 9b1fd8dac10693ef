// The command that reruns one episode of a suite: the suite file with the
// same command-line changes, and --episode METHOD/FAMILY/SEED_INDEX.
#include <string>

#include "lcform/experiments/compare.hpp"

namespace lcform::experiments {

namespace {

/// A shell word: as it is when it is plain, else in single quotes.
std::string shell_word(const std::string& s) {
  bool plain = !s.empty();
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    std::string("_./=+-:,@%").find(c) != std::string::npos;
    plain = plain && ok;
  }
  if (plain) return s;
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string episode_command(const Suite& suite, int method, int family, int seed_index) {
  const std::string& m = suite.methods.at(static_cast<std::size_t>(method)).name;
  const std::string& f = suite.families.at(static_cast<std::size_t>(family)).name;
  std::string cmd = "lcform compare " + shell_word(suite.file);
  for (const std::string& plugin : suite.cli_plugins) cmd += " --plugin " + shell_word(plugin);
  for (const Override& o : suite.cli_overrides) cmd += " --set " + shell_word(o.path + "=" + o.value);
  for (const Override& o : suite.cli_scenario_overrides) cmd += " --scenario-set " + shell_word(o.path + "=" + o.value);
  if (suite.cli_seeds > 0) cmd += " --seeds " + std::to_string(suite.cli_seeds);
  const std::string id = m + "/" + f + "/" + std::to_string(seed_index);
  cmd += " --episode " + shell_word(id) + " --out " + shell_word("out/" + suite.name + "-episodes/" + m + "_" + f + "_" + std::to_string(seed_index));
  return cmd;
}

}  // namespace lcform::experiments
