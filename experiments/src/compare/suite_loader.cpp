// Reading a suite file: every key is checked for type and range and every
// problem is collected (file, key, kind, reason, line), as the scenario
// loader does; then each method is loaded on each family's first seed, so
// that a bad generator option or override is reported before anything runs.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "lcform/core/yaml_reader.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/plugins.hpp"
#include "lcform/core/occupancy_map.hpp"
#include "lcform/core/scenario_family.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/experiments/compare_families.hpp"
#include "lcform/experiments/data_files.hpp"

namespace lcform::experiments {

namespace fs = std::filesystem;

namespace {

std::string join(const std::vector<std::string>& words) {
  std::string all;
  for (const std::string& w : words) all += (all.empty() ? "" : ", ") + w;
  return all;
}

/// The suite file's reader: the one YAML reader of lcform (yaml_reader.hpp).
using SuiteReader = YamlReader;

/// The caps of a suite (README "Caps"): seeds per family, episodes in all.
constexpr double kMaxSeedsPerFamily = 1e6;
constexpr double kMaxEpisodes = 1e6;

/// Scalars are emitted as written (their text), quoted ones quoted.
std::string flow_yaml(const YAML::Node& node) { return dump_yaml(node, true); }

fs::path resolve(const std::string& file, const std::string& base_dir);

void read_method(SuiteReader& r, const YAML::Node& node, const std::string& key, const std::string& base_dir,
                 const StrategyRegistry& registry, Suite* suite) {
  if (!r.check_map(node, key, {"name", "description", "reference", "params", "set"})) return;
  MethodSpec m;
  if (const YAML::Node n = node["name"]) {
    if (const auto v = r.path_name(n, key + ".name")) m.name = *v;
  } else {
    r.error(key + ".name", ErrorKind::missing_key, "required: the method's name", &node);
  }
  if (const YAML::Node n = node["description"]) m.description = r.text(n, key + ".description").value_or("");
  const YAML::Node ref = node["reference"];
  if (!ref) {
    r.error(key + ".reference", ErrorKind::missing_key, "required: {type: <reference generator>, options...}", &node);
  } else if (!ref.IsMap()) {
    r.error(key + ".reference", ErrorKind::wrong_type, "expected a map {type: ..., options...}", &ref);
  } else if (!ref["type"]) {
    r.error(key + ".reference.type", ErrorKind::missing_key, "required: the reference generator's name", &ref);
  } else if (const YAML::Node type_node = ref["type"]; const auto type = r.text(type_node, key + ".reference.type")) {
    m.reference_type = *type;
    if (registry.references.find(*type) == nullptr) {
      std::string reason = "no reference generator '" + *type + "'";
      if (const auto guess = closest_match(*type, registry.references.names())) reason += " (did you mean '" + *guess + "'?)";
      r.error(key + ".reference.type", ErrorKind::unknown_strategy, reason + "; known: " + join(registry.references.names()),
              &type_node);
    }
    for (const auto& kv : ref) {
      if (!kv.first.IsScalar()) {
        r.error(key + ".reference", ErrorKind::wrong_type, "a key of this map is a list or map, not a name", &kv.first);
        continue;
      }
      const std::string name = kv.first.Scalar();
      if (name != "type") m.reference_options.emplace_back(name, flow_yaml(kv.second));
    }
  }
  // `params: FILE` (a tuned.yaml, relative to the suite): applied before the
  // method's `set:`, as `--params` is before `--set` on the command line.
  if (const YAML::Node n = node["params"]) {
    if (const auto file = r.text(n, key + ".params")) {
      const fs::path path = resolve(*file, base_dir);
      try {
        m.sets = load_params_file(path.string());
        m.params = path.string();
      } catch (const ScenarioError& e) {
        for (const ScenarioIssue& issue : e.issues()) r.error(key + ".params", issue.kind, issue.message(), &n);
      }
    }
  }
  if (const YAML::Node n = node["set"]) {
    std::vector<Override> sets = r.overrides(n, key + ".set");
    m.sets.insert(m.sets.end(), sets.begin(), sets.end());
  }
  suite->methods.push_back(std::move(m));
}

/// A file named by the suite, through the one reader's checks (a regular
/// file of bounded size); `*why` says what is wrong when it cannot be read.
std::string read_text_file(const fs::path& path, std::string* why) {
  try {
    return read_input_file(path.string());
  } catch (const ScenarioError& e) {
    *why = e.issues().front().reason;
    return {};
  }
}

fs::path resolve(const std::string& file, const std::string& base_dir) {
  return (fs::path(file).is_absolute() ? fs::path(file) : fs::path(base_dir) / file).lexically_normal();
}

/// fixed: `scenarios: [files]`, one episode each; perturbed: an optional
/// `base_scenario:` (default the suite's base).
void read_family_files(SuiteReader& r, const YAML::Node& node, const std::string& key, const std::string& base_dir,
                       const Suite& suite, FamilySpec* f) {
  if (f->type == FamilyType::fixed) {
    const YAML::Node list = node["scenarios"];
    if (!list || !list.IsSequence() || list.size() == 0) {
      r.error(key + ".scenarios", list ? ErrorKind::wrong_type : ErrorKind::missing_key,
              "required: a non-empty list of scenario files (relative to the suite file), one episode each",
              list ? &list : &node);
      return;
    }
    if (node["seeds"])
      r.error(key + ".seeds", ErrorKind::infeasible, "a fixed family has one episode per scenario file: leave seeds out",
              &node);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item_key = key + ".scenarios[" + std::to_string(i) + "]";
      const YAML::Node item = list[i];
      const auto file = r.text(item, item_key);
      if (!file) continue;
      const fs::path path = resolve(*file, base_dir);
      std::string why;
      const std::string text = read_text_file(path, &why);
      if (!why.empty()) {
        r.error(item_key, ErrorKind::io, "'" + path.string() + "' " + why, &item);
        continue;
      }
      f->scenario_files.push_back(path.string());
      f->scenario_texts.push_back(text);
    }
    f->seeds = static_cast<int>(f->scenario_files.size());
    return;
  }
  if (f->type == FamilyType::map) {
    // map: the occupancy map the pairs are drawn on; read here, so that a bad
    // one is the suite's error (named at families[i].map) before anything runs.
    const YAML::Node n = node["map"];
    if (!n) {
      r.error(key + ".map", ErrorKind::missing_key, "required: the occupancy map file (ROS map_server YAML), relative to the suite file", &node);
      return;
    }
    const auto file = r.text(n, key + ".map");
    if (!file) return;
    // Absolute: the episode's scenario names it as world.map, which a scenario reads relative to itself.
    const fs::path path = fs::absolute(resolve(*file, base_dir)).lexically_normal();
    try {
      (void)load_map_file(path.string());
      f->map_file = path.string();
    } catch (const ScenarioError& e) {
      for (const ScenarioIssue& issue : e.issues()) r.error(key + ".map", issue.kind, issue.message(), &n);
    }
    return;
  }
  if (f->type == FamilyType::perturbed) {
    if (const YAML::Node n = node["base_scenario"]) {
      const auto file = r.text(n, key + ".base_scenario");
      if (!file) return;
      const fs::path path = resolve(*file, base_dir);
      std::string why;
      const std::string text = read_text_file(path, &why);
      if (!why.empty()) {
        r.error(key + ".base_scenario", ErrorKind::io, "'" + path.string() + "' " + why, &n);
        return;
      }
      f->scenario_files.push_back(path.string());
      f->scenario_texts.push_back(text);
    } else {
      f->scenario_files.push_back(suite.base_source);
      f->scenario_texts.push_back(suite.base_yaml);
    }
  }
}

void read_family(SuiteReader& r, const YAML::Node& node, const std::string& key, const std::string& base_dir,
                 Suite* suite) {
  if (!node.IsMap()) {
    r.error(key, ErrorKind::wrong_type, "expected a map {type: ..., seeds: N, knobs...}", &node);
    return;
  }
  FamilySpec f;
  const YAML::Node type_node = node["type"];
  std::vector<std::string> type_names;
  for (const FamilyInfo& info : family_infos()) type_names.emplace_back(to_string(info.type));
  if (!type_node) {
    r.error(key + ".type", ErrorKind::missing_key, "required: one of " + join(type_names), &node);
    return;
  }
  const auto type = r.text(type_node, key + ".type");
  if (!type) return;
  const auto it = std::find(type_names.begin(), type_names.end(), *type);
  if (it == type_names.end()) {
    std::string reason = "no family '" + *type + "'";
    if (const auto guess = closest_match(*type, type_names)) reason += " (did you mean '" + *guess + "'?)";
    r.error(key + ".type", ErrorKind::out_of_range, reason + "; known: " + join(type_names), &type_node);
    return;
  }
  f.type = static_cast<FamilyType>(it - type_names.begin());
  const FamilyInfo& info = family_info(f.type);
  std::vector<std::string> allowed = {"type", "name", "seeds"};
  if (!info.difficulty.empty()) allowed.emplace_back("difficulty");
  if (f.type == FamilyType::fixed) allowed.emplace_back("scenarios");
  if (f.type == FamilyType::perturbed) allowed.emplace_back("base_scenario");
  if (f.type == FamilyType::map) allowed.emplace_back("map");
  for (const FamilyKnob& k : info.knobs) {
    allowed.push_back(k.name);
    f.knobs[k.name] = knob_default(k, suite->formation_radius);
  }
  r.check_map(node, key, allowed);
  f.name = *type;
  if (const YAML::Node n = node["name"]) {
    if (const auto v = r.path_name(n, key + ".name")) f.name = *v;
  }
  if (f.type != FamilyType::fixed) {
    if (const YAML::Node n = node["seeds"]) {
      if (const auto v = r.integer(n, key + ".seeds", Range::closed(1, kMaxSeedsPerFamily))) f.seeds = static_cast<int>(*v);
    } else {
      r.error(key + ".seeds", ErrorKind::missing_key, "required: how many seeds (episodes per method)", &node);
    }
  }
  if (!info.difficulty.empty() && node["difficulty"] && node[info.difficulty])
    r.error(key + ".difficulty", ErrorKind::infeasible, "give either difficulty or " + info.difficulty + " (the same knob)", &node);
  for (const FamilyKnob& k : info.knobs) {
    const bool is_difficulty = k.name == info.difficulty;
    const bool direct = static_cast<bool>(node[k.name]);
    if (!direct && !(is_difficulty && node["difficulty"])) continue;
    const YAML::Node n = direct ? node[k.name] : node["difficulty"];
    const std::string kkey = key + "." + (direct ? k.name : std::string("difficulty"));
    if (const auto v = r.number(n, kkey, k.range)) f.knobs[k.name] = *v;
  }
  read_family_files(r, node, key, base_dir, *suite, &f);
  for (const auto& [knob, reason] : family_knob_problems(f, suite->formation_radius))
    r.error(key + "." + knob, ErrorKind::infeasible, reason, &node);
  suite->families.push_back(std::move(f));
}

/// r_r of the base scenario with the suite's `set:` (the built-in families
/// scale by it); a base that does not load is reported here.
void read_formation_radius(SuiteReader& r, const StrategyRegistry& registry, Suite* suite) {
  suite->formation_radius = 0.2995;  // the paper's, to go on checking the rest of the file
  if (suite->base_yaml.empty()) return;
  LoadOptions o;
  o.overrides = suite->sets;
  o.check_reference = false;
  try {
    suite->formation_radius = formation_radius(load_scenario_text(suite->base_yaml, suite->base_source, registry, o));
  } catch (const ScenarioError& e) {
    for (const ScenarioIssue& issue : e.issues())
      r.error(issue.key.empty() ? "base_scenario" : issue.key, issue.kind,
              issue.reason + " (in the base scenario " + issue.file + " with the suite's set:)");
  }
}

void read_base(SuiteReader& r, const YAML::Node& root, const std::string& base_dir, Suite* suite) {
  if (root["base"] && root["base_scenario"]) {
    r.error("base", ErrorKind::infeasible, "give either base_scenario (a file) or base (inline), not both", &root);
    return;
  }
  if (const YAML::Node n = root["base"]) {
    if (!n.IsMap()) {
      r.error("base", ErrorKind::wrong_type, "expected a scenario map", &n);
      return;
    }
    suite->base_yaml = dump_yaml(n);  // quoted numbers stay quoted, so the scenario loader refuses them
    suite->base_source = r.file() + ":base";
    return;
  }
  fs::path path = data_file("scenarios/paper.yaml");
  if (const YAML::Node n = root["base_scenario"]) {
    const auto v = r.text(n, "base_scenario");
    if (!v) return;
    path = fs::path(*v).is_absolute() ? fs::path(*v) : fs::path(base_dir) / *v;
  }
  const YAML::Node at = root["base_scenario"];
  if (const std::string why = input_file_problem(path.string()); !why.empty()) {
    r.error("base_scenario", ErrorKind::io, "'" + path.lexically_normal().string() + "' " + why, at ? &at : nullptr);
    return;
  }
  try {
    suite->base_yaml = read_input_file(path.string());
  } catch (const ScenarioError& e) {
    r.error("base_scenario", ErrorKind::io, "'" + path.lexically_normal().string() + "' " + e.issues().front().reason,
            at ? &at : nullptr);
    return;
  }
  suite->base_source = path.lexically_normal().string();
}

template <class Spec>
void check_unique(SuiteReader& r, const std::vector<Spec>& specs, const std::string& list) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    if (!specs[i].name.empty() && !seen.insert(specs[i].name).second)
      r.error(list + "[" + std::to_string(i) + "].name", ErrorKind::infeasible, "'" + specs[i].name + "' is used twice");
  }
}

/// Loads every method on each family's first seed with a possible world; a
/// problem is reported against the suite, under the method's reference where
/// it lies there. A method's own refusal of a world (its set-up check) is
/// left to the run, where it counts against the method. A fixed family's
/// files are read for malformed content (anything but an impossible world).
void check_episodes(SuiteReader& r, const Suite& suite, const StrategyRegistry& registry) {
  // The same problem in the scenario of every method on every family is
  // reported once, with where else it occurs.
  struct Seen {
    std::size_t issue;  // index into r.issues()
    int more = 0;
  };
  std::map<std::string, Seen> seen;
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    const FamilySpec& f = suite.families[j];
    if (f.type == FamilyType::fixed) {
      for (std::size_t k = 0; k < f.scenario_texts.size(); ++k) {
        LoadOptions o;
        o.overrides = suite.sets;
        o.check_reference = false;
        try {
          (void)load_scenario_text(f.scenario_texts[k], f.scenario_files[k], registry, o);
        } catch (const ScenarioError& e) {
          for (const ScenarioIssue& issue : e.issues())
            if (issue.kind != ErrorKind::infeasible)
              r.error("families[" + std::to_string(j) + "].scenarios[" + std::to_string(k) + "]", issue.kind,
                      issue.message());
        }
      }
    }
    const FamilyWorld world = episode_world(suite, static_cast<int>(j), 0, registry);
    if (!world.valid) continue;  // reported as world_invalid when it runs
    for (std::size_t i = 0; i < suite.methods.size(); ++i) {
      const std::string label = "method '" + suite.methods[i].name + "' on family '" + f.name + "', seed 0";
      try {
        (void)episode_scenario(suite, static_cast<int>(i), world, 1, registry, episode_label(suite, static_cast<int>(j), 0, world),
                               false);
      } catch (const ScenarioError& e) {
        for (const ScenarioIssue& issue : e.issues()) {
          std::string key = issue.key;
          const std::string ref = "leader.reference";
          if (key.rfind(ref, 0) == 0) key = "methods[" + std::to_string(i) + "].reference" + key.substr(ref.size());
          const std::string id = key + '\n' + std::string(to_string(issue.kind)) + '\n' + issue.reason;
          if (const auto it = seen.find(id); it != seen.end()) {
            ++it->second.more;
            continue;
          }
          seen.emplace(id, Seen{r.issues().size()});
          r.error(key, issue.kind, issue.reason + " (in the scenario of " + label + ", from " + issue.file + ")");
        }
      }
    }
  }
  for (const auto& [id, s] : seen)
    if (s.more > 0)
      r.issues()[s.issue].reason += "; the same in " + std::to_string(s.more) + " more method/family scenario(s)";
}

}  // namespace

namespace {

Suite read_suite(const std::string& text, const std::string& file_name, const std::string& base_dir,
                 const StrategyRegistry& registry, const SuiteLoadOptions& options) {
  std::set<std::string> overridden;
  for (const Override& o : options.overrides) overridden.insert(o.path);
  SuiteReader r(file_name, overridden);
  YAML::Node root = parse_yaml(text, file_name);
  apply_overrides(root, options.overrides, file_name);
  if (!root.IsMap()) {
    r.error("", ErrorKind::wrong_type, "a suite file is a YAML map (name, methods, families, ...)", &root);
    throw ScenarioError(r.issues());
  }
  Suite suite;
  suite.file = file_name;
  suite.name = fs::path(file_name).stem().string();
  r.check_map(root, "", {"name", "description", "seed", "reproducible", "jobs", "plot_seeds", "path_every",
                         "base_scenario", "base", "set", "methods", "families", "safety_distance", "world_clearance",
                         "world_redraws", "world_cell", "episode_timeout", "plugins"});  // plugins: plugins.hpp
  if (const YAML::Node n = root["name"]) {
    if (const auto v = r.path_name(n, "name")) suite.name = *v;
  }
  if (const YAML::Node n = root["description"]) suite.description = r.text(n, "description").value_or("");
  if (const YAML::Node n = root["seed"])
    if (const auto v = r.seed(n, "seed")) suite.seed = *v;
  if (const YAML::Node n = root["reproducible"]) suite.reproducible = r.boolean(n, "reproducible").value_or(true);
  if (const YAML::Node n = root["jobs"])
    if (const auto v = r.integer(n, "jobs", Range::closed(0, 4096))) suite.jobs = static_cast<int>(*v);
  if (const YAML::Node n = root["plot_seeds"])
    if (const auto v = r.integer(n, "plot_seeds", Range::closed(0, 1e6))) suite.plot_seeds = static_cast<int>(*v);
  if (const YAML::Node n = root["path_every"])
    if (const auto v = r.number(n, "path_every", Range::positive())) suite.path_every = *v;
  if (const YAML::Node n = root["safety_distance"])
    if (const auto v = r.number(n, "safety_distance", Range::non_negative())) suite.safety_distance = *v;
  if (const YAML::Node n = root["world_clearance"])
    if (const auto v = r.number(n, "world_clearance", Range::non_negative())) suite.world_clearance = *v;
  if (const YAML::Node n = root["world_redraws"])
    if (const auto v = r.integer(n, "world_redraws", Range::closed(0, 1000))) suite.world_redraws = static_cast<int>(*v);
  if (const YAML::Node n = root["world_cell"])
    if (const auto v = r.number(n, "world_cell", Range::non_negative())) suite.world_cell = *v;
  if (const YAML::Node n = root["episode_timeout"])  // [s] wall clock; 0: none
    if (const auto v = r.number(n, "episode_timeout", Range::closed(0, 1e7))) suite.episode_timeout = *v;
  read_base(r, root, base_dir, &suite);
  if (const YAML::Node n = root["set"]) suite.sets = r.overrides(n, "set");
  suite.sets.insert(suite.sets.end(), options.scenario_overrides.begin(), options.scenario_overrides.end());
  suite.cli_overrides = options.overrides;
  suite.cli_scenario_overrides = options.scenario_overrides;
  suite.cli_seeds = options.seeds;
  for (const LoadedPlugin& plugin : loaded_plugins()) suite.cli_plugins.push_back(plugin.path);
  read_formation_radius(r, registry, &suite);
  const YAML::Node methods = root["methods"];
  if (methods && methods.IsSequence() && methods.size() > 1000) {
    r.error("methods", ErrorKind::out_of_range, "at most 1000 methods, got " + std::to_string(methods.size()), &methods);
  } else if (!methods || !methods.IsSequence() || methods.size() == 0) {
    r.error("methods", methods ? ErrorKind::wrong_type : ErrorKind::missing_key,
            "required: a non-empty list of methods [{name, reference: {type, ...}, set: [...]}]", methods ? &methods : &root);
  } else {
    for (std::size_t i = 0; i < methods.size(); ++i)
      read_method(r, methods[i], "methods[" + std::to_string(i) + "]", base_dir, registry, &suite);
  }
  const YAML::Node families = root["families"];
  if (families && families.IsSequence() && families.size() > 1000) {
    r.error("families", ErrorKind::out_of_range, "at most 1000 families, got " + std::to_string(families.size()), &families);
  } else if (!families || !families.IsSequence() || families.size() == 0) {
    r.error("families", families ? ErrorKind::wrong_type : ErrorKind::missing_key,
            "required: a non-empty list of families [{type, seeds, knobs...}]", families ? &families : &root);
  } else {
    for (std::size_t i = 0; i < families.size(); ++i)
      read_family(r, families[i], "families[" + std::to_string(i) + "]", base_dir, &suite);
  }
  if (options.seeds > 0) {
    if (options.seeds > kMaxSeedsPerFamily)
      r.error("families", ErrorKind::out_of_range,
              "--seeds " + std::to_string(options.seeds) + ": at most " + std::to_string(static_cast<long>(kMaxSeedsPerFamily)) +
                  " seeds per family are accepted");
    else
      for (FamilySpec& f : suite.families)
        if (f.type != FamilyType::fixed) f.seeds = options.seeds;  // a fixed family has one seed per file
  }
  // Every episode's figures are held until the suite is written: the suite's size is capped.
  double episodes = 0.0;
  for (const FamilySpec& f : suite.families) episodes += static_cast<double>(f.seeds);
  episodes *= static_cast<double>(suite.methods.size());
  if (episodes > kMaxEpisodes)
    r.error("families", ErrorKind::out_of_range,
            "the suite has " + std::to_string(static_cast<long long>(episodes)) + " episodes (methods x seeds of every family), more than the " +
                std::to_string(static_cast<long>(kMaxEpisodes)) + " accepted: fewer seeds (--seeds) or methods");
  check_unique(r, suite.methods, "methods");
  check_unique(r, suite.families, "families");
  // Episodes are only tried on a suite whose own keys are sound.
  if (r.issues().empty()) check_episodes(r, suite, registry);
  if (!r.issues().empty()) throw ScenarioError(r.issues());
  return suite;
}

}  // namespace

Suite load_suite_text(const std::string& text, const std::string& file_name, const std::string& base_dir,
                      const StrategyRegistry& registry, const SuiteLoadOptions& options) {
  try {
    return read_suite(text, file_name, base_dir, registry, options);
  } catch (const YAML::Exception& e) {
    // A subscript or conversion on a tree of an unforeseen shape: still a problem of the file.
    ScenarioIssue issue{file_name, "", ErrorKind::wrong_type, "unexpected YAML structure: " + e.msg, -1, -1};
    if (!e.mark.is_null()) {
      issue.line = e.mark.line + 1;
      issue.column = e.mark.column + 1;
    }
    throw ScenarioError({issue});
  }
}

Suite load_suite_file(const std::string& path, const StrategyRegistry& registry, const SuiteLoadOptions& options) {
  return load_suite_text(read_input_file(path), path, fs::path(path).parent_path().string(), registry, options);
}

}  // namespace lcform::experiments
