// Statistics for the comparison report: the Wilson score interval of a
// success rate, quantiles, paired differences on identical seeds, and the
// paired tests a paper can cite: the exact McNemar test on success, the
// Wilcoxon signed-rank test on a metric (as scipy.stats.wilcoxon's defaults
// in Debian 12's scipy 1.10.1), the Hodges-Lehmann estimate with its
// distribution-free 95% interval, and Holm's step-down correction.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

namespace lcform::experiments {

struct Interval {
  double low = 0.0;
  double high = 0.0;
};

/// Wilson score interval of `successes` out of `trials` at the normal
/// quantile z (1.959964 for 95%); [0, 1] when trials is 0.
Interval wilson_interval(int successes, int trials, double z = 1.959963984540054);

/// The q-quantile (0..1) by linear interpolation between order statistics
/// (Hyndman & Fan type 7, numpy's default); nullopt for no values.
std::optional<double> quantile(std::vector<double> values, double q);

struct Quartiles {
  double q1 = 0.0;
  double median = 0.0;
  double q3 = 0.0;
  int n = 0;
};

/// Median and quartiles; nullopt for no values.
std::optional<Quartiles> quartiles(const std::vector<double>& values);

/// Paired comparison of two methods on the same seeds: a[i] and b[i] are one
/// seed's values (lower is better), missing where that method has none.
struct PairedDifference {
  int pairs = 0;                 // seeds where both have a value
  std::optional<double> median;  // median of a - b over those seeds
  int a_wins = 0;                // a lower
  int b_wins = 0;                // b lower
  int ties = 0;
};

PairedDifference paired_difference(const std::vector<std::optional<double>>& a,
                                   const std::vector<std::optional<double>>& b);

/// Two-sided exact binomial test of k successes in n trials at p = 1/2:
/// min(1, 2 P(X <= min(k, n - k))); 1 for n = 0 (scipy's binomtest refuses
/// n = 0; with no trials there is no evidence). As scipy.stats.binomtest,
/// whose two-sided p at 1/2 is this sum.
double binomial_two_sided_half(int k, int n);

/// The exact McNemar test on paired successes: the binomial test of the
/// discordant pairs, `a_only` (A succeeded, B did not) out of a_only + b_only.
double mcnemar_exact(int a_only, int b_only);

/// Probabilities of the signed-rank sum R+ = 0 .. n (n + 1) / 2 under the
/// null hypothesis, for n distinct non-zero differences (scipy's
/// _get_wilcoxon_distr, the same recursion).
std::vector<double> signed_rank_pmf(int n);

/// The Wilcoxon signed-rank test of paired differences d = a - b, two-sided,
/// with scipy.stats.wilcoxon's defaults (zero_method "wilcox", no continuity
/// correction, method "auto"): exact when n <= 50 and no difference is zero
/// (R+ truncated to an integer when ties make it a half, as scipy does),
/// else the normal approximation on the non-zero differences with the tie
/// correction of the variance. Statistic T = min(R+, R-).
struct SignedRankTest {
  int n = 0;                          // differences given (zeros included)
  int nonzero = 0;
  std::optional<double> statistic;    // T; absent for n = 0 or all zero (scipy: nan / ValueError)
  std::optional<double> p_value;
  bool exact = false;                 // exact null distribution (else normal approximation)
};
SignedRankTest wilcoxon_signed_rank(const std::vector<double>& d);

/// The median of paired differences and the Hodges-Lehmann estimate (the
/// median of the n (n + 1) / 2 Walsh averages (d_i + d_j) / 2, i <= j) with its
/// distribution-free interval [W_(k), W_(N + 1 - k)], k the largest with
/// P(R+ <= k - 1) <= (1 - level) / 2 under the signed-rank null (exact for
/// n <= 50, normal approximation above): the interval that inverts the
/// signed-rank test. No interval when n is too small for the level (n <= 5 at 95%).
struct ShiftEstimate {
  std::optional<double> median;
  std::optional<double> hodges_lehmann;
  std::optional<Interval> interval;
};
ShiftEstimate hodges_lehmann(const std::vector<double>& d, double level = 0.95);

/// The k-th smallest (1-based) of the pairwise sums d_i + d_j, i <= j, of
/// sorted values, in O(n) memory (bisection over the values, counting by two
/// pointers).
double kth_pairwise_sum(const std::vector<double>& sorted, std::int64_t k);

/// Holm's step-down adjusted p-values of one family of tests: p-values sorted
/// ascending p_(1) <= ... <= p_(m) get max over j <= i of (m - j + 1) p_(j),
/// capped at 1; absent entries are left out of m and stay absent.
std::vector<std::optional<double>> holm(const std::vector<std::optional<double>>& p);

}  // namespace lcform::experiments
