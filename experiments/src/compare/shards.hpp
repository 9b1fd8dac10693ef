// A shard's output folder (`lcform compare SUITE --shard K/N`): its rows of
// results.csv and formation_errors.csv (in episode order), its files of
// paths/, and shard.json, the small machine-readable file that `lcform
// merge` reads: lcform's version, the suite's hash and the resolved suite
// itself, and the slice (plan.hpp). Private to src/compare.
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "lcform/experiments/compare.hpp"
#include "plan.hpp"

namespace lcform::experiments::detail {

inline constexpr const char* kShardFile = "shard.json";

struct ShardInfo {
  std::filesystem::path dir;
  std::string version;
  std::string suite_hash;
  std::string suite_name;
  ShardSpec shard;
  std::size_t episodes = 0;
  nlohmann::json suite;       // suite_to_json
  std::string files_digest;   // input_files_digest
  /// The file hashes of the plugins the shard's process had loaded, in load
  /// order (their paths may differ from host to host; their bytes may not).
  std::vector<std::string> plugin_hashes;
  std::vector<std::string> plugin_paths;  // the same plugins' paths on the shard's host
};

/// Writes results.csv, formation_errors.csv, paths/ and shard.json into `folder`.
void write_shard_files(const std::filesystem::path& folder, const Suite& suite, const SuitePlan& plan,
                       const ShardSpec& shard, const SuiteResults& results);

/// Reads DIR/shard.json; throws std::runtime_error saying why it is not a shard.
ShardInfo read_shard_info(const std::filesystem::path& dir);

/// The default output folder of a shard: out/<suite>-shard-K-of-N.
std::string default_shard_folder(const Suite& suite, const ShardSpec& shard);

/// Shards that do not make one suite (merge_shards), with every problem.
class MergeRefused : public std::runtime_error {
 public:
  explicit MergeRefused(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

struct MergedShards {
  std::unique_ptr<Suite> suite;
  SuiteResults results;
};

/// `lcform merge`'s reading (merge_command.cpp): the shards' folders
/// checked (each a shard of one suite and lcform version, every shard once,
/// rows that read back) and joined into the results of a one-process run.
/// `out` (unless empty) is checked too: not a shard, a folder lcform may
/// write. Throws MergeRefused naming every problem.
MergedShards merge_shards(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace lcform::experiments::detail
