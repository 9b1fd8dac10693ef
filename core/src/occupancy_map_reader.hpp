// Reading a ROS map_server map file and its image (occupancy_map.hpp has the
// format). Private to lcform_core: the scenario loader calls it for
// `world.map`, load_map_file for everyone else.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lcform/core/occupancy_map.hpp"
#include "lcform/core/scenario_error.hpp"

namespace lcform::detail {

/// Reads the map file `yaml_path` (the image relative to it) and builds its
/// geometry. Every problem goes into `issues`, naming the map file and its
/// key, with `context` appended to the reason (e.g. which scenario's
/// world.map named it); nullopt if there was one.
std::optional<OccupancyMap> read_map(const std::string& yaml_path, const std::string& context,
                                     std::vector<ScenarioIssue>* issues);

}  // namespace lcform::detail
