// The paired tests of lcform compare against hand-computed values and
// against Debian's scipy (scipy.stats.wilcoxon and binomtest with their
// defaults): the exact McNemar test, the Wilcoxon signed-rank test in its
// exact and normal branches (ties, zeros, n around scipy's 50), the
// Hodges-Lehmann estimate and interval, and Holm's correction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "lcform/experiments/compare_stats.hpp"

using namespace lcform::experiments;
namespace fs = std::filesystem;

namespace {

/// Relative closeness, for p-values summed in a different order than numpy's.
void expect_close(double a, double b, double rel, const std::string& what) {
  EXPECT_LE(std::abs(a - b), rel * std::max(1e-300, std::max(std::abs(a), std::abs(b)))) << what << ": " << a << " vs " << b;
}

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

TEST(ComparePairedStats, McNemarOnHandComputedValues) {
  // 1 of 10 discordant pairs: 2 (C(10,0) + C(10,1)) / 2^10 = 22 / 1024.
  EXPECT_DOUBLE_EQ(mcnemar_exact(1, 9), 22.0 / 1024.0);
  EXPECT_DOUBLE_EQ(mcnemar_exact(9, 1), 22.0 / 1024.0);
  // 0 of 5: 2 / 32.
  EXPECT_DOUBLE_EQ(mcnemar_exact(0, 5), 2.0 / 32.0);
  // Balanced, and no discordant pair at all: no evidence, p = 1.
  EXPECT_DOUBLE_EQ(mcnemar_exact(4, 4), 1.0);
  EXPECT_DOUBLE_EQ(mcnemar_exact(0, 0), 1.0);
  // 3 of 12: 2 (1 + 12 + 66 + 220) / 4096 = 598 / 4096.
  EXPECT_DOUBLE_EQ(mcnemar_exact(3, 9), 598.0 / 4096.0);
  // Large n takes the log-gamma branch: symmetric and in (0, 1).
  const double p = binomial_two_sided_half(480, 1100);
  EXPECT_GT(p, 0.0);
  EXPECT_LT(p, 1e-4);
  EXPECT_DOUBLE_EQ(p, binomial_two_sided_half(620, 1100));
}

TEST(ComparePairedStats, SignedRankDistributionAndSmallExactTest) {
  // n = 4: subset sums of {1, 2, 3, 4}, counts 1 1 1 2 2 2 2 2 1 1 1 over 16.
  const std::vector<double> pmf = signed_rank_pmf(4);
  const double counts[] = {1, 1, 1, 2, 2, 2, 2, 2, 1, 1, 1};
  ASSERT_EQ(pmf.size(), 11u);
  for (std::size_t i = 0; i < pmf.size(); ++i) EXPECT_DOUBLE_EQ(pmf[i], counts[i] / 16.0);
  // d = 1, 2, 3, -4: R+ = 6, R- = 4, T = 4; p = 2 P(R+ >= 6) = 2 * 7 / 16.
  const SignedRankTest t = wilcoxon_signed_rank({1.0, 2.0, 3.0, -4.0});
  EXPECT_TRUE(t.exact);
  EXPECT_DOUBLE_EQ(*t.statistic, 4.0);
  EXPECT_DOUBLE_EQ(*t.p_value, 14.0 / 16.0);
  // All of one sign, n = 5: T = 0, p = 2 / 32.
  const SignedRankTest all = wilcoxon_signed_rank({0.5, 1.5, 2.5, 3.5, 4.5});
  EXPECT_DOUBLE_EQ(*all.statistic, 0.0);
  EXPECT_DOUBLE_EQ(*all.p_value, 2.0 / 32.0);
  // scipy's documented example (corn heights): T = 24, p = 0.041259765625.
  const SignedRankTest corn = wilcoxon_signed_rank({6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75});
  EXPECT_DOUBLE_EQ(*corn.statistic, 24.0);
  EXPECT_DOUBLE_EQ(*corn.p_value, 0.041259765625);
  // Nothing to test: no pairs, or every difference zero (scipy: nan / ValueError).
  EXPECT_FALSE(wilcoxon_signed_rank({}).p_value.has_value());
  EXPECT_FALSE(wilcoxon_signed_rank({0.0, 0.0}).p_value.has_value());
}

TEST(ComparePairedStats, NormalBranchWithZerosAndTiesByHand) {
  // A zero switches to the normal approximation on the non-zero ones:
  // d = 0, 1, 2, 2, -3: ranks 1, 2.5, 2.5, 4; R+ = 6, R- = 4, T = 4;
  // mean = 4 * 5 / 4 = 5, var = (4 * 5 * 9 - 0.5 * (2 * 3)) / 24 = 177 / 24.
  const SignedRankTest t = wilcoxon_signed_rank({0.0, 1.0, 2.0, 2.0, -3.0});
  EXPECT_FALSE(t.exact);
  EXPECT_EQ(t.n, 5);
  EXPECT_EQ(t.nonzero, 4);
  EXPECT_DOUBLE_EQ(*t.statistic, 4.0);
  const double z = (4.0 - 5.0) / std::sqrt(177.0 / 24.0);
  EXPECT_NEAR(*t.p_value, std::erfc(std::abs(z) / std::sqrt(2.0)), 1e-15);
}

TEST(ComparePairedStats, HodgesLehmannByHandAndPairwiseSumsByBruteForce) {
  // d = 1, 2, 3: Walsh averages 1, 1.5, 2, 2, 2.5, 3: estimate 2; too few pairs for 95%.
  const ShiftEstimate small = hodges_lehmann({3.0, 1.0, 2.0});
  EXPECT_DOUBLE_EQ(*small.hodges_lehmann, 2.0);
  EXPECT_DOUBLE_EQ(*small.median, 2.0);
  EXPECT_FALSE(small.interval.has_value());
  // n = 6: P(R+ <= 0) = 1/64 <= 0.025 < P(R+ <= 1): k = 1, the interval is [min, max] of the Walsh averages.
  const ShiftEstimate six = hodges_lehmann({-1.0, 4.0, 2.0, 7.0, 3.0, 10.0});
  ASSERT_TRUE(six.interval.has_value());
  EXPECT_DOUBLE_EQ(six.interval->low, -1.0);
  EXPECT_DOUBLE_EQ(six.interval->high, 10.0);
  // Against every pairwise sum, sorted, on random data with ties.
  std::mt19937_64 rng(42);
  for (int n : {1, 2, 7, 30, 61}) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(std::round(static_cast<double>(rng() % 2000) - 1000.0) / 8.0);
    std::sort(v.begin(), v.end());
    std::vector<double> sums;
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) sums.push_back(v[static_cast<std::size_t>(i)] + v[static_cast<std::size_t>(j)]);
    std::sort(sums.begin(), sums.end());
    for (std::size_t k = 1; k <= sums.size(); k += std::max<std::size_t>(1, sums.size() / 37))
      EXPECT_DOUBLE_EQ(kth_pairwise_sum(v, static_cast<std::int64_t>(k)), sums[k - 1]) << "n " << n << " k " << k;
    EXPECT_DOUBLE_EQ(kth_pairwise_sum(v, static_cast<std::int64_t>(sums.size())), sums.back());
  }
}

TEST(ComparePairedStats, HolmStepDownByHand) {
  // p = 0.01, 0.04, 0.03 (m = 3): sorted 0.01 * 3 = 0.03, 0.03 * 2 = 0.06, 0.04 * 1 -> max 0.06.
  const auto adjusted = holm({0.01, 0.04, std::nullopt, 0.03});
  EXPECT_DOUBLE_EQ(*adjusted[0], 0.03);
  EXPECT_DOUBLE_EQ(*adjusted[3], 0.06);
  EXPECT_DOUBLE_EQ(*adjusted[1], 0.06);
  EXPECT_FALSE(adjusted[2].has_value());
  // Capped at 1.
  const auto capped = holm({0.6, 0.7});
  EXPECT_DOUBLE_EQ(*capped[0], 1.0);
  EXPECT_DOUBLE_EQ(*capped[1], 1.0);
}

TEST(ComparePairedStats, AgreesWithScipy) {
  const fs::path python = "/usr/bin/python3";
  if (!fs::exists(python) || std::system("/usr/bin/python3 -c 'import scipy.stats' 2>/dev/null") != 0)
    GTEST_SKIP() << "Debian's python3-scipy is not installed (quickstart.sh installs it)";
  const fs::path dir = fs::path(LCFORM_BINARY_DIR) / "test-output" / "paired-stats-scipy";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Differences of every shape scipy's "auto" distinguishes: exact (n <= 50,
  // no zeros, with and without ties: R+ may be a half), normal (zeros; n > 50).
  std::mt19937_64 rng(2024);
  std::vector<std::vector<double>> cases;
  for (int n : {1, 2, 3, 5, 9, 14, 25, 49, 50, 51, 64, 120}) {
    for (int kind = 0; kind < 3; ++kind) {
      std::vector<double> d;
      for (int i = 0; i < n; ++i) {
        const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
        double v = (u - 0.4) * 3.0;
        if (kind == 1) v = std::round(v * 4.0) / 4.0;                 // ties (and some zeros)
        if (kind == 2) v = (i % 7 == 3) ? 0.0 : std::round(v * 10.0) / 10.0;  // explicit zeros
        d.push_back(v);
      }
      cases.push_back(d);
    }
  }
  std::vector<std::pair<int, int>> binomial = {{0, 1}, {1, 9}, {3, 17}, {12, 30}, {25, 25}, {40, 101}, {7, 0}};
  {
    std::ofstream in(dir / "cases.txt");
    for (const auto& d : cases) {
      for (std::size_t i = 0; i < d.size(); ++i) in << (i > 0 ? " " : "") << g17(d[i]);
      in << "\n";
    }
  }
  {
    std::ofstream py(dir / "scipy_values.py");
    py << "import sys, warnings\n"
          "import numpy as np\n"
          "from scipy import stats\n"
          "warnings.simplefilter('ignore')\n"
          "for line in open(sys.argv[1]):\n"
          "    d = np.array([float(x) for x in line.split()])\n"
          "    try:\n"
          "        r = stats.wilcoxon(d)\n"
          "        print('%r %r' % (float(r.statistic), float(r.pvalue)))\n"
          "    except ValueError:\n"
          "        print('nan nan')\n";
    for (const auto& [k, n] : binomial)
      py << "print('%r' % stats.binomtest(" << k << ", " << (k + n) << ", 0.5).pvalue)\n";
  }
  const std::string cmd = "/usr/bin/python3 " + (dir / "scipy_values.py").string() + " " + (dir / "cases.txt").string() +
                          " > " + (dir / "scipy.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream out(dir / "scipy.txt");
  int exact_cases = 0, normal_cases = 0;
  for (const auto& d : cases) {
    double statistic = 0.0, p = 0.0;
    std::string a, b;
    ASSERT_TRUE(out >> a >> b);
    const SignedRankTest t = wilcoxon_signed_rank(d);
    if (a == "nan") {
      EXPECT_FALSE(t.p_value.has_value());
      continue;
    }
    statistic = std::stod(a);
    p = std::stod(b);
    ASSERT_TRUE(t.p_value.has_value()) << "n " << d.size();
    EXPECT_DOUBLE_EQ(*t.statistic, statistic) << "n " << d.size();
    expect_close(*t.p_value, p, 1e-11, "wilcoxon p, n " + std::to_string(d.size()) + (t.exact ? " exact" : " normal"));
    (t.exact ? exact_cases : normal_cases) += 1;
  }
  EXPECT_GE(exact_cases, 10);
  EXPECT_GE(normal_cases, 10);
  for (const auto& [k, n] : binomial) {
    double p = 0.0;
    ASSERT_TRUE(out >> p);
    expect_close(mcnemar_exact(k, n), p, 1e-12, "binomtest " + std::to_string(k) + " of " + std::to_string(k + n));
  }
}
