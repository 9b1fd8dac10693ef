// The tuner's templated rollout: with T = double it reproduces
// lcform::Simulator's trajectory of the paper scenario (same arithmetic, so
// the tuner optimises what the simulator runs), and with T = ceres::Jet its
// derivatives of the cost with respect to the seven gains match central
// differences.
#include <gtest/gtest.h>

#include <cmath>

#include "lcform/core/scenario_io.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/experiments/strategies.hpp"
#include "lcform/tuning/rollout.hpp"

namespace lcform::tuning {
namespace {

const std::string kPaper = std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/paper.yaml";

RolloutModel model_of(const Scenario& s, const CostWeights& w, double tail) {
  const StrategyRegistry& reg = experiments::strategies();
  const PrecomputedReference probe = precompute_reference(s, reg, -1);
  EXPECT_TRUE(probe.ok) << probe.message;
  return build_rollout_model(s, reg, w, horizon_steps(s, probe, tail));
}

TEST(TuningRollout, DoubleRolloutReproducesTheSimulatorOnThePaperScenario) {
  const StrategyRegistry& reg = experiments::strategies();
  const Scenario s = load_scenario_file(kPaper, reg);
  const RolloutModel m = model_of(s, CostWeights{}, 3.0);
  ASSERT_TRUE(m.templated);
  std::vector<double> r(static_cast<std::size_t>(m.layout.total));
  std::vector<Pose> traj;
  simulate_rollout(m, gains_from_model<double>(m), r.data(), &traj);

  Simulator sim(s, reg);
  const std::size_t n = s.robots.size();
  double worst = 0.0;
  std::int64_t compared = 0;
  for (std::int64_t k = 0; k <= m.steps; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const Pose& a = sim.poses()[i];
      const Pose& b = traj[static_cast<std::size_t>(k) * n + i];
      worst = std::max({worst, std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(wrap_angle(a.theta - b.theta))});
    }
    ++compared;
    sim.compute_commands();
    if (sim.status() != RunStatus::running) break;  // the simulator stops at arrival; the rollout runs on
    sim.integrate();
  }
  EXPECT_GT(compared, 3000);  // the whole run up to the arrival (about 33 s at dt = 0.01 s)
  EXPECT_LE(worst, 1e-12) << "largest pose difference over " << compared << " steps";
}

TEST(TuningRollout, JetDerivativesMatchCentralDifferences) {
  const StrategyRegistry& reg = experiments::strategies();
  LoadOptions o;
  // A short run with robot 2 started off its set-points, so every gain acts.
  o.overrides = {parse_override("simulation.duration=6"), parse_override("robots[1].pose=[-0.32,0.12,0.25]"),
                 parse_override("robots[0].pose_deg=[0,0,20]")};
  const Scenario s = load_scenario_file(kPaper, reg, o);
  CostWeights w;
  w.tracking = 1.0;
  w.formation = 1.0;
  w.effort = 0.01;
  w.limit_violation = 1.0;
  w.clearance_barrier = 1.0;
  w.safety_distance = 3.0;  // active from the start: the barrier's derivative is tested too
  w.time_to_target = 1e-4;
  const RolloutModel m = model_of(s, w, 0.0);
  ASSERT_EQ(m.followers.size(), 2u);
  const std::vector<GainTarget> gains = {{-1, 0}, {-1, 1}, {-1, 2}, {0, 0}, {0, 1}, {1, 0}, {1, 1}};
  std::vector<double> x;
  for (const GainTarget& t : gains) x.push_back(gain_value(m, t));

  auto cost = [&](const std::vector<double>& v) {
    RolloutGains<double> g = gains_from_model<double>(m);
    for (std::size_t i = 0; i < gains.size(); ++i) set_gain(g, m, gains[i], v[i]);
    std::vector<double> r(static_cast<std::size_t>(m.layout.total));
    simulate_rollout(m, g, r.data());
    double c = 0.0;
    for (double e : r) c += e * e;
    return c;
  };
  using Jet = ceres::Jet<double, 7>;
  RolloutGains<Jet> gj = gains_from_model<Jet>(m);
  for (std::size_t i = 0; i < gains.size(); ++i) set_gain(gj, m, gains[i], Jet(x[i], static_cast<int>(i)));
  std::vector<Jet> rj(static_cast<std::size_t>(m.layout.total));
  simulate_rollout(m, gj, rj.data());
  Jet cj(0.0);
  for (const Jet& e : rj) cj += e * e;
  EXPECT_NEAR(cj.a, cost(x), 1e-12 * cost(x));  // the same value on both scalars

  for (std::size_t i = 0; i < gains.size(); ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
    std::vector<double> xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    const double fd = (cost(xp) - cost(xm)) / (2.0 * h);
    EXPECT_NEAR(cj.v[static_cast<int>(i)], fd, 1e-5 * std::max(std::abs(fd), 1e-3 * cj.v.norm()))
        << "gain " << i << ": automatic " << cj.v[static_cast<int>(i)] << ", central difference " << fd;
  }
}

}  // namespace
}  // namespace lcform::tuning
