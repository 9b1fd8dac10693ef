// `lcform merge DIR... --out DIR [--no-plots] [--format F]`: joins the
// folders of `lcform compare SUITE --shard K/N` (K = 1 .. N) into the
// outputs of a one-process run of the suite: results.csv, formation_errors.csv,
// stats.csv, report.md, tables.tex, benchmark.log, paths/ and the plots,
// rebuilt from the shards' rows (rows.hpp: they read back exactly).
// Refused (exit 2, each named, nothing written): a folder that is no shard,
// a shard of another suite (its hash) or of another lcform version, a
// duplicated shard, a missing one, and rows that are not the shard's or do
// not read back as written. 1: the outputs could not be written.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "../cli_hooks.hpp"
#include "assemble.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "rows.hpp"
#include "shards.hpp"
#include "suite_json.hpp"

namespace lcform::experiments {

namespace {

namespace fs = std::filesystem;
using detail::ShardInfo;

struct MergeArgs {
  std::vector<std::string> shards;
  std::string out;
  bool figures = true;
  std::string format = "png";
  bool quiet = false;
};

/// Every problem with the set of shards (empty: they make one suite).
std::vector<std::string> check_shards(const std::vector<ShardInfo>& shards) {
  std::vector<std::string> problems;
  const ShardInfo& first = shards.front();
  const std::string version = detail::lcform_build_version();
  std::map<int, std::string> seen;  // shard number -> its folder
  for (const ShardInfo& s : shards) {
    const std::string name = "'" + s.dir.string() + "' (shard " + s.shard.text() + ")";
    if (s.version != version)
      problems.push_back(name + " was written by lcform " + s.version + ", and this is lcform " + version +
                         ": merge with the lcform that ran the shards");
    if (s.suite_hash != first.suite_hash)
      problems.push_back(name + " is of another suite (" + s.suite_name + ", hash " + s.suite_hash + ") than '" +
                         first.dir.string() + "' (" + first.suite_name + ", hash " + first.suite_hash + ")");
    else if (s.shard.count != first.shard.count)
      problems.push_back(name + " is one of " + std::to_string(s.shard.count) + " shards, '" + first.dir.string() +
                         "' one of " + std::to_string(first.shard.count));
    if (s.plugin_hashes != first.plugin_hashes)
      problems.push_back(name + " ran with other plugins than '" + first.dir.string() +
                         "' (their files' hashes differ): run every shard with the same plugin builds");
    if (const auto it = seen.find(s.shard.index); it != seen.end())
      problems.push_back(name + " is a duplicate: '" + it->second + "' is shard " + s.shard.text() + " too");
    else
      seen.emplace(s.shard.index, s.dir.string());
  }
  if (problems.empty()) {
    for (int k = 1; k <= first.shard.count; ++k)
      if (seen.count(k) == 0)
        problems.push_back("shard " + std::to_string(k) + "/" + std::to_string(first.shard.count) +
                           " of suite " + first.suite_name + " is missing (lcform compare SUITE --shard " +
                           std::to_string(k) + "/" + std::to_string(first.shard.count) + " writes it)");
  }
  return problems;
}

/// One shard's rows and paths/ into the builder; throws std::runtime_error naming the file.
void read_shard(const ShardInfo& shard, detail::ResultsBuilder& builder) {
  const detail::SuitePlan& plan = builder.plan();
  const std::size_t before = builder.count();
  {
    const fs::path file = shard.dir / "results.csv";
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read '" + file.string() + "'");
    detail::CsvReader reader(in);
    std::vector<std::string> fields;
    if (!reader.next(&fields) || reader.raw() != detail::results_header())
      throw std::runtime_error("'" + file.string() + "' does not start with results.csv's header");
    while (reader.next(&fields)) {
      const std::string where = "'" + file.string() + "' line " + std::to_string(reader.line());
      const std::size_t episode = builder.add_row(reader.raw(), fields, where);
      if (!shard.shard.holds(plan.group_of(episode)))
        throw std::runtime_error(where + ": episode " + detail::episode_name(builder.suite(), plan, episode) +
                                 " is not in shard " + shard.shard.text());
    }
  }
  if (builder.count() - before != shard.episodes)
    throw std::runtime_error("'" + (shard.dir / "results.csv").string() + "' has " +
                             std::to_string(builder.count() - before) + " rows, and shard.json says " +
                             std::to_string(shard.episodes));
  {
    const fs::path file = shard.dir / "formation_errors.csv";
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read '" + file.string() + "'");
    detail::CsvReader reader(in);
    std::vector<std::string> fields;
    if (!reader.next(&fields) || reader.raw() != detail::formation_errors_header())
      throw std::runtime_error("'" + file.string() + "' does not start with formation_errors.csv's header");
    while (reader.next(&fields))
      builder.add_formation_row(reader.raw(), fields, "'" + file.string() + "' line " + std::to_string(reader.line()));
  }
  std::error_code ec;
  for (fs::directory_iterator it(shard.dir / "paths", ec), end; !ec && it != end; it.increment(ec)) {
    if (!fs::is_regular_file(it->symlink_status())) continue;
    std::ifstream in(it->path(), std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    builder.add_path_file(it->path().filename().string(), text.str());
  }
}

int merge_command(const MergeArgs& args) {
  detail::MergedShards merged;
  try {
    merged = detail::merge_shards(args.shards, args.out);
  } catch (const detail::MergeRefused& e) {
    for (const std::string& p : e.problems()) std::cerr << "error: " << p << "\n";
    std::cerr << "nothing was written\n";
    return 2;
  }
  const Suite& suite = *merged.suite;
  const SuiteResults& results = merged.results;
  try {
    write_compare(args.out, suite, results, CompareWriteOptions{args.figures, args.format});
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\nnothing was written to " << args.out << "\n";
    return dynamic_cast<const OutputRefused*>(&e) != nullptr ? 2 : 1;
  }
  if (!args.quiet) {
    std::size_t reached = 0;
    for (const EpisodeResult& e : results.episodes) reached += e.reached() ? 1 : 0;
    std::cout << "suite " << suite.name << ": " << args.shards.size() << " shard(s), " << results.episodes.size()
              << " episodes (" << reached << " reached the target)\n  wrote " << args.out
              << "/ (results.csv, formation_errors.csv, stats.csv, report.md, tables.tex, benchmark.log, paths/"
              << (args.figures ? ", plots" : "") << ")\n";
  }
  return 0;
}

}  // namespace

namespace detail {

namespace {

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += (out.empty() ? "" : "\n") + l;
  return out;
}

}  // namespace

MergeRefused::MergeRefused(std::vector<std::string> problems)
    : std::runtime_error(joined(problems)), problems_(std::move(problems)) {}

MergedShards merge_shards(const std::vector<std::string>& dirs, const std::string& out_dir) {
  std::vector<ShardInfo> shards;
  std::vector<std::string> problems;
  for (const std::string& dir : dirs) {
    try {
      shards.push_back(read_shard_info(dir));
    } catch (const std::exception& e) {
      problems.push_back("'" + dir + "' " + e.what());
    }
  }
  if (dirs.empty()) problems.push_back("no shard folder given");
  if (problems.empty()) problems = check_shards(shards);
  if (!out_dir.empty()) {
    const fs::path out = fs::absolute(out_dir).lexically_normal();
    for (const ShardInfo& s : shards) {
      std::error_code ec;
      if (fs::equivalent(s.dir, out, ec))
        problems.push_back("--out '" + out_dir + "' is the shard '" + s.dir.string() + "': merge into another folder");
    }
    try {
      check_output_destination(out_dir);  // output_folder.hpp: only a folder lcform wrote is replaced
    } catch (const OutputRefused& e) {
      problems.push_back(e.what());
    }
  }
  MergedShards merged;
  merged.suite = std::make_unique<Suite>();
  Suite& suite = *merged.suite;
  if (problems.empty()) {
    try {
      const ShardInfo& first = shards.front();
      if (suite_hash(first.suite, first.files_digest) != first.suite_hash)
        throw std::runtime_error("its suite does not give its hash");
      suite = suite_from_json(first.suite);
      if (suite_to_json(suite) != first.suite) throw std::runtime_error("its suite does not read back");
      suite.cli_plugins = first.plugin_paths;  // for the rerun commands of the merged report
    } catch (const std::exception& e) {
      problems.push_back("'" + shards.front().dir.string() + "/shard.json' was edited or is damaged (" + e.what() + ")");
    }
  }
  if (!problems.empty()) throw MergeRefused(std::move(problems));
  const SuitePlan plan(suite);
  ResultsBuilder builder(suite, plan, slice_episodes(plan, ShardSpec{}));
  try {
    for (const ShardInfo& s : shards) read_shard(s, builder);
    merged.results = builder.finish();
  } catch (const std::exception& e) {
    throw MergeRefused({e.what()});
  }
  return merged;
}

}  // namespace detail

void add_merge_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Join the shards of lcform compare SUITE --shard K/N into the outputs of one run of the suite");
  cmd->add_option("shards", args->shards, "Every shard's output folder (K = 1 .. N, in any order)")->required();
  cmd->add_option("--out,-o", args->out, "Output folder of the merged suite; replaced whole, or left as it was")->required();
  cmd->add_flag("--no-plots", [args](std::int64_t) { args->figures = false; }, "Do not draw the plots");
  cmd->add_option("--format", args->format, "Figure format: png, pdf or svg")->check(CLI::IsMember({"png", "pdf", "svg"}));
  cmd->add_flag("--quiet,-q", args->quiet, "Print nothing on success");
  cmd->callback([args, exit_code] { *exit_code = merge_command(*args); });
}

}  // namespace lcform::experiments
