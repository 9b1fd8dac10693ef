// The subcommands of the `lcform` program. Each returns the process exit
// code: 0 success, 1 a run or write failed, 2 bad input (a scenario error,
// with file, key and reason printed on stderr, or an output folder lcform
// may not write), 3 a run that ended otherwise than reached or completed.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "lcform/core/scenario_io.hpp"

namespace lcform::experiments {

struct RunArgs {
  std::string scenario;
  std::string out;                  // empty: out/<scenario name>
  std::vector<std::string> sets;    // --set key.path=value
  std::string params;               // --params FILE: key: value overrides applied before --set
  std::optional<std::uint64_t> seed;
  double max_output_bytes = 4e9;    // --max-output: cap on the run's estimated memory and CSV output
  bool figures = true;
  bool quiet = false;
  std::string format = "png";       // --format png|pdf|svg
  bool animate = false;             // --animate: also animation.mp4 (or .gif with --gif)
  bool gif = false;
};

/// Prints each issue as "error: FILE:LINE:COLUMN: key 'K': kind: reason".
/// After an unknown strategy name it says which plugins are loaded and how
/// to load one, since the name may be a plugin's. The one printer of a
/// refused file for every subcommand.
void print_issues(const ScenarioError& e, std::ostream& err);

/// "4G", "500M", "64k", "1e10", "123": a size in bytes (k, M, G, T: powers
/// of 1000; KiB, MiB, GiB, TiB: powers of 1024); nullopt if malformed.
std::optional<double> parse_size(const std::string& text);

/// --seed (0 .. 2^64-1, decimal digits only) and --max-output as given on
/// the command line (nullopt: not given) into `args`; prints why and returns
/// false when either is malformed.
bool parse_run_options(const std::optional<std::string>& seed, const std::optional<std::string>& max_output,
                       RunArgs* args, std::ostream& err);

/// The loader's options of a command: the overrides of --params FILE first,
/// then every --set (a --set wins over the file), the seed, the output cap.
/// Throws ScenarioError for a malformed --set or a bad --params file.
LoadOptions scenario_load_options(const std::vector<std::string>& sets, std::optional<std::uint64_t> seed,
                                  const std::string& params, std::vector<ScenarioIssue>* warnings,
                                  double max_output_bytes = 4e9);

/// What `lcform validate` found valid: the kind of file ("scenario", "suite"
/// or "tuning"), its name and the line it prints.
struct ValidatedFile {
  std::string kind;
  std::string name;
  std::string text;
};

/// `lcform validate` without the printing: reads `file` as the kind its keys
/// say and checks it whole. Throws ScenarioError with every problem.
ValidatedFile validate_file(const std::string& file, const std::vector<std::string>& sets, const std::string& params,
                            std::vector<ScenarioIssue>* warnings);

int run_command(const RunArgs& args, std::ostream& out, std::ostream& err);
int validate_command(const std::string& file, const std::vector<std::string>& sets, std::ostream& out, std::ostream& err,
                     const std::string& params = "");
int plot_command(const std::string& run_dir, std::ostream& out, std::ostream& err, const std::string& format = "png");
int list_command(std::ostream& out);

}  // namespace lcform::experiments
