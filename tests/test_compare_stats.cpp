// Statistics of the comparison report: Wilson intervals on known values,
// quantiles as numpy's default, paired differences.
#include <gtest/gtest.h>

#include "lcform/experiments/compare_stats.hpp"

using namespace lcform::experiments;

TEST(CompareStats, WilsonIntervalOnKnownValues) {
  // 8 of 10: the textbook example, [0.4902, 0.9433].
  const Interval a = wilson_interval(8, 10);
  EXPECT_NEAR(a.low, 0.4902, 5e-4);
  EXPECT_NEAR(a.high, 0.9433, 5e-4);
  // 0 of 10 and 10 of 10 stay inside [0, 1] and are mirror images.
  const Interval none = wilson_interval(0, 10);
  const Interval all = wilson_interval(10, 10);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.2775, 5e-4);
  EXPECT_NEAR(all.low, 1.0 - none.high, 1e-12);
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  // 50 of 50 (a full baseline cell).
  EXPECT_NEAR(wilson_interval(50, 50).low, 0.9287, 5e-4);
  // No trials: no information.
  EXPECT_DOUBLE_EQ(wilson_interval(0, 0).low, 0.0);
  EXPECT_DOUBLE_EQ(wilson_interval(0, 0).high, 1.0);
}

TEST(CompareStats, QuantilesInterpolateLikeNumpy) {
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};  // unsorted on purpose
  EXPECT_DOUBLE_EQ(*quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(*quantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(*quantile(v, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(*quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(*quantile(v, 1.0), 4.0);
  EXPECT_FALSE(quantile({}, 0.5).has_value());
  const auto q = quartiles({7.0});
  ASSERT_TRUE(q.has_value());
  EXPECT_EQ(q->n, 1);
  EXPECT_DOUBLE_EQ(q->median, 7.0);
}

TEST(CompareStats, PairedDifferencesUseOnlySeedsBothHave) {
  const std::vector<std::optional<double>> a = {1.0, 5.0, std::nullopt, 2.0, 3.0};
  const std::vector<std::optional<double>> b = {2.0, 4.0, 1.0, std::nullopt, 3.0};
  const PairedDifference d = paired_difference(a, b);
  EXPECT_EQ(d.pairs, 3);  // seeds 0, 1 and 4
  EXPECT_EQ(d.a_wins, 1);
  EXPECT_EQ(d.b_wins, 1);
  EXPECT_EQ(d.ties, 1);
  ASSERT_TRUE(d.median.has_value());
  EXPECT_DOUBLE_EQ(*d.median, 0.0);  // differences -1, 1, 0
}
