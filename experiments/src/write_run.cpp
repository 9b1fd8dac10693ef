// Writing a run's outputs all or nothing (see output_folder.hpp): the CSV
// files, the resolved scenario, the summary and the figures.
#include <stb_image_write.h>
#include <unistd.h>

#include <set>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "csv_writers.hpp"
#include "lcform/core/occupancy_map.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/run.hpp"

namespace lcform::experiments {

namespace {

// map.png: the cells the run used (free, occupied, unknown), for the figures
// to draw under the paths; summary.json's world.map says where it lies.
void write_map_png(const std::filesystem::path& path, const OccupancyMap& map) {
  const std::vector<std::uint8_t> pixels = map_image(map);
  if (!stbi_write_png(path.c_str(), map.width, map.height, 1, pixels.data(), map.width))
    throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

namespace fs = std::filesystem;

void draw_figures(const std::filesystem::path& run_dir, const std::string& format) {
  run_figure_script("plot_run.py", "LCFORM_PLOT_SCRIPT", run_dir, {"--format", format});
}

void draw_animation(const std::filesystem::path& run_dir, const std::filesystem::path& file, bool gif, int fps) {
  std::vector<std::string> args = {"--out", file.string(), "--fps", std::to_string(fps)};
  if (gif) args.emplace_back("--gif");
  run_figure_script("animate.py", "LCFORM_ANIMATE_SCRIPT", run_dir, args);
}

std::filesystem::path animate_run(const std::filesystem::path& run_dir, const std::filesystem::path& file, bool gif,
                                  int fps) {
  const std::filesystem::path target = file.empty() ? run_dir / (gif ? "animation.gif" : "animation.mp4") : file;
  write_file_atomically(target, [&](const std::filesystem::path& staging) { draw_animation(run_dir, staging, gif, fps); });
  return target;
}

void redraw_figures(const fs::path& run_dir, const std::string& format) {
  // The figures are drawn into a staging folder that holds links to the
  // run's data files, and only moved into the run's folder when all are drawn.
  const fs::path dir = fs::absolute(run_dir).lexically_normal();
  const fs::path staging = make_staging_folder(dir);
  std::error_code ec;
  try {
    std::set<std::string> linked = {kStagingMarkerName};
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      // Only the data: drawing a figure over a link would write through it into the run.
      const std::string ext = e.path().extension().string();
      const std::string name = e.path().filename().string();
      const bool data = ext == ".csv" || ext == ".json" || ext == ".yaml" || name == "map.png";  // map.png: drawn under the paths
      if (!e.is_regular_file() || e.is_symlink() || !data) continue;
      if (name == kManifestName) continue;
      fs::create_hard_link(e.path(), staging / name, ec);
      if (ec) fs::copy_file(e.path(), staging / name);
      linked.insert(name);
    }
    draw_figures(staging, format);
    std::vector<std::string> drawn;
    for (const fs::directory_entry& e : fs::directory_iterator(staging)) {
      const std::string name = e.path().filename().string();
      if (linked.count(name) || !e.is_regular_file()) continue;
      fs::rename(e.path(), dir / name);
      drawn.push_back(name);
    }
    add_to_manifest(dir, drawn);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  fs::remove_all(staging, ec);
}

void write_run(const fs::path& dir, const RunResult& run, const WriteOptions& options) {
  write_folder_atomically(dir, [&](const fs::path& staging) {
    write_trajectory_csv(staging / "trajectory.csv", run);
    write_leader_csv(staging / "leader.csv", run);
    write_formation_csv(staging / "formation.csv", run);
    if (!run.simulator->moving_obstacles().empty()) write_obstacles_csv(staging / "obstacles.csv", run);
    write_text_file(staging / "scenario.resolved.yaml", run.resolved_yaml);
    write_text_file(staging / "summary.json", summary_json(run));
    if (const auto& map = run.simulator->scenario().world.map) write_map_png(staging / "map.png", *map);
    if (options.figures) draw_figures(staging, options.format);
    if (options.animate) draw_animation(staging, staging / (options.gif ? "animation.gif" : "animation.mp4"), options.gif);
  });
}

}  // namespace lcform::experiments
