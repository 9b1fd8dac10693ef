// lcform's version, commit and ABI tag, for `lcform --version`, provenance
// and the plugin check (lcform/core/abi.hpp).
#pragma once

#include <string>

namespace lcform::experiments {

/// The ABI tag this lcform was built with; a plugin's must be equal.
const std::string& abi_tag();

/// "lcform 0.1.0 (commit ...)\nABI tag: ...\ndata: <the folder of its figure scripts and examples>"
std::string version_text();

}  // namespace lcform::experiments
