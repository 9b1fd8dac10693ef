// A whole run of the paper scenario as `lcform run` makes it in memory
// (experiments::simulate: the simulator, the FCL safety monitor, the recorder
// and the metrics), at dt = 0.01 s for a duration of 60 s. The paper's
// formation reaches its target after 31 s, which ends the run there
// (BM_PaperRun); BM_PaperRun60s moves the target out of reach
// (arrival_radius 0) so that all 6000 steps run. Counters: steps per second
// and the multiple of real time.
#include "bench_common.hpp"
#include "lcform/experiments/run.hpp"

namespace lcform::bench {
namespace {

void whole_run(benchmark::State& state, const Scenario& scenario) {
  std::int64_t steps = 0;
  double simulated = 0.0;
  for (auto _ : state) {
    const experiments::RunResult run = experiments::simulate(scenario, experiments::strategies());
    steps += run.simulator->step_index() + 1;
    simulated += run.simulator->time();
    benchmark::DoNotOptimize(&run.recorder->robots().back());
  }
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["x_real_time"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_PaperRun(benchmark::State& state) {
  Scenario s = paper_scenario();
  s.simulation.duration = 60.0;
  whole_run(state, s);
}
BENCHMARK(BM_PaperRun)->Unit(benchmark::kMillisecond);

void BM_PaperRun60s(benchmark::State& state) {
  Scenario s = paper_scenario();
  s.simulation.duration = 60.0;
  s.world.arrival_radius = 0.0;
  s.simulation.stuck_window = 0.0;  // the leader rests at the target: no stuck verdict
  whole_run(state, s);
}
BENCHMARK(BM_PaperRun60s)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lcform::bench
