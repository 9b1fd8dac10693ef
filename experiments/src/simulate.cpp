#include <chrono>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"

namespace lcform::experiments {

RunResult simulate(const Scenario& scenario, const StrategyRegistry& registry) {
  RunResult run;
  run.simulator = std::make_unique<Simulator>(scenario, registry);
  run.recorder = std::make_unique<Recorder>(*run.simulator);
  MetricsObserver metrics(*run.simulator);
  StepObserver* observers[] = {run.recorder.get(), &metrics};
  const auto start = std::chrono::steady_clock::now();
  run.simulator->run(observers);
  const auto stop = std::chrono::steady_clock::now();
  run.summary = metrics.summary(*run.simulator);
  run.summary.wall_time = std::chrono::duration<double>(stop - start).count();
  const std::int64_t steps = std::max<std::int64_t>(1, run.simulator->step_index() + 1);
  run.summary.mean_step_time = run.summary.wall_time / static_cast<double>(steps);
  run.resolved_yaml = write_scenario_yaml(scenario);
  run.scenario_hash = fnv1a_hex(run.resolved_yaml);
  return run;
}

}  // namespace lcform::experiments
