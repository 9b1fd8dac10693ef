// The subcommands of the `lcform` program. Each returns the process exit
// code: 0 success, 1 a run or write failed, 2 bad input (a scenario error,
// with file, key and reason printed on stderr).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace lcform::experiments {

struct RunArgs {
  std::string scenario;
  std::string out;                  // empty: out/<scenario name>
  std::vector<std::string> sets;    // --set key.path=value
  std::string params;               // --params FILE: key: value overrides applied before --set
  std::optional<std::uint64_t> seed;
  bool figures = true;
  bool quiet = false;
  std::string format = "png";       // --format png|pdf|svg
  bool animate = false;             // --animate: also animation.mp4 (or .gif with --gif)
  bool gif = false;
};

int run_command(const RunArgs& args, std::ostream& out, std::ostream& err);
int validate_command(const std::string& file, const std::vector<std::string>& sets, std::ostream& out, std::ostream& err,
                     const std::string& params = "");
int plot_command(const std::string& run_dir, std::ostream& out, std::ostream& err, const std::string& format = "png");
int list_command(std::ostream& out);

}  // namespace lcform::experiments
