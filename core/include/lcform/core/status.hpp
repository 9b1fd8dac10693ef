// How a run ended: exactly one status from a fixed set.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace lcform {

enum class RunStatus : std::uint8_t {
  running,    // not ended yet
  reached,    // the leader came within the arrival radius of the target
  completed,  // a run without a target ran its whole duration
  timeout,    // the duration ran out before the target was reached
  collision,  // a robot touched an obstacle or another robot (with stop_on_collision)
  stuck,      // no progress towards the target within the set window
  no_path,    // a planner found no path
  invalid,    // the run could not start (the reason is reported with it)
};

std::string_view to_string(RunStatus status);
std::optional<RunStatus> run_status_from_string(std::string_view text);

}  // namespace lcform
