// `lcform animate RUN_DIR [--gif] [--fps N] [--out FILE]`: a video of a run
// folder (every robot's footprint and heading, the reference, the obstacles,
// the r_v circles in use, trails, the time), written all or nothing.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli_hooks.hpp"
#include "lcform/experiments/output_folder.hpp"
#include "lcform/experiments/run.hpp"

namespace lcform::experiments {

namespace {

struct AnimateArgs {
  std::string run_dir;
  std::string out;  // empty: RUN_DIR/animation.mp4 (or .gif)
  bool gif = false;
  int fps = 20;
  bool quiet = false;
};

int animate_command(const AnimateArgs& args) {
  // Into the run's folder only if lcform wrote it (output_folder.hpp).
  if (args.out.empty()) {
    if (const std::string why = output_folder_problem(args.run_dir); !why.empty()) {
      std::cerr << "error: " << args.run_dir << ": " << why << "; give the video a file of its own with --out\n";
      return 2;
    }
  }
  try {
    const auto file = animate_run(args.run_dir, args.out, args.gif, args.fps);
    if (!args.quiet) std::cout << "wrote " << file.string() << "\n";
  } catch (const OutputRefused& e) {
    std::cerr << "error: " << e.what() << "\nnothing was written\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\nnothing was written\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_animate_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<AnimateArgs>();
  CLI::App* cmd = app.add_subcommand("animate", "Render a run folder as a video (MP4 through ffmpeg, or GIF)");
  cmd->add_option("dir", args->run_dir, "A run's output folder (lcform run --out DIR)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out,-o", args->out, "Video file (default: DIR/animation.mp4, or .gif); replaced whole, or left as it was");
  cmd->add_flag("--gif", args->gif, "A GIF instead of an MP4");
  cmd->add_option("--fps", args->fps, "Frames per second of the video (simulated time runs at real speed)")
      ->check(CLI::Range(1, 120));
  cmd->add_flag("--quiet,-q", args->quiet, "Print nothing on success");
  cmd->callback([args, exit_code] { *exit_code = animate_command(*args); });
}

}  // namespace lcform::experiments
