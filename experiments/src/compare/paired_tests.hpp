// The paired tests of a suite, as rows: for every family, every metric
// (`reached` first: the exact McNemar test; then each non-timing metric of
// results.csv: the Wilcoxon signed-rank test) and every pair of methods
// (A before B in the suite's order), with Holm's correction within each
// family and metric over its method pairs. stats.csv, report.md and
// tables.tex print these rows. Private to src/compare.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lcform/experiments/compare.hpp"
#include "lcform/experiments/compare_stats.hpp"
#include "metric_table.hpp"

namespace lcform::experiments::detail {

struct PairedTestRow {
  int family = 0;
  const MetricColumn* column = nullptr;  // nullptr: success (`reached`, McNemar)
  int method_a = 0;
  int method_b = 0;
  int n = 0;                    // pairs used: valid worlds (McNemar) or seeds where both have a value
  int positive = 0;             // pairs with a - b > 0 (McNemar: A reached, B did not)
  int negative = 0;             // a - b < 0 (McNemar: B only)
  int zero = 0;                 // a == b (McNemar: both or neither)
  std::optional<double> statistic;  // McNemar: `positive`; Wilcoxon: T = min(R+, R-)
  std::optional<double> p_value;
  std::optional<double> p_holm;
  bool exact = true;            // exact null distribution (Wilcoxon: else normal approximation)
  ShiftEstimate shift;          // Wilcoxon: median, Hodges-Lehmann and its 95% interval of a - b

  std::string metric() const { return column != nullptr ? column->column : "reached"; }
  std::string test() const { return column != nullptr ? "wilcoxon" : "mcnemar"; }
};

/// Every test row, ordered family, metric (reached, then results.csv's order), pair.
std::vector<PairedTestRow> paired_tests(const Suite& suite, const SuiteResults& results);

/// The episodes of one method on one family, by seed index (nullptr where missing).
std::vector<const EpisodeResult*> episode_cell(const SuiteResults& results, int method, int family, int seeds);

}  // namespace lcform::experiments::detail
