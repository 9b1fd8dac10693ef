#include "lcform/experiments/compare_stats.hpp"

#include <algorithm>
#include <cmath>

namespace lcform::experiments {

Interval wilson_interval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z / (1.0 + z2 / n) * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::optional<double> quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

std::optional<Quartiles> quartiles(const std::vector<double>& values) {
  if (values.empty()) return std::nullopt;
  return Quartiles{*quantile(values, 0.25), *quantile(values, 0.5), *quantile(values, 0.75),
                   static_cast<int>(values.size())};
}

PairedDifference paired_difference(const std::vector<std::optional<double>>& a,
                                   const std::vector<std::optional<double>>& b) {
  PairedDifference d;
  std::vector<double> diffs;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (!a[i] || !b[i]) continue;
    const double diff = *a[i] - *b[i];
    diffs.push_back(diff);
    if (diff < 0.0) ++d.a_wins;
    else if (diff > 0.0) ++d.b_wins;
    else ++d.ties;
  }
  d.pairs = static_cast<int>(diffs.size());
  d.median = quantile(diffs, 0.5);
  return d;
}

}  // namespace lcform::experiments
