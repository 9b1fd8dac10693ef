// Occupancy maps (world.map) and the limit cycle on them:
// - BM_MapLoad_1000x1000: reading a 1000 x 1000-cell map file (PNG decode,
//   classification, the box merge, the signed distance field); the office
//   floor tiled to fill the image (goal: under 0.5 s);
// - BM_MapScenarioLoad_1000x1000: the same map through a scenario
//   (world.map; boxes as obstacles, the start checks, the limit cycle's set-up);
// - BM_OfficeMapStep_Ratio: one Simulator::step of experiments/scenarios/office.yaml
//   (the cluster limit cycle among the office map's boxes) against one step of
//   the paper's scenario, whole runs interleaved, fastest of each: counters
//   office_ns, office_paper_lc_ns (the paper's limit cycle, cluster off), paper_ns, ratio;
// - BM_OfficeMapStep_Framework{,Safety}: the office step without and with the FCL monitor.
#include <stb_image_write.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "bench_common.hpp"
#include "lcform/core/occupancy_map.hpp"

namespace lcform::bench {
namespace {

namespace fs = std::filesystem;

// A 1000 x 1000 map: the office floor's image tiled, written once per process
// into a temporary folder of its own, removed at exit.
struct BigMap {
  fs::path dir;
  BigMap() {
    const OccupancyMap office = load_map_file(LCFORM_SOURCE_DIR "/experiments/maps/office.yaml");
    const std::vector<std::uint8_t> tile = map_image(office);
    const int n = 1000;
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(n) * n);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c)
        pixels[static_cast<std::size_t>(r) * n + static_cast<std::size_t>(c)] =
            tile[static_cast<std::size_t>(r % office.height) * static_cast<std::size_t>(office.width) +
                 static_cast<std::size_t>(c % office.width)];
    dir = fs::temp_directory_path() / ("lcform-bench-map-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    stbi_write_png((dir / "big.png").c_str(), n, n, 1, pixels.data(), n);
    std::ofstream(dir / "big.yaml") << "image: big.png\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    std::ofstream(dir / "scenario.yaml")
        << "name: big_map\nworld:\n  map: big.yaml\n  target: [22.5, 26.0]\n"
           "robots:\n  - {name: r1, pose: [1.5, 26.0, 0.0]}\n  - {name: r2, pose: setpoints}\n"
           "leader:\n  reference: {type: limit_cycle, cluster: true}\n  tracking: {type: kanayama}\n"
           "formation:\n  followers:\n    - {robot: r2, leaders: [r1], law: {type: separation_bearing, l: 0.2, psi_deg: 180}}\n";
  }
  ~BigMap() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

const fs::path& big_map() {
  static const BigMap map;
  static const fs::path path = map.dir / "big.yaml";
  return path;
}

void BM_MapLoad_1000x1000(benchmark::State& state) {
  const std::string path = big_map().string();
  std::size_t boxes = 0;
  for (auto _ : state) {
    const OccupancyMap map = load_map_file(path);
    boxes = map.boxes.size();
    benchmark::DoNotOptimize(map.field.data());
  }
  state.counters["cells"] = 1e6;
  state.counters["boxes"] = static_cast<double>(boxes);
}
BENCHMARK(BM_MapLoad_1000x1000)->Unit(benchmark::kMillisecond);

void BM_MapScenarioLoad_1000x1000(benchmark::State& state) {
  const std::string path = (big_map().parent_path() / "scenario.yaml").string();
  std::size_t obstacles = 0;
  for (auto _ : state) {
    const Scenario sc = load_scenario_file(path, experiments::strategies());
    obstacles = sc.world.obstacles.size();
    benchmark::DoNotOptimize(sc.world.obstacles.data());
  }
  state.counters["obstacles"] = static_cast<double>(obstacles);
}
BENCHMARK(BM_MapScenarioLoad_1000x1000)->Unit(benchmark::kMillisecond);

Scenario office_scenario(bool cluster) {
  LoadOptions options;
  if (!cluster) options.overrides.push_back(parse_override("leader.reference.cluster=false"));
  return load_scenario_file(LCFORM_SOURCE_DIR "/experiments/scenarios/office.yaml", experiments::strategies(), options);
}

// Whole runs, interleaved so that load from other work hits them alike; the
// fastest of the repetitions of each is kept. Iteration: one of each run.
void BM_OfficeMapStep_Ratio(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  const Scenario office = office_scenario(true);
  const Scenario office_paper = office_scenario(false);
  const Scenario paper = paper_scenario();
  double best[3] = {1e30, 1e30, 1e30};
  for (auto _ : state) {
    const Scenario* runs[3] = {&office, &office_paper, &paper};
    for (int k = 0; k < 3; ++k) {
      Simulator sim(*runs[k], experiments::strategies());
      std::int64_t steps = 0;
      const auto t0 = Clock::now();
      while (sim.status() == RunStatus::running) {
        sim.step();
        ++steps;
      }
      best[k] = std::min(best[k], std::chrono::duration<double>(Clock::now() - t0).count() / static_cast<double>(steps));
    }
  }
  state.counters["office_ns"] = 1e9 * best[0];
  state.counters["office_paper_lc_ns"] = 1e9 * best[1];
  state.counters["paper_ns"] = 1e9 * best[2];
  state.counters["ratio"] = best[0] / best[2];
}
BENCHMARK(BM_OfficeMapStep_Ratio)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void office_step(benchmark::State& state, bool with_monitor) {
  SteppedRun run(office_scenario(true), with_monitor);
  run.simulator().step();
  for (auto _ : state) {
    run.step(state);
    benchmark::DoNotOptimize(run.simulator().poses().data());
  }
  state.counters["obstacles"] = static_cast<double>(run.simulator().scenario().world.obstacles.size());
}
void BM_OfficeMapStep_Framework(benchmark::State& state) { office_step(state, false); }
void BM_OfficeMapStep_FrameworkSafety(benchmark::State& state) { office_step(state, true); }
BENCHMARK(BM_OfficeMapStep_Framework);
BENCHMARK(BM_OfficeMapStep_FrameworkSafety);

}  // namespace
}  // namespace lcform::bench
