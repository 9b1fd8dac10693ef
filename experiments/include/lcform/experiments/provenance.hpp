// Where a result came from: lcform's commit, the build, the compiler and the
// library versions, for summary.json and reports.
#pragma once

#include <nlohmann/json.hpp>

namespace lcform::experiments {

nlohmann::json provenance_json();

}  // namespace lcform::experiments
