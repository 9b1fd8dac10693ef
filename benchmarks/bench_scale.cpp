// Scale: formations of N = 3 to 1024 robots (chains, ladders of l-psi and
// l-l, trees of four chains) and worlds of M = 1 to 10000 obstacles at a
// fixed density. Every iteration is one framework step. Counters:
// robot_step_ns (time per robot-step), allocs_per_step, restarts (runs that
// ended and were started again, untimed).
#include <functional>
#include <map>

#include "bench_common.hpp"

namespace lcform::bench {
namespace {

// Scenarios are parsed once per process (a 10000-obstacle file takes a while).
const Scenario& cached(const std::string& key, const std::function<std::string()>& make) {
  static std::map<std::string, Scenario> cache;
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, load_scenario_text(make(), key + ".yaml", experiments::strategies())).first;
  return it->second;
}

void scaled_steps(benchmark::State& state, const Scenario& scenario, bool with_monitor) {
  SteppedRun run(scenario, with_monitor);
  run.simulator().step();  // the first step may allocate; not counted
  const std::int64_t before = allocation_count();
  for (auto _ : state) {
    run.step(state);
    benchmark::DoNotOptimize(run.simulator().poses().data());
  }
  const std::int64_t allocations = allocation_count() - before - run.excluded_allocations();  // before the counters' own
  const double robots = static_cast<double>(scenario.robots.size());
  state.counters["robots"] = robots;
  state.counters["obstacles"] = static_cast<double>(scenario.world.obstacles.size());
  // Seconds per robot-step, shown in ns.
  state.counters["robot_step_ns"] = benchmark::Counter(
      1e-9 * robots, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["allocs_per_step"] = benchmark::Counter(
      static_cast<double>(allocations), benchmark::Counter::kAvgIterations);
  state.counters["restarts"] = run.runs() - 1;
}

template <Topology topology, bool with_monitor>
void BM_Formation(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::string key = std::string("formation_") + to_string(topology) + "_" + std::to_string(n);
  scaled_steps(state, cached(key, [&] { return formation_yaml(n, topology); }), with_monitor);
}

template <bool with_monitor>
void BM_Obstacles(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  scaled_steps(state, cached("obstacles_" + std::to_string(m), [&] { return obstacle_field_yaml(m); }), with_monitor);
}

void formation_sizes(benchmark::internal::Benchmark* b) {
  for (int n : {3, 8, 32, 128, 512, 1024}) b->Arg(n);
}
void obstacle_counts(benchmark::internal::Benchmark* b) {
  for (int m : {1, 10, 100, 1000, 10000}) b->Arg(m);
}

// Control loop alone (no safety monitor): the formation's own cost.
BENCHMARK(BM_Formation<Topology::chain, false>)->Name("BM_Formation_Chain")->Apply(formation_sizes);
BENCHMARK(BM_Formation<Topology::ladder, false>)->Name("BM_Formation_Ladder")->Apply(formation_sizes);
BENCHMARK(BM_Formation<Topology::tree, false>)->Name("BM_Formation_Tree")->Apply(formation_sizes);
// With the safety monitor (robot-robot clearances of every pair that can matter).
BENCHMARK(BM_Formation<Topology::chain, true>)->Name("BM_Formation_ChainSafety")->Apply(formation_sizes);
BENCHMARK(BM_Formation<Topology::ladder, true>)->Name("BM_Formation_LadderSafety")->Apply(formation_sizes);
// Obstacle fields: limit-cycle obstacle search, with and without the safety monitor.
BENCHMARK(BM_Obstacles<false>)->Name("BM_Obstacles")->Apply(obstacle_counts);
BENCHMARK(BM_Obstacles<true>)->Name("BM_ObstaclesSafety")->Apply(obstacle_counts);

}  // namespace
}  // namespace lcform::bench
