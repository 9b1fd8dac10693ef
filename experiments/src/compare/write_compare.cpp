// Writing a suite's outputs all or nothing, as write_run does for one run:
// everything goes into a staging folder beside the destination and only a
// complete set (plots included) is moved into place.

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "format.hpp"
#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/output_folder.hpp"

namespace lcform::experiments {

namespace fs = std::filesystem;

namespace {

/// paths/<family>_<seed index>_<method>.csv (t, robot, x, y of every robot)
/// and paths/<family>_<seed index>.world.json for the seeds that kept a path.
void write_paths(const fs::path& dir, const Suite& suite, const SuiteResults& results) {
  fs::create_directories(dir);
  for (std::size_t j = 0; j < suite.families.size(); ++j) {
    const int kept = std::min(suite.plot_seeds, suite.families[j].seeds);
    for (int k = 0; k < kept; ++k)
      write_text_file(dir / (suite.families[j].name + "_" + std::to_string(k) + ".world.json"),
                 world_json(results.worlds[j][static_cast<std::size_t>(k)]));
  }
  for (const EpisodeResult& e : results.episodes) {
    if (e.path.empty()) continue;
    std::ostringstream csv;
    csv << "t,robot,x,y\n";
    for (const PathSample& p : e.path)
      csv << detail::num(p.t) << ',' << p.robot << ',' << detail::num(p.x) << ',' << detail::num(p.y) << '\n';
    write_text_file(dir / (suite.families[static_cast<std::size_t>(e.family)].name + "_" + std::to_string(e.seed_index) +
                      "_" + suite.methods[static_cast<std::size_t>(e.method)].name + ".csv"),
               csv.str());
  }
}

}  // namespace

void draw_compare_figures(const fs::path& dir, const std::string& format) {
  run_figure_script("plot_compare.py", "LCFORM_COMPARE_PLOT_SCRIPT", dir, {"--format", format});
}

void write_compare(const fs::path& dir, const Suite& suite, const SuiteResults& results,
                   const CompareWriteOptions& options) {
  write_folder_atomically(dir, [&](const fs::path& staging) {
    write_text_file(staging / "results.csv", results_csv(suite, results));
    write_text_file(staging / "formation_errors.csv", formation_errors_csv(suite, results));
    write_text_file(staging / "stats.csv", stats_csv(suite, results));
    write_text_file(staging / "report.md", report_markdown(suite, results));
    write_text_file(staging / "tables.tex", tables_tex(suite, results));
    write_text_file(staging / "benchmark.log", benchmark_log(suite, results));
    write_paths(staging / "paths", suite, results);
    if (options.figures) draw_compare_figures(staging, options.format);
  });
}

}  // namespace lcform::experiments
