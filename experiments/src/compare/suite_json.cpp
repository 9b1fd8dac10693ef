#include "suite_json.hpp"

#include <fstream>
#include <sstream>

#include "lcform/core/occupancy_map.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/compare_families.hpp"
#include "lcform/git_info.hpp"

#ifndef LCFORM_VERSION
#define LCFORM_VERSION "unknown"
#endif

namespace lcform::experiments::detail {

using nlohmann::json;

namespace {

json overrides_json(const std::vector<Override>& list) {
  json out = json::array();
  for (const Override& o : list) out.push_back({o.path, o.value, o.source});
  return out;
}

std::vector<Override> overrides_from(const json& j) {
  std::vector<Override> out;
  for (const json& o : j) out.emplace_back(o.at(0).get<std::string>(), o.at(1).get<std::string>(), o.at(2).get<std::string>());
  return out;
}

FamilyType family_type(const std::string& name) {
  for (const FamilyInfo& info : family_infos())
    if (name == to_string(info.type)) return info.type;
  throw std::runtime_error("no family type '" + name + "'");
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return in ? text.str() : "(unreadable: " + path + ")";
}

}  // namespace

json suite_to_json(const Suite& s) {
  json j;
  j["name"] = s.name;
  j["description"] = s.description;
  j["file"] = s.file;
  j["seed"] = s.seed;
  j["reproducible"] = s.reproducible;
  j["jobs"] = s.jobs;
  j["plot_seeds"] = s.plot_seeds;
  j["path_every"] = s.path_every;
  j["base_yaml"] = s.base_yaml;
  j["base_source"] = s.base_source;
  j["sets"] = overrides_json(s.sets);
  j["safety_distance"] = s.safety_distance;
  j["world_clearance"] = s.world_clearance;
  j["world_redraws"] = s.world_redraws;
  j["world_cell"] = s.world_cell;
  j["episode_timeout"] = s.episode_timeout;
  j["formation_radius"] = s.formation_radius;
  j["cli_overrides"] = overrides_json(s.cli_overrides);
  j["cli_scenario_overrides"] = overrides_json(s.cli_scenario_overrides);
  j["cli_seeds"] = s.cli_seeds;
  json methods = json::array();
  for (const MethodSpec& m : s.methods) {
    json options = json::array();
    for (const auto& [k, v] : m.reference_options) options.push_back({k, v});
    methods.push_back({{"name", m.name},
                       {"description", m.description},
                       {"reference_type", m.reference_type},
                       {"reference_options", options},
                       {"sets", overrides_json(m.sets)}});
  }
  j["methods"] = methods;
  json families = json::array();
  for (const FamilySpec& f : s.families) {
    json knobs = json::object();
    for (const auto& [k, v] : f.knobs) knobs[k] = v;
    families.push_back({{"name", f.name},
                        {"type", to_string(f.type)},
                        {"seeds", f.seeds},
                        {"knobs", knobs},
                        {"scenario_files", f.scenario_files},
                        {"scenario_texts", f.scenario_texts},
                        {"map_file", f.map_file}});
  }
  j["families"] = families;
  return j;
}

Suite suite_from_json(const json& j) {
  Suite s;
  s.name = j.at("name").get<std::string>();
  s.description = j.at("description").get<std::string>();
  s.file = j.at("file").get<std::string>();
  s.seed = j.at("seed").get<std::uint64_t>();
  s.reproducible = j.at("reproducible").get<bool>();
  s.jobs = j.at("jobs").get<int>();
  s.plot_seeds = j.at("plot_seeds").get<int>();
  s.path_every = j.at("path_every").get<double>();
  s.base_yaml = j.at("base_yaml").get<std::string>();
  s.base_source = j.at("base_source").get<std::string>();
  s.sets = overrides_from(j.at("sets"));
  s.safety_distance = j.at("safety_distance").get<double>();
  s.world_clearance = j.at("world_clearance").get<double>();
  s.world_redraws = j.at("world_redraws").get<int>();
  s.world_cell = j.at("world_cell").get<double>();
  s.episode_timeout = j.at("episode_timeout").get<double>();
  s.formation_radius = j.at("formation_radius").get<double>();
  s.cli_overrides = overrides_from(j.at("cli_overrides"));
  s.cli_scenario_overrides = overrides_from(j.at("cli_scenario_overrides"));
  s.cli_seeds = j.at("cli_seeds").get<int>();
  for (const json& m : j.at("methods")) {
    MethodSpec spec;
    spec.name = m.at("name").get<std::string>();
    spec.description = m.at("description").get<std::string>();
    spec.reference_type = m.at("reference_type").get<std::string>();
    for (const json& o : m.at("reference_options")) spec.reference_options.emplace_back(o.at(0).get<std::string>(), o.at(1).get<std::string>());
    spec.sets = overrides_from(m.at("sets"));
    s.methods.push_back(std::move(spec));
  }
  for (const json& f : j.at("families")) {
    FamilySpec spec;
    spec.name = f.at("name").get<std::string>();
    spec.type = family_type(f.at("type").get<std::string>());
    spec.seeds = f.at("seeds").get<int>();
    for (const auto& [k, v] : f.at("knobs").items()) spec.knobs[k] = v.get<double>();
    spec.scenario_files = f.at("scenario_files").get<std::vector<std::string>>();
    spec.scenario_texts = f.at("scenario_texts").get<std::vector<std::string>>();
    spec.map_file = f.at("map_file").get<std::string>();
    if (spec.seeds < 0) throw std::runtime_error("a family with a negative seed count");
    s.families.push_back(std::move(spec));
  }
  if (s.methods.empty() || s.families.empty()) throw std::runtime_error("a suite without methods or families");
  return s;
}

std::string input_files_digest(const Suite& suite) {
  std::string all;
  for (const FamilySpec& f : suite.families) {
    if (f.map_file.empty()) continue;
    // The map file and its image, as bytes (the episodes read them at run time).
    std::string image;
    try {
      image = file_bytes(load_map_file(f.map_file).image_path);
    } catch (const std::exception& e) {
      image = std::string("(unreadable: ") + e.what() + ")";
    }
    all += f.name + " " + fnv1a_hex(file_bytes(f.map_file)) + " " + fnv1a_hex(image) + "\n";
  }
  return fnv1a_hex(all);
}

std::string suite_hash(const nlohmann::json& suite, const std::string& files_digest) {
  return fnv1a_hex(suite.dump() + "\n" + files_digest);
}

std::string suite_hash(const Suite& suite) { return suite_hash(suite_to_json(suite), input_files_digest(suite)); }

std::string lcform_build_version() { return std::string(LCFORM_VERSION) + " (" + LCFORM_GIT_COMMIT + ")"; }

}  // namespace lcform::experiments::detail
