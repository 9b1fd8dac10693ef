// Writing a run's outputs all or nothing (see output_folder.hpp): the CSV
// files, the resolved scenario, the summary and the figures.
#include "csv_writers.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/run.hpp"

namespace lcform::experiments {

void draw_figures(const std::filesystem::path& run_dir) {
  run_figure_script("plot_run.py", "LCFORM_PLOT_SCRIPT", run_dir);
}

void write_run(const std::filesystem::path& dir, const RunResult& run, const WriteOptions& options) {
  write_folder_atomically(dir, [&](const std::filesystem::path& staging) {
    write_trajectory_csv(staging / "trajectory.csv", run);
    write_leader_csv(staging / "leader.csv", run);
    write_formation_csv(staging / "formation.csv", run);
    write_text_file(staging / "scenario.resolved.yaml", run.resolved_yaml);
    write_text_file(staging / "summary.json", summary_json(run));
    if (options.figures) draw_figures(staging);
  });
}

}  // namespace lcform::experiments
