// The outputs of `lcform tune`: tuned.yaml, report.json, history.csv and
// cost.png, written all or nothing.
#pragma once

#include <filesystem>
#include <string>

#include "lcform/tuning/tuner.hpp"

namespace lcform::experiments {

/// tuned.yaml: the tuned values as `--set` texts and as a key -> value map.
std::string tuned_yaml(const tuning::TuningProblem& problem, const tuning::TuningResult& result);
/// report.json (see experiments/tuning/README.md for the fields).
std::string tuning_report_json(const tuning::TuningProblem& problem, const tuning::TuningResult& result);
/// history.csv: evaluation, train_cost, best_train_cost, test_cost (empty where not evaluated).
std::string tuning_history_csv(const tuning::TuningResult& result);
/// A few lines for the terminal.
std::string tuning_brief_report(const tuning::TuningProblem& problem, const tuning::TuningResult& result);

/// Writes every output into `dir` through a staging folder beside it.
void write_tuning_outputs(const std::filesystem::path& dir, const tuning::TuningProblem& problem,
                          const tuning::TuningResult& result, bool figures, const std::string& format = "png");

}  // namespace lcform::experiments
