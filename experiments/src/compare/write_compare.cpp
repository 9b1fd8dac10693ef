// Writing a suite's outputs all or nothing, as write_run does for one run:
// everything goes into a staging folder beside the destination and only a
// complete set (plots included) is moved into place. The long files are
// written as they are formatted (a suite of 10^5 episodes is never held as text).

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "format.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/output_folder.hpp"

namespace lcform::experiments {

namespace fs = std::filesystem;

namespace {

void write_stream_file(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path, std::ios::binary);
  write(out);
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

void draw_compare_figures(const fs::path& dir, const std::string& format) {
  run_figure_script("plot_compare.py", "LCFORM_COMPARE_PLOT_SCRIPT", dir, {"--format", format});
}

void write_compare_files(const fs::path& folder, const Suite& suite, const SuiteResults& results) {
  write_stream_file(folder / "results.csv", [&](std::ostream& out) { write_results_csv(out, suite, results); });
  write_stream_file(folder / "formation_errors.csv",
                    [&](std::ostream& out) { write_formation_errors_csv(out, suite, results); });
  write_text_file(folder / "stats.csv", stats_csv(suite, results));
  write_stream_file(folder / "report.md", [&](std::ostream& out) { write_report_markdown(out, suite, results); });
  write_text_file(folder / "tables.tex", tables_tex(suite, results));
  write_stream_file(folder / "benchmark.log", [&](std::ostream& out) { write_benchmark_log(out, suite, results); });
  // paths/<family>_<seed>.world.json and <family>_<seed>_<method>.csv of the first plot_seeds seeds.
  fs::create_directories(folder / "paths");
  for (const auto& [name, text] : results.path_files) write_text_file(folder / "paths" / name, text);
}

void write_compare(const fs::path& dir, const Suite& suite, const SuiteResults& results,
                   const CompareWriteOptions& options) {
  write_folder_atomically(dir, [&](const fs::path& staging) {
    write_compare_files(staging, suite, results);
    if (options.figures) draw_compare_figures(staging, options.format);
  });
}

}  // namespace lcform::experiments
