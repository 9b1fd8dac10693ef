// One run in memory: the simulator with the FCL safety monitor attached (the
// same measurement for every method), the recorder and the metrics, and the
// per-step compute time of the method (phase 1 + phase 2, without the
// safety probe and the observers), timed here, outside the step.
#include <algorithm>
#include <chrono>
#include <cstring>

#include "lcform/collision/collision_world.hpp"
#include "lcform/collision/safety_monitor.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"

namespace lcform::experiments {

std::string trajectory_hash(const Recorder& recorder) {
  std::uint64_t h = 1469598103934665603ull;
  auto add = [&h](double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    for (int b = 0; b < 8; ++b, bits >>= 8) {
      h ^= bits & 0xFFu;
      h *= 1099511628211ull;
    }
  };
  for (const RobotRow& row : recorder.robots()) {
    add(row.t);
    add(row.frame.pose.x);
    add(row.frame.pose.y);
    add(row.frame.pose.theta);
    add(row.frame.applied.v);
    add(row.frame.applied.omega);
  }
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, h >>= 4) out[static_cast<std::size_t>(i)] = digits[h & 0xF];
  return out;
}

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
  run.trajectory_hash = trajectory_hash(*run.recorder);
  return run;
}

}  // namespace lcform::experiments
