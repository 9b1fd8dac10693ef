#include "lcform/experiments/version.hpp"

#include "lcform/core/abi.hpp"
#include "lcform/experiments/data_files.hpp"
#include "lcform/git_info.hpp"

namespace lcform::experiments {

const std::string& abi_tag() {
  static const std::string tag = LCFORM_ABI_TAG;
  return tag;
}

std::string version_text() {
  return "lcform " LCFORM_VERSION_STRING " (commit " LCFORM_GIT_COMMIT ")\nABI tag: " + abi_tag() +
         "\ndata: " + data_dir().string();
}

}  // namespace lcform::experiments
