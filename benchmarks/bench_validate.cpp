// Validating large scenarios (issue 9): `lcform validate` and the set-up of
// a run grow no worse than O(n log n) in robots and obstacles. Each
// benchmark loads and checks a generated scenario (scale_scenarios.cpp)
// from YAML text in memory: parsing (yaml-cpp), reading, the physical checks
// (spatial indexes for the start), the reference generator's set-up and the
// size estimate. Counter `us_per_item`: microseconds per robot or obstacle;
// flat in N means linear. One iteration each (the largest take tens of
// seconds); the items are capped at 10^5 robots and 10^6 obstacles.
// BM_Setup_*: the set-up of a run of such a scenario, after loading: the
// simulator (strategies, the reference generator's set-up), the FCL
// collision world and the safety monitor, and the first step.
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "bench_common.hpp"

namespace lcform::bench {
namespace {

void validate(benchmark::State& state, const std::string& text, double items) {
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const Scenario s = load_scenario_text(text, "validate.yaml", experiments::strategies());
    benchmark::DoNotOptimize(s.robots.data());
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  state.counters["us_per_item"] = 1e6 * seconds / (items * static_cast<double>(state.iterations()));  // wall
  state.counters["megabytes"] = static_cast<double>(text.size()) / 1e6;
}

void BM_Validate_Robots(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  validate(state, formation_yaml(n, Topology::chain), n);
}
BENCHMARK(BM_Validate_Robots)->Arg(10000)->Arg(30000)->Arg(100000)->Iterations(1)->Repetitions(1)->Unit(benchmark::kSecond);

void BM_Validate_Obstacles(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  validate(state, obstacle_field_yaml(m), m);
}
BENCHMARK(BM_Validate_Obstacles)->Arg(10000)->Arg(100000)->Arg(1000000)->Iterations(1)->Repetitions(1)->Unit(benchmark::kSecond);

void setup(benchmark::State& state, const std::string& text, double items) {
  const Scenario sc = load_scenario_text(text, "setup.yaml", experiments::strategies());
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    Simulator sim(sc, experiments::strategies());
    const collision::CollisionWorld world(sc.world);
    collision::SafetyMonitor monitor(world, sc);
    sim.set_safety_probe(&monitor);
    sim.step();
    benchmark::DoNotOptimize(sim.frame().robots.data());
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  state.counters["us_per_item"] = 1e6 * seconds / (items * static_cast<double>(state.iterations()));
}

void BM_Setup_Robots(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  setup(state, formation_yaml(n, Topology::chain), n);
}
BENCHMARK(BM_Setup_Robots)->Arg(10000)->Arg(100000)->Iterations(1)->Repetitions(1)->Unit(benchmark::kSecond);

void BM_Setup_Obstacles(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  setup(state, obstacle_field_yaml(m), m);
}
BENCHMARK(BM_Setup_Obstacles)->Arg(10000)->Arg(100000)->Arg(1000000)->Iterations(1)->Repetitions(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace lcform::bench
