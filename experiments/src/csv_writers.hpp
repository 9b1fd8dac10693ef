// Writers of a run's CSV files (private to lcform_experiments).
#pragma once

#include <filesystem>
#include <string>

#include "lcform/experiments/run.hpp"

namespace lcform::experiments {

/// One CSV field as RFC 4180 writes it: quoted (with doubled quotes) if it
/// holds a comma, a double quote, a line break or outer spaces; else as is.
std::string csv_field(const std::string& text);

void write_trajectory_csv(const std::filesystem::path& path, const RunResult& run);
void write_leader_csv(const std::filesystem::path& path, const RunResult& run);
void write_formation_csv(const std::filesystem::path& path, const RunResult& run);
/// obstacles.csv: written only for a world with moving obstacles.
void write_obstacles_csv(const std::filesystem::path& path, const RunResult& run);

}  // namespace lcform::experiments
