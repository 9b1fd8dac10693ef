// Small statistics for the comparison report: the Wilson score interval of a
// success rate, quantiles, and paired differences on identical seeds.
#pragma once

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

}  // namespace lcform::experiments
