// Throughput of `lcform compare` on one core: the baseline suite
// (experiments/suites/baselines.yaml: three methods, four families) with 10
// seeds per family (120 episodes), on one worker thread, outputs not written.
// Each iteration is the whole run_suite: the worlds (drawn, checked for a
// path of the formation's disc, redrawn while impossible), every episode's
// run with the safety monitor, and its figures (the path-quality metrics
// included). Counter: episodes per second per core.
#include "bench_common.hpp"
#include "lcform/experiments/compare.hpp"

namespace lcform::bench {
namespace {

void BM_CompareBaselines(benchmark::State& state) {
  experiments::SuiteLoadOptions options;
  options.seeds = static_cast<int>(state.range(0));
  const experiments::Suite suite =
      experiments::load_suite_file(LCFORM_SOURCE_DIR "/experiments/suites/baselines.yaml", experiments::strategies(), options);
  std::int64_t episodes = 0;
  for (auto _ : state) {
    const experiments::SuiteResults r = experiments::run_suite(suite, experiments::strategies(), 1);
    episodes += static_cast<std::int64_t>(r.episodes.size());
    benchmark::DoNotOptimize(r.episodes.data());
  }
  state.counters["episodes"] = benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kAvgIterations);
  state.counters["episodes_per_s_per_core"] = benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CompareBaselines)->Arg(10)->Unit(benchmark::kSecond)->MinTime(2.0)->UseRealTime();

}  // namespace
}  // namespace lcform::bench
