// Writers of a run's CSV files (private to lcform_experiments).
#pragma once

#include <filesystem>

#include "lcform/experiments/run.hpp"

namespace lcform::experiments {

void write_trajectory_csv(const std::filesystem::path& path, const RunResult& run);
void write_leader_csv(const std::filesystem::path& path, const RunResult& run);
void write_formation_csv(const std::filesystem::path& path, const RunResult& run);

}  // namespace lcform::experiments
