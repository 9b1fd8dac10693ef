// The paired tests (paired_tests.hpp) and stats.csv.
#include "paired_tests.hpp"

#include <sstream>

#include "format.hpp"

namespace lcform::experiments {

namespace detail {

std::vector<const EpisodeResult*> episode_cell(const SuiteResults& r, int method, int family, int seeds) {
  std::vector<const EpisodeResult*> out(static_cast<std::size_t>(seeds), nullptr);
  for (const EpisodeResult& e : r.episodes)
    if (e.method == method && e.family == family && e.seed_index >= 0 && e.seed_index < seeds)
      out[static_cast<std::size_t>(e.seed_index)] = &e;
  return out;
}

namespace {

PairedTestRow mcnemar_row(int family, int a, int b, const std::vector<const EpisodeResult*>& ea,
                          const std::vector<const EpisodeResult*>& eb) {
  PairedTestRow row;
  row.family = family;
  row.method_a = a;
  row.method_b = b;
  for (std::size_t k = 0; k < ea.size(); ++k) {
    const EpisodeResult* x = ea[k];
    const EpisodeResult* y = eb[k];
    if (x == nullptr || y == nullptr || x->world_invalid || y->world_invalid) continue;
    ++row.n;
    const bool xr = x->reached(), yr = y->reached();
    if (xr && !yr) ++row.positive;
    else if (yr && !xr) ++row.negative;
    else ++row.zero;
  }
  row.statistic = static_cast<double>(row.positive);
  row.p_value = mcnemar_exact(row.positive, row.negative);
  return row;
}

PairedTestRow wilcoxon_row(int family, const MetricColumn& m, int a, int b, const std::vector<const EpisodeResult*>& ea,
                           const std::vector<const EpisodeResult*>& eb) {
  PairedTestRow row;
  row.family = family;
  row.column = &m;
  row.method_a = a;
  row.method_b = b;
  std::vector<double> d;
  for (std::size_t k = 0; k < ea.size(); ++k) {
    if (ea[k] == nullptr || eb[k] == nullptr) continue;
    const auto x = metric_value(m, *ea[k]);
    const auto y = metric_value(m, *eb[k]);
    if (!x || !y) continue;
    d.push_back(*x - *y);
    if (d.back() > 0.0) ++row.positive;
    else if (d.back() < 0.0) ++row.negative;
    else ++row.zero;
  }
  row.n = static_cast<int>(d.size());
  const SignedRankTest t = wilcoxon_signed_rank(d);
  row.statistic = t.statistic;
  row.p_value = t.p_value;
  row.exact = t.exact;
  row.shift = hodges_lehmann(d);
  return row;
}

}  // namespace

std::vector<PairedTestRow> paired_tests(const Suite& suite, const SuiteResults& results) {
  std::vector<PairedTestRow> rows;
  const int methods = static_cast<int>(suite.methods.size());
  std::vector<const MetricColumn*> metrics = {nullptr};
  for (const MetricColumn& m : metric_columns())
    if (!m.timing) metrics.push_back(&m);
  for (int j = 0; j < static_cast<int>(suite.families.size()); ++j) {
    const int seeds = suite.families[static_cast<std::size_t>(j)].seeds;
    std::vector<std::vector<const EpisodeResult*>> cells;
    for (int i = 0; i < methods; ++i) cells.push_back(episode_cell(results, i, j, seeds));
    for (const MetricColumn* m : metrics) {
      const std::size_t first = rows.size();
      for (int a = 0; a < methods; ++a) {
        for (int b = a + 1; b < methods; ++b) {
          const auto& ea = cells[static_cast<std::size_t>(a)];
          const auto& eb = cells[static_cast<std::size_t>(b)];
          rows.push_back(m == nullptr ? mcnemar_row(j, a, b, ea, eb) : wilcoxon_row(j, *m, a, b, ea, eb));
        }
      }
      // Holm within this family and metric, over its method pairs.
      std::vector<std::optional<double>> p;
      for (std::size_t r = first; r < rows.size(); ++r) p.push_back(rows[r].p_value);
      const std::vector<std::optional<double>> adjusted = holm(p);
      for (std::size_t r = first; r < rows.size(); ++r) rows[r].p_holm = adjusted[r - first];
    }
  }
  return rows;
}

}  // namespace detail

std::string stats_csv(const Suite& suite, const SuiteResults& results) {
  using detail::num;
  std::ostringstream out;
  out << "family,metric,method_a,method_b,n,test,statistic,p_value,p_holm,p_method,positive,negative,zero,"
         "median_difference,hodges_lehmann,ci95_low,ci95_high\n";
  for (const detail::PairedTestRow& r : detail::paired_tests(suite, results)) {
    const bool wilcoxon = r.column != nullptr;
    out << suite.families[static_cast<std::size_t>(r.family)].name << ',' << r.metric() << ','
        << suite.methods[static_cast<std::size_t>(r.method_a)].name << ','
        << suite.methods[static_cast<std::size_t>(r.method_b)].name << ',' << r.n << ',' << r.test() << ','
        << num(r.statistic) << ',' << num(r.p_value) << ',' << num(r.p_holm) << ','
        << (r.p_value ? (r.exact ? "exact" : "normal") : "") << ',' << r.positive << ',' << r.negative << ','
        << r.zero << ',' << (wilcoxon ? num(r.shift.median) : "") << ',' << (wilcoxon ? num(r.shift.hodges_lehmann) : "")
        << ',' << (r.shift.interval ? num(r.shift.interval->low) : "") << ','
        << (r.shift.interval ? num(r.shift.interval->high) : "") << '\n';
  }
  return out.str();
}

}  // namespace lcform::experiments
