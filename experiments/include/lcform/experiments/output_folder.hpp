// Output folders written completely or not at all, and the figure scripts:
// shared by `lcform run`, `lcform compare` and `lcform tune` (and anything
// else that writes a folder).
//
// lcform writes only into folders it made and replaces only what it wrote:
//
//  - Every folder it writes holds a manifest, `.lcform-manifest.json`,
//    naming lcform, its version, the command and every file and folder it
//    wrote (kManifestName).
//  - A destination is replaced only if it is such a folder and holds nothing
//    but what its manifest lists. Anything else is refused before anything
//    runs (OutputRefused; the commands exit with 2): a folder without a
//    manifest (also one written by a version of lcform before manifests), a
//    marked folder with other files in it, a file, a symbolic link, a device,
//    `.`, `/`, the home folder, and a new folder inside an output folder.
//    No option deletes what lcform did not write.
//  - The files are written into a staging folder beside the destination,
//    `<name>.lcform-staging-<host>-<pid>-<token>`, and only a complete set is
//    moved into place (renameat2 RENAME_EXCHANGE, so the destination never
//    goes missing); then the files the old folder's manifest lists are
//    removed, one by one. What is left there (a file added in the meantime)
//    is kept, renamed `<name>.lcform-unlisted-<token>`, and reported.
//  - A staging folder left by a killed write is removed by the next write to
//    the same destination only when it was made on this host, its process
//    is gone, and it holds no file named `journal` (kJournalName): that name
//    is reserved for a resumable command (a long compare that continues
//    where it stopped), whose staging folder is its state and is never
//    removed by another write.
#pragma once

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lcform::experiments {

inline constexpr const char* kManifestName = ".lcform-manifest.json";
inline constexpr const char* kJournalName = "journal";
/// Written first into every staging folder: proof that lcform made it.
inline constexpr const char* kStagingMarkerName = ".lcform-staging";

/// A destination lcform may not write to (bad input: exit code 2). The
/// message names the path, why, and says to choose another or remove it by hand.
class OutputRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The command line recorded in manifests (main sets it; default "lcform").
void set_output_command(const std::string& command);

/// Throws OutputRefused unless `dir` is a place lcform may write a folder:
/// absent (and not inside another output folder), or an output folder of
/// lcform holding only what its manifest lists. Call it before running.
void check_output_destination(const std::filesystem::path& dir);

/// Calls `fill(staging)` to write every file into a staging folder beside
/// `dir`; only when it returns is the manifest written and the complete
/// folder moved into place, replacing an earlier output folder at `dir`
/// (see above). On any failure the staging folder is removed, `dir` is left
/// as it was, and the exception goes on (OutputRefused for a bad destination).
void write_folder_atomically(const std::filesystem::path& dir,
                             const std::function<void(const std::filesystem::path& staging)>& fill);

/// Makes a new, empty staging folder beside `dir` (named as above, holding
/// the marker kStagingMarkerName) and returns it: what a killed command
/// leaves there is removed by the next write to `dir`.
std::filesystem::path make_staging_folder(const std::filesystem::path& dir);

/// Writes the manifest into a filled staging folder made by
/// make_staging_folder and moves it into place as `dir`, replacing an earlier
/// output folder there as write_folder_atomically does (which ends with it).
/// On failure the staging folder is left as it is (it is the caller's) and
/// the exception goes on (OutputRefused for a destination that changed).
void move_staging_folder_into_place(const std::filesystem::path& dir, const std::filesystem::path& staging);

/// Removes the leftovers of killed writes to `dir` that may go (see above:
/// this host, process gone, no journal); write_folder_atomically does it first.
void remove_staging_leftovers(const std::filesystem::path& dir);

/// Who made a staging folder of `dir`, from its name. `found` is false for
/// a path not named as one.
struct StagingOwner {
  bool found = false;
  std::string host;
  long pid = 0;
  bool this_host = false;
  bool alive = false;  // of this host, and its process is still there
};
StagingOwner staging_owner(const std::filesystem::path& dir, const std::filesystem::path& folder);

/// The staging folders beside `dir` (of any host and process) that hold a
/// journal (kJournalName): the state of resumable commands.
std::vector<std::filesystem::path> journal_staging_folders(const std::filesystem::path& dir);

/// Renames a staging folder of `dir` left by another process to a fresh
/// staging name of this one (a resumable command taking over its state)
/// and returns the new path; throws std::runtime_error when it is gone
/// (another process took it first).
std::filesystem::path take_over_staging_folder(const std::filesystem::path& dir, const std::filesystem::path& folder);

/// Adds files (relative to `dir`) that were written into an existing output
/// folder (`lcform plot` redrawing figures) to its manifest.
void add_to_manifest(const std::filesystem::path& dir, const std::vector<std::string>& files);

/// Empty if `dir` is an output folder of lcform holding only what its
/// manifest lists; else why not.
std::string output_folder_problem(const std::filesystem::path& dir);

/// Writes `text` to `path`; throws std::runtime_error naming the file.
void write_text_file(const std::filesystem::path& path, const std::string& text);

/// One file written completely or not at all: `fill(staging)` writes a file
/// beside `path`, which is then renamed over it (an earlier `path` stays
/// until then). On any failure the staging file is removed and the
/// exception goes on. Only what lcform wrote is replaced: an existing `path`
/// must be a file listed in the manifest of the output folder it is in (else
/// OutputRefused); a new file inside an output folder is added to its manifest.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& staging)>& fill);

/// Runs the figure script experiments/plot/<script_name> (or the file named by
/// the environment variable `override_variable`, if set) on `folder`, then
/// `extra_args`, with Debian's python3 (or $LCFORM_PYTHON), its standard
/// output discarded. Throws std::runtime_error saying what failed (the
/// script's last lines of error output) and how to skip it.
void run_figure_script(const std::string& script_name, const char* override_variable,
                       const std::filesystem::path& folder, const std::vector<std::string>& extra_args = {});

}  // namespace lcform::experiments
