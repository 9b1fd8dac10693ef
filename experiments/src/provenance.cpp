#include "lcform/experiments/provenance.hpp"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <string>

#include "lcform/experiments/plugins.hpp"
#include "lcform/experiments/version.hpp"
#include "lcform/git_info.hpp"

#ifndef LCFORM_BUILD_TYPE
#define LCFORM_BUILD_TYPE "unknown"
#endif
#ifndef LCFORM_YAML_CPP_VERSION
#define LCFORM_YAML_CPP_VERSION "unknown"
#endif
#ifndef LCFORM_VERSION
#define LCFORM_VERSION "unknown"
#endif

namespace lcform::experiments {

nlohmann::json provenance_json() {
  nlohmann::json p;
  p["lcform_version"] = LCFORM_VERSION;
  p["lcform_commit"] = LCFORM_GIT_COMMIT;
  p["build_type"] = LCFORM_BUILD_TYPE;
#if defined(__clang__)
  p["compiler"] = std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  p["compiler"] = std::string("g++ ") + __VERSION__;
#else
  p["compiler"] = "unknown";
#endif
  p["libraries"] = {
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                    std::to_string(EIGEN_MINOR_VERSION)},
      {"yaml-cpp", LCFORM_YAML_CPP_VERSION},
      {"cli11", CLI11_VERSION},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
                            "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
  };
  p["abi_tag"] = abi_tag();
  p["plugins"] = plugins_json();  // every plugin loaded: path, version, FNV-1a 64 of the file
  return p;
}

}  // namespace lcform::experiments
