// Text names of the core enumerations, as written to CSV and JSON.
#include "lcform/core/formation_controller.hpp"
#include "lcform/core/reference_generator.hpp"

namespace lcform {

std::string_view to_string(ReferenceMode mode) {
  switch (mode) {
    case ReferenceMode::to_target: return "to_target";
    case ReferenceMode::avoiding: return "avoiding";
    case ReferenceMode::arrived: return "arrived";
    case ReferenceMode::trajectory: return "trajectory";
    case ReferenceMode::stuck: return "stuck";
  }
  return "unknown";
}

std::string_view to_string(ConstraintKind kind) {
  switch (kind) {
    case ConstraintKind::distance: return "l";
    case ConstraintKind::bearing: return "psi";
    case ConstraintKind::displacement_x: return "dx";
    case ConstraintKind::displacement_y: return "dy";
  }
  return "l";
}

}  // namespace lcform

#include "lcform/core/status.hpp"

namespace lcform {

namespace {
constexpr RunStatus kAllStatuses[] = {RunStatus::running,   RunStatus::reached, RunStatus::completed,
                                      RunStatus::timeout,   RunStatus::collision, RunStatus::stuck,
                                      RunStatus::no_path,   RunStatus::invalid};
}

std::string_view to_string(RunStatus status) {
  switch (status) {
    case RunStatus::running: return "running";
    case RunStatus::reached: return "reached";
    case RunStatus::completed: return "completed";
    case RunStatus::timeout: return "timeout";
    case RunStatus::collision: return "collision";
    case RunStatus::stuck: return "stuck";
    case RunStatus::no_path: return "no_path";
    case RunStatus::invalid: return "invalid";
  }
  return "unknown";
}

std::optional<RunStatus> run_status_from_string(std::string_view text) {
  for (RunStatus s : kAllStatuses)
    if (to_string(s) == text) return s;
  return std::nullopt;
}

}  // namespace lcform
