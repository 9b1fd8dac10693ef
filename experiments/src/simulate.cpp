// One run in memory: the simulator with the FCL safety monitor attached (the
// same measurement for every method), the recorder and the metrics, and the
// per-step compute time of the method (phase 1 + phase 2, without the
// safety probe and the observers), timed here, outside the step.
#include <algorithm>
#include <chrono>

#include "lcform/collision/collision_world.hpp"
#include "lcform/collision/safety_monitor.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"

namespace lcform::experiments {

RunResult simulate(const Scenario& scenario, const StrategyRegistry& registry) {
  using Clock = std::chrono::steady_clock;
  RunResult run;
  run.simulator = std::make_unique<Simulator>(scenario, registry);
  Simulator& sim = *run.simulator;
  const collision::CollisionWorld world(scenario.world);
  collision::SafetyMonitor monitor(world, scenario);
  sim.set_safety_probe(&monitor);
  run.recorder = std::make_unique<Recorder>(sim);
  MetricsObserver metrics(sim);
  StepObserver* observers[] = {run.recorder.get(), &metrics};

  // Simulator::run, with each phase timed.
  double step_time_sum = 0.0, step_time_max = 0.0;
  std::int64_t timed_steps = 0;
  const auto start = Clock::now();
  while (sim.status() == RunStatus::running) {
    const auto t0 = Clock::now();
    sim.compute_controls();
    const auto t1 = Clock::now();
    sim.conclude_step();
    for (StepObserver* o : observers) o->on_step(sim, sim.frame());
    double step_time = std::chrono::duration<double>(t1 - t0).count();
    if (sim.status() == RunStatus::running) {
      const auto t2 = Clock::now();
      sim.integrate();
      step_time += std::chrono::duration<double>(Clock::now() - t2).count();
    }
    step_time_sum += step_time;
    step_time_max = std::max(step_time_max, step_time);
    ++timed_steps;
  }
  const auto stop = Clock::now();
  run.summary = metrics.summary(sim);
  sim.set_safety_probe(nullptr);  // the monitor and world end here; the simulator lives on in the result
  run.summary.wall_time = std::chrono::duration<double>(stop - start).count();
  run.summary.mean_step_time = timed_steps > 0 ? step_time_sum / static_cast<double>(timed_steps) : 0.0;
  run.summary.max_step_time = step_time_max;
  run.resolved_yaml = write_scenario_yaml(scenario);
  run.scenario_hash = fnv1a_hex(run.resolved_yaml);
  return run;
}

}  // namespace lcform::experiments
