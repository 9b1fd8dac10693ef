// A shard's output folder (shards.hpp).
#include "shards.hpp"

#include <fstream>
#include <sstream>

#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/plugins.hpp"
#include "suite_json.hpp"

namespace lcform::experiments::detail {

namespace fs = std::filesystem;
using nlohmann::json;

void write_shard_files(const fs::path& folder, const Suite& suite, const SuitePlan& plan, const ShardSpec& shard,
                       const SuiteResults& results) {
  {
    std::ofstream out(folder / "results.csv", std::ios::binary);
    write_results_csv(out, suite, results);
    out.close();
    if (!out) throw std::runtime_error("cannot write " + (folder / "results.csv").string());
  }
  {
    std::ofstream out(folder / "formation_errors.csv", std::ios::binary);
    write_formation_errors_csv(out, suite, results);
    out.close();
    if (!out) throw std::runtime_error("cannot write " + (folder / "formation_errors.csv").string());
  }
  fs::create_directories(folder / "paths");
  for (const auto& [name, text] : results.path_files) write_text_file(folder / "paths" / name, text);
  std::size_t groups = 0;
  for (std::size_t g = 0; g < plan.groups(); ++g) groups += shard.holds(g) ? 1 : 0;
  const json j = {
      {"lcform", "compare shard"},
      {"version", lcform_build_version()},
      {"suite_name", suite.name},
      {"suite_hash", suite_hash(suite)},
      {"input_files_digest", input_files_digest(suite)},
      {"plugins", plugins_json()},
      {"shard", shard.index},
      {"shards", shard.count},
      {"slice", "the family seeds g (numbered from 0, family by family in the suite's order) with g mod " +
                    std::to_string(shard.count) + " = " + std::to_string(shard.index - 1) + ", every method on each"},
      {"family_seeds", groups},
      {"episodes", results.episodes.size()},
      {"merge", "lcform merge <every shard's folder> --out DIR"},
      {"suite", suite_to_json(suite)},
  };
  write_text_file(folder / kShardFile, j.dump(1) + "\n");
}

ShardInfo read_shard_info(const fs::path& dir) {
  const fs::path file = dir / kShardFile;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error("is not a folder");
  if (!fs::is_regular_file(fs::symlink_status(file, ec)))
    throw std::runtime_error("is not the folder of a shard (no shard.json: lcform compare SUITE --shard K/N writes one)");
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const json j = json::parse(text.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("lcform", std::string()) != "compare shard")
    throw std::runtime_error("has a shard.json that is not lcform's");
  ShardInfo info;
  info.dir = dir;
  try {
    info.version = j.at("version").get<std::string>();
    info.suite_hash = j.at("suite_hash").get<std::string>();
    info.suite_name = j.at("suite_name").get<std::string>();
    info.shard.index = j.at("shard").get<int>();
    info.shard.count = j.at("shards").get<int>();
    info.episodes = j.at("episodes").get<std::size_t>();
    info.suite = j.at("suite");
    info.files_digest = j.at("input_files_digest").get<std::string>();
    if (const auto p = j.find("plugins"); p != j.end())
      for (const json& plugin : *p) {
        info.plugin_hashes.push_back(plugin.at("file_hash").get<std::string>());
        info.plugin_paths.push_back(plugin.at("path").get<std::string>());
      }
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("has a shard.json that is not lcform's (") + e.what() + ")");
  }
  if (info.shard.count < 1 || info.shard.index < 1 || info.shard.index > info.shard.count)
    throw std::runtime_error("has a shard.json with no valid shard number");
  return info;
}

std::string default_shard_folder(const Suite& suite, const ShardSpec& shard) {
  return "out/" + suite.name + "-shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count);
}

}  // namespace lcform::experiments::detail
