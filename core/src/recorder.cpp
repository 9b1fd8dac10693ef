#include "lcform/core/recorder.hpp"

#include <cstdio>
#include <new>
#include <stdexcept>
#include <string>

namespace lcform {

Recorder::Recorder(const Simulator& simulator) : every_(simulator.scenario().simulation.record_every) {}

void Recorder::on_step(const Simulator& simulator, const StepFrame& frame) {
  const bool last = simulator.status() != RunStatus::running;
  if (frame.step % every_ != 0 && !last) return;
  try {
    for (std::size_t i = 0; i < frame.robots.size(); ++i)
      robots_.push_back(RobotRow{frame.t, static_cast<int>(i), frame.robots[i]});
    for (std::size_t k = 0; k < frame.leaders.size(); ++k)
      leader_.push_back(LeaderRow{frame.t, static_cast<int>(k), frame.leaders[k]});
    for (std::size_t c = 0; c < frame.constraints.size(); ++c)  // the constraints held now (a schedule's graph changes them)
      if (simulator.constraint_active(c)) constraints_.push_back(ConstraintRow{frame.t, static_cast<int>(c), frame.constraints[c]});
    for (const ObstacleFrame& o : frame.obstacles) obstacles_.push_back(ObstacleRow{frame.t, o.obstacle, o.state});
    ++recorded_steps_;
  } catch (const std::bad_alloc&) {
    char what[320];
    std::snprintf(what, sizeof what,
                  "out of memory recording the run at t = %.6g s (%.3g GB recorded so far): raise "
                  "simulation.record_every or shorten simulation.duration",
                  frame.t, static_cast<double>(bytes()) / 1e9);
    throw std::runtime_error(what);
  }
}

}  // namespace lcform
