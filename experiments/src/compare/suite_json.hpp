// A resolved suite as JSON and its hash: what a shard and a journal carry so
// that `lcform merge` and `--resume` rebuild the outputs of the same suite
// without its files, and refuse another's. Private to src/compare.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "lcform/experiments/compare_suite.hpp"

namespace lcform::experiments::detail {

/// Every field of the resolved suite: its own keys, the base scenario's
/// text, every method's reference options and overrides, every family's
/// knobs and the texts of its scenario files, and the command line's
/// changes. (A family or option that reads a file keeps its text in the
/// Suite, as fixed and perturbed do, so the hash covers it.)
nlohmann::json suite_to_json(const Suite& suite);
/// The inverse; throws std::runtime_error (nlohmann's type errors included) for what is not one.
Suite suite_from_json(const nlohmann::json& json);

/// The files a suite's episodes read at run time whose text the Suite does
/// not hold (a map family's map and its image), as one FNV-1a 64 digest of
/// their bytes. (A map named inside a scenario file is covered by its path only.)
std::string input_files_digest(const Suite& suite);

/// FNV-1a 64 (16 hex digits) of suite_to_json's text and input_files_digest:
/// equal for the same suite, files and command line, different when any of it differs.
std::string suite_hash(const Suite& suite);
/// The same from the two parts (a shard's record of them).
std::string suite_hash(const nlohmann::json& suite, const std::string& files_digest);

/// lcform's version and commit ("0.1.0 (abc123def456)"): shards and journals of another are refused.
std::string lcform_build_version();

}  // namespace lcform::experiments::detail
