// A strategy from a plugin against the same class built in (issue 11): the
// paper scenario with its three laws as built in, and with the copies of the
// plugin benchmarks/plugin/ (the same sources compiled into a shared module
// and loaded with load_plugin). Whole paper runs of each, interleaved (load
// from other work hits both alike); the fastest of the repetitions of each
// is kept; counters builtin_ns, plugin_ns (per step) and ratio. The two runs
// must end bit for bit in the same poses, else the benchmark reports an error.
#include <algorithm>
#include <chrono>
#include <cstring>

#include "bench_common.hpp"
#include "lcform/experiments/plugins.hpp"

namespace lcform::bench {
namespace {

/// The paper scenario with every law replaced by its plugin copy.
Scenario with_plugin_copies(Scenario s) {
  experiments::load_plugin(LCFORM_BENCH_COPY_PLUGIN);
  for (TeamConfig& team : s.teams) {
    team.tracking.type += "_copy";
    for (FollowerConfig& f : team.followers) f.law.type += "_copy";
  }
  return s;
}

void BM_PluginStep_Ratio(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  const Scenario builtin = paper_scenario();
  const Scenario plugin = with_plugin_copies(builtin);
  double best_builtin = 1e30, best_plugin = 1e30;
  std::int64_t steps_per_run = 0;
  for (auto _ : state) {
    Simulator a(builtin, experiments::strategies());
    Simulator b(plugin, experiments::strategies());
    const auto t0 = Clock::now();
    std::int64_t steps = 0;
    while (a.status() == RunStatus::running) {
      a.step();
      ++steps;
    }
    const auto t1 = Clock::now();
    while (b.status() == RunStatus::running) b.step();
    const auto t2 = Clock::now();
    if (a.poses().size() != b.poses().size() ||
        std::memcmp(a.poses().data(), b.poses().data(), a.poses().size() * sizeof(Pose)) != 0) {
      state.SkipWithError("the plugin's copies and the built-in laws end in different poses");
      return;
    }
    steps_per_run = steps;
    best_builtin = std::min(best_builtin, std::chrono::duration<double>(t1 - t0).count());
    best_plugin = std::min(best_plugin, std::chrono::duration<double>(t2 - t1).count());
  }
  const double n = static_cast<double>(steps_per_run);
  state.counters["builtin_ns"] = 1e9 * best_builtin / n;
  state.counters["plugin_ns"] = 1e9 * best_plugin / n;
  state.counters["ratio"] = best_plugin / best_builtin;
}
BENCHMARK(BM_PluginStep_Ratio)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace lcform::bench
