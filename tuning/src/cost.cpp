// The residual layout of a scenario's cost (cost.hpp).
#include "lcform/tuning/cost.hpp"

#include <cmath>

namespace lcform::tuning {

ResidualLayout make_layout(const Scenario& scenario, const CostWeights& weights, std::size_t constraints,
                           std::int64_t steps) {
  ResidualLayout layout;
  const int n = static_cast<int>(scenario.robots.size());
  int limits_per_step = 0;
  for (const RobotSpec& r : scenario.robots) {
    const std::array<bool, 3> used = {std::isfinite(r.limits.wheel_speed_max), std::isfinite(r.limits.v_max),
                                      std::isfinite(r.limits.omega_max)};
    layout.limit_used.push_back(used);
    for (bool u : used) limits_per_step += u ? 1 : 0;
  }
  auto per_step = [&](CostTerm t) {
    switch (t) {
      case CostTerm::tracking: return 2;
      case CostTerm::formation: return static_cast<int>(constraints);
      case CostTerm::effort: return 2 * n;
      case CostTerm::limit_violation: return limits_per_step;
      case CostTerm::clearance_barrier: return n * static_cast<int>(scenario.world.obstacles.size());
      case CostTerm::trajectory_fit: return 2 * n;
      case CostTerm::time_to_target: return 0;
    }
    return 0;
  };
  for (int t = 0; t < kNumCostTerms; ++t) {
    const CostTerm term = static_cast<CostTerm>(t);
    if (!(weights.weight(term) > 0.0)) continue;
    ResidualLayout::Block b;
    b.term = term;
    b.offset = layout.total;
    b.per_step = per_step(term);
    if (term == CostTerm::time_to_target) {
      if (!scenario.world.target) continue;
      b.count = 1;
    } else {
      if (b.per_step == 0) continue;
      b.count = b.per_step * static_cast<int>(steps);
    }
    layout.total += b.count;
    layout.blocks.push_back(b);
  }
  return layout;
}

}  // namespace lcform::tuning
