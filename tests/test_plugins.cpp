// Plugins through the `lcform` program (tests/plugins/ builds them): a
// strategy from a plugin gives the same run bit for bit as the built-in class
// it registers, in run and in compare's worker threads; list and provenance
// name the plugin; a wrong ABI tag, a missing entry point, a name clash, a
// missing file and a `plugins:` list the command line does not allow are
// each refused with exit 2 and the reason.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lcform/core/abi.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/plugins.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/experiments/version.hpp"

namespace lcform {
namespace {

namespace fs = std::filesystem;

const fs::path kLcform = fs::path(LCFORM_BINARY_DIR) / "lcform";
const std::string kPaper = std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml";
const std::string kTracker = fs::canonical(LCFORM_TEST_TRACKER_PLUGIN).string();

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / "plugins" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `lcform ARGS` with stdout and stderr captured in `dir`.
Result lcform(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string command = kLcform.string() + " " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read(out);
  r.err = read(err);
  return r;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

nlohmann::json summary(const fs::path& run_dir) { return nlohmann::json::parse(read(run_dir / "summary.json")); }

TEST(Plugins, VersionPrintsVersionCommitAndAbiTag) {
  const fs::path dir = fresh_dir("version");
  const Result r = lcform("--version", dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "lcform " LCFORM_VERSION_STRING " (commit ")) << r.out;
  EXPECT_TRUE(contains(r.out, "ABI tag: " + experiments::abi_tag() + "\n")) << r.out;
  // The tag's four pieces.
  EXPECT_TRUE(contains(experiments::abi_tag(), "lcform " LCFORM_VERSION_STRING "; "));
  EXPECT_TRUE(contains(experiments::abi_tag(), LCFORM_ABI_COMPILER));
  EXPECT_TRUE(contains(experiments::abi_tag(), LCFORM_ABI_STDLIB));
  EXPECT_TRUE(contains(experiments::abi_tag(), "; Jet size " + std::to_string(kAbiJetSize)));
}

TEST(Plugins, PluginStrategyRunsBitForBitAsTheBuiltInOne) {
  const fs::path dir = fresh_dir("run");
  const Result builtin = lcform("run " + kPaper + " --no-plots --quiet --out " + (dir / "builtin").string(), dir);
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;
  const Result plugin = lcform("run " + kPaper + " --plugin " + LCFORM_TEST_TRACKER_PLUGIN +
                                   " --set leader.tracking.type=kanayama_plugin --no-plots --quiet --out " +
                                   (dir / "plugin").string(),
                               dir);
  ASSERT_EQ(plugin.exit_code, 0) << plugin.err;
  const nlohmann::json a = summary(dir / "builtin"), b = summary(dir / "plugin");
  EXPECT_EQ(a["provenance"]["trajectory_hash"], b["provenance"]["trajectory_hash"]);
  EXPECT_EQ(a["provenance"]["plugins"], nlohmann::json::array());
  // Provenance: path, version and the FNV-1a 64 of the file's bytes.
  ASSERT_EQ(b["provenance"]["plugins"].size(), 1u);
  const nlohmann::json& p = b["provenance"]["plugins"][0];
  EXPECT_EQ(p["path"], kTracker);
  EXPECT_EQ(p["version"], "1.2.3");
  EXPECT_EQ(p["file_hash"], fnv1a_hex(read(kTracker)));
  // The resolved scenario names the plugin it needs (absolute path) and reruns
  // to the same trajectory where the command line allows the plugin.
  const fs::path resolved = dir / "plugin" / "scenario.resolved.yaml";
  EXPECT_TRUE(contains(read(resolved), "plugins:\n  - \"" + kTracker + "\"")) << read(resolved);
  const Result refused = lcform("validate " + resolved.string(), dir);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(contains(refused.err, "--allow-plugins")) << refused.err;
  const Result again = lcform("run " + resolved.string() + " --allow-plugins --no-plots --quiet --out " +
                                  (dir / "again").string(), dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(summary(dir / "again")["provenance"]["trajectory_hash"], a["provenance"]["trajectory_hash"]);
}

TEST(Plugins, ListMarksWhereAStrategyComesFrom) {
  const fs::path dir = fresh_dir("list");
  const Result r = lcform("list --plugin " + std::string(LCFORM_TEST_TRACKER_PLUGIN), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "  kanayama_plugin: Kanayama's tracking law, registered by a test plugin [exact derivatives] [plugin " +
                                  kTracker + "]\n    k1 "))
      << r.out;
  const std::size_t builtin = r.out.find("\n  kanayama: ");
  ASSERT_NE(builtin, std::string::npos);
  EXPECT_FALSE(contains(r.out.substr(builtin, r.out.find('\n', builtin + 1) - builtin), "[plugin"));
}

TEST(Plugins, WrongAbiTagIsRefusedNamingBothTags) {
  const fs::path dir = fresh_dir("wrong-abi");
  const Result r = lcform("validate " + kPaper + " --plugin " + LCFORM_TEST_WRONG_ABI_PLUGIN, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, LCFORM_TEST_WRONG_ABI_PLUGIN)) << r.err;
  EXPECT_TRUE(contains(r.err, "ABI tag mismatch")) << r.err;
  EXPECT_TRUE(contains(r.err, "'lcform 0.0.0; gcc 1.2.3; libstdc++ cxx11-abi 0; Jet size 99'")) << r.err;
  EXPECT_TRUE(contains(r.err, "'" + experiments::abi_tag() + "'")) << r.err;
  EXPECT_FALSE(contains(r.err, "entry point of a plugin with a wrong ABI tag was called")) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Plugins, MissingEntryPointIsRefused) {
  const fs::path dir = fresh_dir("no-entry");
  const Result r = lcform("list --plugin " + std::string(LCFORM_TEST_NO_ENTRY_PLUGIN), dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, std::string(LCFORM_TEST_NO_ENTRY_PLUGIN) +
                                  ": not an lcform plugin: it exports no entry point lcform_register_plugin"))
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // list printed nothing
}

TEST(Plugins, NameClashIsRefusedAndNothingOfThePluginIsLoaded) {
  const fs::path dir = fresh_dir("clash");
  const Result r = lcform("list --plugin " + std::string(LCFORM_TEST_CLASH_PLUGIN), dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "tracking controller 'kanayama' (built in)")) << r.err;
  EXPECT_TRUE(contains(r.err, "the dropout fallback (already 'separation_bearing', the plugin names 'kanayama_clash_new')"))
      << r.err;
  EXPECT_FALSE(contains(r.err, "tracking controller 'kanayama_clash_new'")) << r.err;
  // The same plugin file under a second name clashes with its first load.
  const fs::path copy = dir / "copy_of_tracker_plugin.so";
  fs::copy_file(LCFORM_TEST_TRACKER_PLUGIN, copy);
  const Result twice = lcform("list --plugin " + std::string(LCFORM_TEST_TRACKER_PLUGIN) + " --plugin " + copy.string(), dir);
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_TRUE(contains(twice.err, "tracking controller 'kanayama_plugin' (from plugin " + kTracker + ")")) << twice.err;
  // The same file twice is one plugin.
  const Result same = lcform("list --plugin " + std::string(LCFORM_TEST_TRACKER_PLUGIN) + " --plugin " +
                                 std::string(LCFORM_TEST_TRACKER_PLUGIN), dir);
  EXPECT_EQ(same.exit_code, 0) << same.err;
}

TEST(Plugins, MissingFileAndNonLibraryAreRefused) {
  const fs::path dir = fresh_dir("missing");
  const Result missing = lcform("run " + kPaper + " --plugin " + (dir / "nowhere.so").string(), dir);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(contains(missing.err, "--plugin " + (dir / "nowhere.so").string() + ": no such plugin file")) << missing.err;
  const Result text = lcform("validate " + kPaper + " --plugin " + kPaper, dir);
  EXPECT_EQ(text.exit_code, 2);
  EXPECT_TRUE(contains(text.err, kPaper + ": cannot load it as a shared library")) << text.err;
  EXPECT_TRUE(fs::is_empty(dir / "stdout.txt"));
}

/// The paper scenario with the plugin's tracker and a `plugins:` list naming
/// the plugin relative to the file's folder.
/// The paper's scenario with its leader's tracking controller of type `type`.
std::string paper_with_tracker(const std::string& type) {
  std::string text = read(kPaper);
  const std::string tracking = "tracking: {type: kanayama,";
  const std::size_t at = text.find(tracking);
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) text.replace(at, tracking.size(), "tracking: {type: " + type + ",");
  return text;
}

fs::path scenario_with_plugins_key(const fs::path& dir, const std::string& name = "with_plugin.yaml") {
  std::string text = paper_with_tracker("kanayama_plugin");
  const std::string relative = fs::relative(kTracker, dir).string();
  text += "plugins: [" + relative + "]\n";
  const fs::path file = dir / name;
  write(file, text);
  return file;
}

TEST(Plugins, FilePluginsNeedTheCommandLinesPermission) {
  const fs::path dir = fresh_dir("permission");
  const fs::path file = scenario_with_plugins_key(dir);
  const Result refused = lcform("validate " + file.string(), dir);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(contains(refused.err, file.string() + ":")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "key 'plugins[0]'")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "--allow-plugins")) << refused.err;
  const Result run_refused = lcform("run " + file.string() + " --no-plots --out " + (dir / "out").string(), dir);
  EXPECT_EQ(run_refused.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "out"));

  const Result allowed = lcform("validate " + file.string() + " --allow-plugins", dir);
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
  const Result named = lcform("validate " + file.string() + " --plugin " + LCFORM_TEST_TRACKER_PLUGIN, dir);
  EXPECT_EQ(named.exit_code, 0) << named.err;
  // Another plugin on the command line does not allow this one.
  const Result other = lcform("validate " + file.string() + " --plugin " + LCFORM_TEST_NO_ENTRY_PLUGIN, dir);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_TRUE(contains(other.err, "key 'plugins[0]'")) << other.err;
}

TEST(Plugins, MalformedPluginsListIsABadFile) {
  const fs::path dir = fresh_dir("malformed");
  write(dir / "bad.yaml", read(kPaper) + "plugins: 5\n");
  const Result r = lcform("validate " + (dir / "bad.yaml").string() + " --allow-plugins", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "bad.yaml:")) << r.err;
  EXPECT_TRUE(contains(r.err, "key 'plugins': wrong type: expected a list of plugin files")) << r.err;
  write(dir / "missing.yaml", read(kPaper) + "plugins: [no_such_plugin.so]\n");
  const Result m = lcform("validate " + (dir / "missing.yaml").string() + " --allow-plugins", dir);
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_TRUE(contains(m.err, "key 'plugins[0]': no such plugin file: " + (dir / "no_such_plugin.so").string())) << m.err;
}

// An unknown strategy name may be a plugin's: the error says which plugins
// are loaded and how to load one, for run, validate, compare and tune alike.
TEST(Plugins, UnknownStrategyNameSaysWhichPluginsAreLoaded) {
  const fs::path dir = fresh_dir("unknown-name");
  const std::string text = paper_with_tracker("tangent_tracker");
  write(dir / "unknown.yaml", text);
  const std::string hint = "hint: a strategy from a plugin needs the plugin loaded: --plugin FILE";
  const Result none = lcform("validate " + (dir / "unknown.yaml").string(), dir);
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(contains(none.err, "no tracking controller named 'tangent_tracker'")) << none.err;
  EXPECT_TRUE(contains(none.err, hint)) << none.err;
  EXPECT_TRUE(contains(none.err, "plugins loaded: none")) << none.err;
  const Result one = lcform("run " + (dir / "unknown.yaml").string() + " --no-plots --plugin " + kTracker + " --out " +
                                (dir / "out").string(), dir);
  EXPECT_EQ(one.exit_code, 2);
  EXPECT_TRUE(contains(one.err, "plugins loaded: " + kTracker + "\n")) << one.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  write(dir / "suite.yaml", "name: unknown_suite\nbase_scenario: " + kPaper +
                                "\nmethods:\n  - {name: m, reference: {type: tangent_bug}}\n"
                                "families:\n  - {type: single_obstacle, seeds: 1}\n");
  const Result suite = lcform("compare " + (dir / "suite.yaml").string() + " --no-plots --out " + (dir / "out").string(), dir);
  EXPECT_EQ(suite.exit_code, 2);
  EXPECT_TRUE(contains(suite.err, "methods[0].reference.type")) << suite.err;
  EXPECT_TRUE(contains(suite.err, hint)) << suite.err;
  // A refusal that names no unknown strategy gives no hint.
  const Result other = lcform("validate " + (dir / "unknown.yaml").string() + " --set leader.tracking.type=kanayama --set simulation.dt=-1", dir);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_FALSE(contains(other.err, "hint:")) << other.err;
}

// A file that names its plugin where it was built elsewhere runs with a
// --plugin of the same file name; a --plugin of another name does not stand in.
TEST(Plugins, CommandLinePluginOfTheSameFileNameStandsInForAMissingOne) {
  const fs::path dir = fresh_dir("stand-in");
  const std::string text = paper_with_tracker("kanayama_plugin");
  const std::string file_name = fs::path(kTracker).filename().string();
  write(dir / "elsewhere.yaml", text + "plugins: [/nonexistent/build/" + file_name + "]\n");
  const Result stood_in = lcform("validate " + (dir / "elsewhere.yaml").string() + " --plugin " + kTracker, dir);
  EXPECT_EQ(stood_in.exit_code, 0) << stood_in.err;
  const Result other = lcform("validate " + (dir / "elsewhere.yaml").string() + " --plugin " + LCFORM_TEST_NO_ENTRY_PLUGIN, dir);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_TRUE(contains(other.err, "key 'plugins[0]': no such plugin file: /nonexistent/build/" + file_name)) << other.err;
}

std::map<std::string, std::string> hashes_by_method_and_episode(const std::string& csv) {
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream h(header);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  std::map<std::string, std::string> out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream l(line);
    for (std::string c; std::getline(l, c, ',');) cells.push_back(c);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) row[names[i]] = cells[i];
    out[row["method"] + "/" + row["family"] + "/" + row["seed"]] = row["trajectory_hash"];
  }
  return out;
}

// compare's worker threads use the plugin the command loaded: the plugin's
// tracker gives every episode the same trajectory as the built-in one.
TEST(Plugins, CompareWorkersUseThePluginsOfTheSuite) {
  const fs::path dir = fresh_dir("compare");
  write(dir / "suite.yaml", "name: plugin_suite\nseed: 3\nbase_scenario: " + kPaper +
                                "\nset: [simulation.duration=40]\nplugins: [" + kTracker + "]\n"
                                "methods:\n"
                                "  - {name: builtin, reference: {type: limit_cycle}}\n"
                                "  - {name: plugin, reference: {type: limit_cycle}, set: [leader.tracking.type=kanayama_plugin]}\n"
                                "families:\n  - {type: single_obstacle, seeds: 3}\n");
  const Result refused = lcform("compare " + (dir / "suite.yaml").string() + " --no-plots --quiet --out " +
                                    (dir / "out").string(), dir);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(contains(refused.err, "key 'plugins[0]'")) << refused.err;
  const Result r = lcform("compare " + (dir / "suite.yaml").string() + " --allow-plugins --jobs 2 --no-plots --quiet --out " +
                              (dir / "out").string(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto hashes = hashes_by_method_and_episode(read(dir / "out" / "results.csv"));
  ASSERT_EQ(hashes.size(), 6u);
  int compared = 0;
  for (const auto& [key, hash] : hashes) {
    if (key.rfind("builtin/", 0) != 0) continue;
    const auto twin = hashes.find("plugin/" + key.substr(8));
    ASSERT_NE(twin, hashes.end()) << key;
    EXPECT_EQ(twin->second, hash) << key;
    EXPECT_EQ(hash.size(), 16u);
    ++compared;
  }
  EXPECT_EQ(compared, 3);
}

TEST(Plugins, TuningFilesListPluginsToo) {
  const fs::path dir = fresh_dir("tuning");
  scenario_with_plugins_key(dir, "train.yaml");
  scenario_with_plugins_key(dir, "test.yaml");
  write(dir / "tune.yaml", "name: plugin_tune\nplugins: [" + fs::relative(kTracker, dir).string() +
                               "]\nparameters:\n  - {key: leader.tracking.k1, min: 0.5, max: 5}\n"
                               "train: {scenarios: [train.yaml]}\ntest: {scenarios: [test.yaml]}\ncost: {tracking: 1.0}\n");
  const Result refused = lcform("validate " + (dir / "tune.yaml").string(), dir);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_TRUE(contains(refused.err, "tune.yaml:")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "key 'plugins[0]'")) << refused.err;
  const Result allowed = lcform("validate " + (dir / "tune.yaml").string() + " --allow-plugins", dir);
  EXPECT_EQ(allowed.exit_code, 0) << allowed.err;
  EXPECT_TRUE(contains(allowed.out, "valid tuning file 'plugin_tune'")) << allowed.out;
}

// The library API: load_plugin marks the origin and loads a file once.
TEST(Plugins, LoadPluginExtendsTheProgramsRegistry) {
  EXPECT_EQ(experiments::strategies().trackers.find("kanayama_plugin"), nullptr);
  const experiments::LoadedPlugin& p = experiments::load_plugin(LCFORM_TEST_TRACKER_PLUGIN);
  EXPECT_EQ(p.path, kTracker);
  ASSERT_EQ(p.strategies.size(), 1u);
  EXPECT_EQ(p.strategies[0], "tracking controller 'kanayama_plugin'");
  const auto* entry = experiments::strategies().trackers.find("kanayama_plugin");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->origin, kTracker);
  EXPECT_EQ(experiments::strategies().trackers.find("kanayama")->origin, "built-in");
  EXPECT_EQ(&experiments::load_plugin(kTracker), &p);
  EXPECT_EQ(experiments::loaded_plugins().size(), 1u);
  EXPECT_THROW(experiments::load_plugin(LCFORM_TEST_CLASH_PLUGIN), experiments::PluginError);
  EXPECT_EQ(experiments::strategies().trackers.find("kanayama_clash_new"), nullptr);  // all or nothing
  EXPECT_EQ(experiments::strategies().dropout_fallback, "separation_bearing");
}

// The command report.md prints to rerun one episode loads the plugins the
// suite was read with, so that it runs as printed. (After the test of
// load_plugin, which needs the plugin not yet loaded when the tests share a process.)
TEST(Plugins, EpisodeRerunCommandCarriesThePlugins) {
  const fs::path dir = fresh_dir("episode-rerun");
  write(dir / "suite.yaml", "name: plugin_rerun\nseed: 3\nbase_scenario: " + kPaper +
                                "\nset: [simulation.duration=40]\n"
                                "methods:\n  - {name: plugin, reference: {type: limit_cycle}, set: [leader.tracking.type=kanayama_plugin]}\n"
                                "families:\n  - {type: single_obstacle, seeds: 1}\n");
  experiments::load_plugin(LCFORM_TEST_TRACKER_PLUGIN);
  const experiments::Suite suite =
      experiments::load_suite_file((dir / "suite.yaml").string(), experiments::strategies(), {});
  const std::string command = experiments::episode_command(suite, 0, 0, 0);
  EXPECT_TRUE(contains(command, " --plugin " + kTracker + " ")) << command;
  ASSERT_EQ(command.rfind("lcform ", 0), 0u) << command;
  // As printed (the program's name aside), from the folder it names its output in.
  const Result rerun = lcform("--version >/dev/null && cd '" + dir.string() + "' && " + kLcform.string() + " " +
                                   command.substr(7) + " --no-plots --quiet",
                               dir);
  EXPECT_EQ(rerun.exit_code, 0) << command << "\n" << rerun.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "plugin_rerun-episodes" / "plugin_single_obstacle_0" / "summary.json")) << rerun.out;
}

}  // namespace
}  // namespace lcform
