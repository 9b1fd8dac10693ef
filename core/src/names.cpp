// Text names of the core enumerations, as written to CSV and JSON.
#include "lcform/core/formation_controller.hpp"
#include "lcform/core/reference_generator.hpp"

namespace lcform {

std::string_view to_string(ReferenceMode mode) {
  switch (mode) {
    case ReferenceMode::to_target: return "to_target";
    case ReferenceMode::limit_cycle: return "limit_cycle";
    case ReferenceMode::arrived: return "arrived";
    case ReferenceMode::trajectory: return "trajectory";
    case ReferenceMode::stuck: return "stuck";
  }
  return "unknown";
}

std::string_view to_string(ConstraintKind kind) {
  return kind == ConstraintKind::distance ? "l" : "psi";
}

}  // namespace lcform
