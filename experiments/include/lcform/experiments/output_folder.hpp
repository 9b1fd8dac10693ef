// Output folders written completely or not at all, and the figure scripts:
// shared by `lcform run`, `lcform compare` and `lcform tune`.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace lcform::experiments {

/// Calls `fill(staging)` to write every file into a staging folder beside
/// `dir`; only when it returns is the complete folder moved into place (a
/// rename on the same file system), replacing an earlier `dir`. On any
/// failure the staging folder is removed, `dir` is left as it was, and the
/// exception goes on.
void write_folder_atomically(const std::filesystem::path& dir,
                             const std::function<void(const std::filesystem::path& staging)>& fill);

/// Writes `text` to `path`; throws std::runtime_error naming the file.
void write_text_file(const std::filesystem::path& path, const std::string& text);

/// One file written completely or not at all: `fill(staging)` writes a file
/// beside `path`, which is then renamed over it (an earlier `path` stays
/// until then). On any failure the staging file is removed and the
/// exception goes on.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& staging)>& fill);

/// Runs the figure script experiments/plot/<script_name> (or the file named by
/// the environment variable `override_variable`, if set) on `folder`, then
/// `extra_args`, with Debian's python3 (or $LCFORM_PYTHON), its standard
/// output discarded. Throws std::runtime_error saying what failed and how to skip it.
void run_figure_script(const std::string& script_name, const char* override_variable,
                       const std::filesystem::path& folder, const std::vector<std::string>& extra_args = {});

}  // namespace lcform::experiments
