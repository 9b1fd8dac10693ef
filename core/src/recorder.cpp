#include "lcform/core/recorder.hpp"

namespace lcform {

Recorder::Recorder(const Simulator& simulator) : every_(simulator.scenario().simulation.record_every) {
  // Every every_-th step, plus the final frame.
  const std::size_t steps = static_cast<std::size_t>(simulator.max_steps() / every_ + 2);
  robots_.reserve(steps * simulator.frame().robots.size());
  leader_.reserve(steps);
  constraints_.reserve(steps * simulator.frame().constraints.size());
}

void Recorder::on_step(const Simulator& simulator, const StepFrame& frame) {
  const bool last = simulator.status() != RunStatus::running;
  if (frame.step % every_ != 0 && !last) return;
  for (std::size_t i = 0; i < frame.robots.size(); ++i)
    robots_.push_back(RobotRow{frame.t, static_cast<int>(i), frame.robots[i]});
  leader_.push_back(LeaderRow{frame.t, frame.leader});
  for (std::size_t c = 0; c < frame.constraints.size(); ++c)
    constraints_.push_back(ConstraintRow{frame.t, static_cast<int>(c), frame.constraints[c]});
}

}  // namespace lcform
