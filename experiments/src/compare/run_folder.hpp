// The staging folder of a resumable compare run: where its journal lives
// while it runs and where its outputs are written before they are moved
// into place. Private to src/compare.
//
// Named as every staging folder is, `<out>.lcform-staging-<host>-<pid>-<token>`
// beside the output folder; one that holds a journal belongs to a resumable
// command and is never removed by another write (output_folder.hpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace lcform::experiments::detail {

/// A new staging folder for `dir` (its parent made if need be).
std::filesystem::path new_staging_folder(const std::filesystem::path& dir);

/// The staging folders beside `dir` that hold a journal, most recently written first.
std::vector<std::filesystem::path> journal_folders(const std::filesystem::path& dir);

/// The host and process id a staging folder's name gives ("" and 0 if it has none).
struct StagingOwner {
  std::string host;
  long pid = 0;
  bool this_host = false;
  bool alive = false;  // this host, and the process is still there
};
StagingOwner staging_owner(const std::filesystem::path& folder);

/// Renames a staging folder left by a killed run to one of this process
/// (so that two resumes cannot take the same one) and returns its new path.
/// Throws std::runtime_error when it is gone (another took it).
std::filesystem::path claim_staging_folder(const std::filesystem::path& dir, const std::filesystem::path& folder);

/// Moves the complete staging folder into place as `dir` (an earlier
/// output folder there is replaced; see write_folder_atomically).
void commit_staging_folder(const std::filesystem::path& dir, const std::filesystem::path& staging);

}  // namespace lcform::experiments::detail
