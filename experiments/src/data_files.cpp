#include "lcform/experiments/data_files.hpp"

#include <dlfcn.h>

#include <system_error>

#ifndef LCFORM_LIB_TO_DATA
#define LCFORM_LIB_TO_DATA "../share/lcform"
#endif

namespace lcform::experiments {

namespace fs = std::filesystem;

namespace {

/// The installed data folder beside this library, if there is one.
fs::path installed_data_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&data_dir), &info) == 0 || info.dli_fname == nullptr) return {};
  const fs::path candidate = fs::path(info.dli_fname).parent_path() / LCFORM_LIB_TO_DATA;
  std::error_code ec;
  if (!fs::is_directory(candidate / "plot", ec)) return {};
  return fs::weakly_canonical(candidate, ec);
}

}  // namespace

const fs::path& data_dir() {
  static const fs::path dir = [] {
    fs::path installed = installed_data_dir();
    return installed.empty() ? fs::path(LCFORM_SOURCE_DIR) / "experiments" : installed;
  }();
  return dir;
}

fs::path data_file(const std::string& relative) { return data_dir() / relative; }

}  // namespace lcform::experiments
