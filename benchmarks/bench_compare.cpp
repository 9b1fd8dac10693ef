// Throughput of `lcform compare` on one core: the baseline suite
// (experiments/suites/baselines.yaml: three methods, four families) with 10
// seeds per family (120 episodes), on one worker thread, outputs not written.
// Each iteration is the whole run_suite: the worlds (drawn, checked for a
// path of the formation's disc, redrawn while impossible), every episode's
// run with the safety monitor, and its figures (the path-quality metrics
// included). The families' geometry is given explicitly (the values the
// built-in families had before they scaled with the formation radius), so
// that the same worlds run on every version of the code and the figure
// compares versions. Counter: episodes per second per core.
#include "bench_common.hpp"
#include "lcform/experiments/compare.hpp"

namespace lcform::bench {
namespace {

void BM_CompareBaselines(benchmark::State& state) {
  experiments::SuiteLoadOptions options;
  options.seeds = static_cast<int>(state.range(0));
  for (const char* set : {"families[0].length=6", "families[1].length=6", "families[2].length=6", "families[3].length=6",
                          "families[1].width=3", "families[1].min_gap=0.6", "families[1].clear_radius=0.8",
                          "families[2].gap=1.2", "families[2].half_span=3", "families[2].gap_offset=1.5",
                          "families[3].width=1.2", "families[3].behind=1.5"})
    options.overrides.push_back(parse_override(set));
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
// CPU time (one worker: the calling thread), so that the rate is per core and
// other load on the machine weighs less than on the wall clock.
BENCHMARK(BM_CompareBaselines)->Arg(10)->Unit(benchmark::kSecond)->MinTime(2.0);

}  // namespace
}  // namespace lcform::bench
