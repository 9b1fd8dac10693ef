// The per-episode figures of results.csv, declared once: their columns,
// titles and units for the report, whether they are paired over the seeds
// both methods reached, and whether they are timing (machine-dependent:
// reported, never tested). results.csv, report.md, stats.csv and tables.tex
// all read this table. Private to src/compare.
#pragma once

#include <optional>
#include <vector>

#include "lcform/experiments/compare.hpp"

namespace lcform::experiments::detail {

struct MetricColumn {
  const char* column;    // the results.csv column (also stats.csv's `metric`)
  const char* title;     // for tables
  const char* unit;      // for tables; "" for a count or a share
  bool reached_only;     // paired and summarised over reached episodes only
  bool timing;           // depends on the machine and on --jobs
  int decimals;          // in text tables
  std::optional<double> (*get)(const EpisodeResult&);
  /// Stores a value read back from results.csv (merged shards, the journal).
  void (*set)(EpisodeResult&, std::optional<double>);
};

/// Every metric, in results.csv's order.
const std::vector<MetricColumn>& metric_columns();

/// The metric's value for one episode, if it was measured and counts for it.
inline std::optional<double> metric_value(const MetricColumn& m, const EpisodeResult& e) {
  if (!e.ran()) return std::nullopt;
  if (m.reached_only && !e.reached()) return std::nullopt;
  return m.get(e);
}

}  // namespace lcform::experiments::detail
