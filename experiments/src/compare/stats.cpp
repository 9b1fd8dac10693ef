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

namespace lcform::experiments {

namespace {

constexpr double kLn2 = 0.69314718055994530942;

/// The standard normal quantile, by bisection on its tail (only called a few times).
double normal_quantile(double p) {
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double binomial_two_sided_half(int k, int n) {
  if (n <= 0) return 1.0;
  const int m = std::min(k, n - k);
  double cdf = 0.0;
  if (n <= 1000) {
    // pmf(0) = 2^-n, pmf(i + 1) = pmf(i) (n - i) / (i + 1): exact to a few ulps.
    double pmf = std::ldexp(1.0, -n);
    for (int i = 0; i <= m; ++i) {
      cdf += pmf;
      pmf *= static_cast<double>(n - i) / static_cast<double>(i + 1);
    }
  } else {
    for (int i = 0; i <= m; ++i)
      cdf += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * kLn2);
  }
  return std::min(1.0, 2.0 * cdf);
}

double mcnemar_exact(int a_only, int b_only) { return binomial_two_sided_half(a_only, a_only + b_only); }

std::vector<double> signed_rank_pmf(int n) {
  std::vector<double> c = {1.0};
  for (int k = 1; k <= n; ++k) {
    const std::vector<double> prev = std::move(c);
    c.assign(static_cast<std::size_t>(k) * static_cast<std::size_t>(k + 1) / 2 + 1, 0.0);
    const std::size_t m = prev.size();
    for (std::size_t i = 0; i < m; ++i) c[i] = prev[i] * 0.5;
    for (std::size_t i = 0; i < m; ++i) c[c.size() - m + i] += prev[i] * 0.5;
  }
  return c;
}

SignedRankTest wilcoxon_signed_rank(const std::vector<double>& d) {
  SignedRankTest t;
  t.n = static_cast<int>(d.size());
  std::vector<double> x;
  for (const double v : d)
    if (v != 0.0) x.push_back(v);
  t.nonzero = static_cast<int>(x.size());
  if (t.n == 0 || t.nonzero == 0) return t;  // scipy: nan for no data, ValueError for all zeros
  // scipy's "auto": exact for n <= 50 (zeros counted in n) unless there are zeros.
  t.exact = t.n <= 50 && t.nonzero == t.n;
  const std::size_t count = x.size();
  // Average ranks of |x| (scipy.stats.rankdata, method "average").
  std::vector<std::size_t> order(count);
  for (std::size_t i = 0; i < count; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return std::abs(x[a]) < std::abs(x[b]); });
  std::vector<double> rank(count);
  std::vector<std::size_t> tie_sizes;
  for (std::size_t i = 0; i < count;) {
    std::size_t j = i;
    while (j + 1 < count && std::abs(x[order[j + 1]]) == std::abs(x[order[i]])) ++j;
    const double average = 0.5 * static_cast<double>(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = average;
    if (j > i) tie_sizes.push_back(j - i + 1);
    i = j + 1;
  }
  double r_plus = 0.0, r_minus = 0.0;
  for (std::size_t i = 0; i < count; ++i) (x[i] > 0.0 ? r_plus : r_minus) += rank[i];
  const double statistic = std::min(r_plus, r_minus);
  t.statistic = statistic;
  if (t.exact) {
    const std::vector<double> pmf = signed_rank_pmf(static_cast<int>(count));
    const auto r = static_cast<std::size_t>(r_plus);  // scipy: int(r_plus), a half truncated
    if (r == (pmf.size() - 1) / 2) {
      t.p_value = 1.0;
    } else {
      double less = 0.0, greater = 0.0;
      for (std::size_t i = 0; i <= r && i < pmf.size(); ++i) less += pmf[i];
      for (std::size_t i = r; i < pmf.size(); ++i) greater += pmf[i];
      t.p_value = std::clamp(2.0 * std::min(less, greater), 0.0, 1.0);
    }
  } else {
    const double n = static_cast<double>(count);
    const double mean = n * (n + 1.0) * 0.25;
    double se = n * (n + 1.0) * (2.0 * n + 1.0);
    for (const std::size_t size : tie_sizes) {
      const double r = static_cast<double>(size);
      se -= 0.5 * (r * (r * r - 1.0));
    }
    se = std::sqrt(se / 24.0);
    const double z = (statistic - mean) / se;
    t.p_value = std::erfc(std::abs(z) / std::sqrt(2.0));  // 2 * norm.sf(|z|)
  }
  return t;
}

double kth_pairwise_sum(const std::vector<double>& s, std::int64_t k) {
  const std::size_t n = s.size();
  auto count_le = [&](double v) {
    std::int64_t c = 0;
    std::size_t j = n;  // one past the largest j with s[i] + s[j] <= v
    for (std::size_t i = 0; i < n; ++i) {
      while (j > i && s[i] + s[j - 1] > v) --j;
      if (j <= i) break;
      c += static_cast<std::int64_t>(j - i);
    }
    return c;
  };
  double lo = s.front() + s.front();
  double hi = s.back() + s.back();
  if (count_le(lo) >= k) return lo;
  // count_le(lo) < k <= count_le(hi); sums are doubles, so when no double
  // lies strictly between lo and hi the k-th sum is hi.
  for (int iteration = 0; iteration < 4096; ++iteration) {
    const double mid = lo + 0.5 * (hi - lo);
    if (!(mid > lo && mid < hi)) break;
    if (count_le(mid) >= k) hi = mid;
    else lo = mid;
  }
  return hi;
}

ShiftEstimate hodges_lehmann(const std::vector<double>& d, double level) {
  ShiftEstimate e;
  if (d.empty()) return e;
  e.median = quantile(d, 0.5);
  std::vector<double> s = d;
  std::sort(s.begin(), s.end());
  const auto n = static_cast<std::int64_t>(s.size());
  const std::int64_t walsh = n * (n + 1) / 2;
  if (walsh % 2 == 1) {
    e.hodges_lehmann = 0.5 * kth_pairwise_sum(s, (walsh + 1) / 2);
  } else {
    e.hodges_lehmann = 0.25 * (kth_pairwise_sum(s, walsh / 2) + kth_pairwise_sum(s, walsh / 2 + 1));
  }
  const double tail = 0.5 * (1.0 - level);
  std::int64_t k = 0;  // the largest k with P(R+ <= k - 1) <= tail
  if (n <= 50) {
    const std::vector<double> pmf = signed_rank_pmf(static_cast<int>(n));
    double cdf = 0.0;  // P(R+ <= k - 1)
    for (std::size_t r = 0; r < pmf.size(); ++r) {
      cdf += pmf[r];
      if (cdf > tail) break;
      k = static_cast<std::int64_t>(r) + 1;
    }
  } else {
    const double nn = static_cast<double>(n);
    k = static_cast<std::int64_t>(std::floor(nn * (nn + 1.0) / 4.0 -
                                             normal_quantile(1.0 - tail) * std::sqrt(nn * (nn + 1.0) * (2.0 * nn + 1.0) / 24.0)));
  }
  if (k >= 1 && k <= walsh / 2)
    e.interval = Interval{0.5 * kth_pairwise_sum(s, k), 0.5 * kth_pairwise_sum(s, walsh + 1 - k)};
  return e;
}

std::vector<std::optional<double>> holm(const std::vector<std::optional<double>>& p) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p[i]) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return *p[a] < *p[b]; });
  std::vector<std::optional<double>> adjusted(p.size());
  const double m = static_cast<double>(order.size());
  double running = 0.0;
  for (std::size_t j = 0; j < order.size(); ++j) {
    running = std::max(running, std::min(1.0, (m - static_cast<double>(j)) * *p[order[j]]));
    adjusted[order[j]] = running;
  }
  return adjusted;
}

}  // namespace lcform::experiments
