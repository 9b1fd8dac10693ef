// One whole step of the paper scenario (three robots: reference, tracking,
// formation, limits, integration): the framework's Simulator::step, with and
// without the safety monitor, and the minimal hand-written loop of
// handwritten_paper_step.hpp that does the same arithmetic. Every iteration is
// one step of the paper run; at its end (3101 steps) the run starts again,
// untimed. Counter allocs_per_step: heap allocations per timed step.
#include <algorithm>
#include <chrono>
#include <vector>

#include "bench_common.hpp"
#include "handwritten_paper_step.hpp"

namespace lcform::bench {
namespace {

void set_allocation_counter(benchmark::State& state, std::int64_t allocations) {
  state.counters["allocs_per_step"] =
      benchmark::Counter(static_cast<double>(allocations), benchmark::Counter::kAvgIterations);
}

void BM_PaperStep_Handwritten(benchmark::State& state) {
  const Scenario s = paper_scenario();
  const HandwrittenPaperLoop start(s);
  HandwrittenPaperLoop loop = start;
  int steps = 0;
  const std::int64_t before = allocation_count();
  for (auto _ : state) {
    loop.step();
    if (++steps == 3101) {  // the paper run's length; a copy restarts it
      loop = start;
      steps = 0;
    }
    benchmark::DoNotOptimize(loop.pose[2]);
  }
  set_allocation_counter(state, allocation_count() - before);
}
BENCHMARK(BM_PaperStep_Handwritten);

void framework_step(benchmark::State& state, bool with_monitor) {
  SteppedRun run(paper_scenario(), with_monitor);
  run.simulator().step();  // the first step may allocate; it is not counted
  const std::int64_t before = allocation_count();
  for (auto _ : state) {
    run.step(state);
    benchmark::DoNotOptimize(run.simulator().poses().data());
  }
  set_allocation_counter(state, allocation_count() - before - run.excluded_allocations());
}
void BM_PaperStep_Framework(benchmark::State& state) { framework_step(state, false); }
void BM_PaperStep_FrameworkSafety(benchmark::State& state) { framework_step(state, true); }
BENCHMARK(BM_PaperStep_Framework);
BENCHMARK(BM_PaperStep_FrameworkSafety);

// The figure to report: framework step / hand-written step. Whole paper runs
// of each, interleaved (so load from other work hits both alike); the fastest
// of the repetitions of each is kept. Iteration time: one pair of runs.
void BM_PaperStep_Ratio(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  const Scenario s = paper_scenario();
  const HandwrittenPaperLoop start(s);
  double best_hand = 1e30, best_framework = 1e30;
  std::int64_t steps_per_run = 0;
  for (auto _ : state) {
    HandwrittenPaperLoop loop = start;
    Simulator sim(s, experiments::strategies());
    const auto t0 = Clock::now();
    std::int64_t steps = 0;
    while (sim.status() == RunStatus::running) {
      sim.step();
      ++steps;
    }
    const auto t1 = Clock::now();
    for (std::int64_t k = 0; k < steps; ++k) loop.step();
    const auto t2 = Clock::now();
    benchmark::DoNotOptimize(loop.pose[2]);
    steps_per_run = steps;
    best_framework = std::min(best_framework, std::chrono::duration<double>(t1 - t0).count());
    best_hand = std::min(best_hand, std::chrono::duration<double>(t2 - t1).count());
  }
  const double n = static_cast<double>(steps_per_run);
  state.counters["framework_ns"] = 1e9 * best_framework / n;
  state.counters["handwritten_ns"] = 1e9 * best_hand / n;
  state.counters["ratio"] = best_framework / best_hand;
}
BENCHMARK(BM_PaperStep_Ratio)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace lcform::bench
