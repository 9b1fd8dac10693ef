// Every figure command in each format (run, plot, compare, tune with
// --format png|pdf|svg: the files are there and are what their extension
// says), the run's paths figure drawn from the generator's own avoidance
// circles, and the animation of the paper's run (lcform run --animate and
// lcform animate, MP4 and GIF, its frame count from ffprobe), written all or
// nothing, and the README's string-stability figure from two chain runs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace std::string_literals;
namespace fs = std::filesystem;

namespace {

const fs::path kExe = fs::path(LCFORM_BINARY_DIR) / "lcform";
const std::string kSource = LCFORM_SOURCE_DIR;

bool have_tools() {
  return fs::exists(kExe) && std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

int run(const std::string& args, const fs::path& log) {
  const std::string cmd = kExe.string() + " " + args + " > " + log.string() + " 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The file is a figure of `format`, by its first bytes.
void expect_format(const fs::path& file, const std::string& format) {
  ASSERT_TRUE(fs::exists(file)) << file;
  const std::string head = read_text(file).substr(0, 400);
  if (format == "png") {
    EXPECT_EQ(head.substr(0, 4), "\x89PNG"s) << file;
  } else if (format == "pdf") {
    EXPECT_EQ(head.substr(0, 5), "%PDF-") << file;
  } else {
    EXPECT_NE(head.find("<svg"), std::string::npos) << file;
  }
}

}  // namespace

/// lcform run, plot, compare and tune, each drawing in `format`.
void every_command_in(const std::string& format) {
  {
    const fs::path r = fresh("figures-run-" + format);
    // Short runs keep the test fast: every figure is drawn all the same.
    ASSERT_EQ(run("run " + kSource + "/experiments/scenarios/paper.yaml --set simulation.duration=3 -q --format " +
                      format + " --out " + r.string(),
                  r.string() + ".log"),
              3)  // written, but a 3 s run does not reach the target
        << read_text(r.string() + ".log");
    for (const char* f : {"paths", "tracking_errors", "distances", "bearing", "speeds"})
      expect_format(r / (f + ("." + format)), format);
    // lcform plot redraws them in another format.
    const std::string other = format == "png" ? "svg" : "png";
    ASSERT_EQ(run("plot " + r.string() + " --format " + other, r.string() + ".plot.log"), 0);
    expect_format(r / ("paths." + other), other);

    const fs::path c = fresh("figures-compare-" + format);
    ASSERT_EQ(run("compare " + kSource +
                      "/experiments/suites/smoke.yaml --seeds 1 --scenario-set simulation.duration=6 -q --format " +
                      format + " --out " + c.string(),
                  c.string() + ".log"),
              0)
        << read_text(c.string() + ".log");
    for (const char* f : {"success_rates", "box_path_length", "box_formation_error", "box_danger_time", "paths_u_trap"})
      expect_format(c / (f + ("." + format)), format);

    const fs::path t = fresh("figures-tune-" + format);
    ASSERT_EQ(run("tune " + kSource + "/experiments/tuning/paper_gains.yaml --set backend.max_iterations=1 -q --format " +
                      format + " --out " + t.string(),
                  t.string() + ".log"),
              0)
        << read_text(t.string() + ".log");
    expect_format(t / ("cost." + format), format);
  }
}

// One test per format, so that ctest can run them side by side.
TEST(FigureFormats, EveryFigureCommandInPng) {
  if (!have_tools()) GTEST_SKIP() << "needs the lcform program and Debian's python3-matplotlib";
  every_command_in("png");
}

TEST(FigureFormats, EveryFigureCommandInPdf) {
  if (!have_tools()) GTEST_SKIP() << "needs the lcform program and Debian's python3-matplotlib";
  every_command_in("pdf");
}

TEST(FigureFormats, EveryFigureCommandInSvg) {
  if (!have_tools()) GTEST_SKIP() << "needs the lcform program and Debian's python3-matplotlib";
  every_command_in("svg");
}

TEST(FigureFormats, PathsFigureDrawsEveryCoveringDiscsCircle) {
  if (!have_tools()) GTEST_SKIP() << "needs the lcform program and Debian's python3-matplotlib";
  // A wall: the limit cycle covers it with a chain of discs, each with its own r_v.
  const fs::path r = fresh("figures-wall");
  ASSERT_EQ(run("run " + kSource +
                    "/experiments/scenarios/paper.yaml -q --format svg --set leader.reference.r_v=0 --set "
                    "'world.obstacles=[{name: wall, type: box, center: [3, -0.2], size: [0.2, 1.2]}]' --out " +
                    r.string(),
                r.string() + ".log"),
            0)
      << read_text(r.string() + ".log");
  const auto summary = nlohmann::json::parse(read_text(r / "summary.json"));
  const auto& circles = summary["world"]["avoidance_circles"];
  ASSERT_GE(circles.size(), 3u);
  for (const auto& c : circles) {
    EXPECT_EQ(c["obstacle"], "wall");
    EXPECT_GT(c["r_v"].get<double>(), c["radius"].get<double>());
  }
  // One dashed circle per covering disc, plus the discs themselves (dotted) in the SVG.
  const std::string svg = read_text(r / "paths.svg");
  EXPECT_NE(svg.find("avoidance circles"), std::string::npos);
  EXPECT_NE(svg.find("covering discs"), std::string::npos);
}

TEST(FigureFormats, AnimationOfThePapersRun) {
  if (!have_tools() || std::system("ffmpeg -version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "needs the lcform program, Debian's python3-matplotlib and ffmpeg";
  const fs::path r = fresh("animate-paper");
  const fs::path first = fresh("animate-paper-5s");
  // lcform run --animate: the MP4 is written with the run (all or nothing), at 20 fps.
  ASSERT_EQ(run("run " + kSource + "/experiments/scenarios/paper.yaml --set simulation.duration=5 -q --no-plots --animate --out " +
                    first.string(),
                first.string() + ".log"),
            3)  // written, but a 5 s run does not reach the target
      << read_text(first.string() + ".log");
  auto frames = [](const fs::path& video) {
    const fs::path out = video.string() + ".probe";
    const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                            "stream=nb_read_frames,width,height -of default=noprint_wrappers=1 " +
                            video.string() + " > " + out.string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    return read_text(out);
  };
  const std::string five = frames(first / "animation.mp4");
  // 5 s at 20 fps: frames at 0, 0.05, ..., 5.00 s.
  EXPECT_NE(five.find("nb_read_frames=101"), std::string::npos) << five;
  EXPECT_NE(five.find("width=800"), std::string::npos) << five;
  // lcform animate on the paper's whole run (31.01 s), MP4 and GIF, at 2 fps
  // to keep the test short (the 20 fps figure is in benchmarks/README.md).
  ASSERT_EQ(run("run " + kSource + "/experiments/scenarios/paper.yaml -q --no-plots --out " + r.string(), r.string() + ".log"),
            0);
  ASSERT_EQ(run("animate " + r.string() + " --fps 2 -q", r.string() + ".mp4.log"), 0) << read_text(r.string() + ".mp4.log");
  EXPECT_NE(frames(r / "animation.mp4").find("nb_read_frames=63"), std::string::npos);
  const fs::path gif = r / "paper.gif";
  ASSERT_EQ(run("animate " + r.string() + " --gif --fps 2 --out " + gif.string() + " -q", r.string() + ".gif.log"), 0)
      << read_text(r.string() + ".gif.log");
  EXPECT_EQ(read_text(gif).substr(0, 6), "GIF89a");
  EXPECT_NE(frames(gif).find("nb_read_frames=63"), std::string::npos);
  // A failed rendering leaves the earlier file as it was and no staging file behind.
  const std::string before = read_text(gif);
  const fs::path broken = r / "broken.py";
  std::ofstream(broken) << "import sys\nopen(sys.argv[sys.argv.index('--out') + 1], 'w').write('half')\nsys.exit(1)\n";
  const std::string cmd = "LCFORM_ANIMATE_SCRIPT=" + broken.string() + " " + kExe.string() + " animate " + r.string() +
                          " --gif --out " + gif.string() + " > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 1);
  EXPECT_EQ(read_text(gif), before);
  for (const auto& entry : fs::directory_iterator(r))
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos) << entry.path();
}

// The README's string-stability figure (experiments/plot/plot_string_stability.py):
// drawn from the summary.json of two short chain runs, with a line per run
// and nothing drawn for an absent figure.
TEST(FigureFormats, StringStabilityFigureOfTwoChains) {
  if (!have_tools()) GTEST_SKIP() << "needs the lcform program and Debian's python3-matplotlib";
  const fs::path lpsi = fresh("figures-chain-lpsi");
  const fs::path consensus = fresh("figures-chain-consensus");
  // The l-psi chain without limits diverges at 0.11 s (invalid: exit 3).
  ASSERT_EQ(run("run " + kSource + "/experiments/scenarios/chain_lpsi.yaml -q --no-plots "
                "--set simulation.string_stability_from=0 --out " + lpsi.string(), lpsi.string() + ".log"),
            3)
      << read_text(lpsi.string() + ".log");
  ASSERT_EQ(run("run " + kSource + "/experiments/scenarios/chain_consensus.yaml -q --no-plots "
                "--set simulation.duration=3 --out " + consensus.string(), consensus.string() + ".log"),
            0)
      << read_text(consensus.string() + ".log");
  const fs::path svg = fs::path(LCFORM_BINARY_DIR) / "test-output" / "string_stability.svg";
  fs::remove(svg);
  const std::string cmd = "/usr/bin/python3 " + kSource + "/experiments/plot/plot_string_stability.py " + lpsi.string() +
                          " " + consensus.string() + " --gain 4 --label lpsi_run --label consensus_run --out " +
                          svg.string() + " > " + svg.string() + ".log 2>&1";
  ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0) << read_text(svg.string() + ".log");
  expect_format(svg, "svg");
  const std::string text = read_text(svg);
  EXPECT_NE(text.find("lpsi_run (invalid at 0.11 s; from 0.0 s)"), std::string::npos);
  EXPECT_NE(text.find("consensus_run (completed at 3.00 s; from 2.0 s)"), std::string::npos);
  EXPECT_NE(text.find("l / d = 4"), std::string::npos);
}
