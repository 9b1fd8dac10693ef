// Shared by the consensus tests (test_consensus.cpp, test_consensus_schedule.cpp):
// how much of a ring's formation error lies in one mode of its Laplacian.
#pragma once

#include <cmath>
#include <vector>

#include "lcform/core/types.hpp"

namespace lcform::ring_test {

/// Amplitude of mode m (1 .. N/2) of the cycle graph C_N's Laplacian
/// (eigenvalue 2 - 2 cos(2 pi m / N)) in the errors `e` (p_i - p_d,i, i =
/// 0..N-1; any type with .x and .y), less their mean: the length of the
/// projections on its eigenvectors cos(2 pi m i / N) and sin(2 pi m i / N).
template <class P>
double ring_mode_amplitude(const std::vector<P>& e, int m) {
  const int n = static_cast<int>(e.size());
  double mx = 0.0, my = 0.0;
  for (const P& p : e) {
    mx += p.x / n;
    my += p.y / n;
  }
  double sum = 0.0;
  for (const bool use_sin : {false, true}) {
    double cx = 0.0, cy = 0.0;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * kPi * m * i / n;
      const double w = use_sin ? std::sin(a) : std::cos(a);
      cx += w * (e[static_cast<std::size_t>(i)].x - mx);
      cy += w * (e[static_cast<std::size_t>(i)].y - my);
    }
    sum += cx * cx + cy * cy;
  }
  return std::sqrt(sum);
}

}  // namespace lcform::ring_test
