// Where lcform's own files are: the figure scripts (plot/), the example
// scenarios, suites and tuning files. An installed lcform has them in
// <prefix>/share/lcform, found from where its library liblcform_experiments
// lies (so a program of one's own linked against the installed package finds
// them too); a build tree uses the source tree's experiments/ folder.
#pragma once

#include <filesystem>
#include <string>

namespace lcform::experiments {

/// The folder holding plot/, scenarios/, suites/, tuning/ and maps/: the installed
/// <prefix>/share/lcform if this library is an installed one, else the source
/// tree's experiments/.
const std::filesystem::path& data_dir();

/// data_dir() / relative, e.g. data_file("plot/plot_run.py").
std::filesystem::path data_file(const std::string& relative);

}  // namespace lcform::experiments
