// Property tests over random valid scenarios (a fixed seed): random starts,
// obstacles, gains within their ranges, topologies (presets and graphs of
// 1-6 robots), with and without faults. Every run ends with a status other
// than running and no recorded number or summary figure is NaN. And the
// formation laws' commands are finite at and near every singular geometry
// (l -> 0, collinear or coincident leaders, a tiny head offset d).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>

#include "lcform/core/scenario_io.hpp"
#include "lcform/experiments/run.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform {
namespace {

struct Gen {
  std::mt19937_64 rng;
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }
  bool coin(double p = 0.5) { return uniform(0.0, 1.0) < p; }
};

/// A random scenario as YAML text (it may be rejected by the loader: the caller draws again).
std::string random_scenario(Gen& g, int index) {
  std::ostringstream s;
  s.precision(17);
  const int n = g.integer(1, 6);
  s << "name: prop" << index << "\nseed: " << g.integer(1, 1000000) << "\n";
  s << "simulation: {dt: " << (g.coin() ? 0.01 : 0.02) << ", duration: " << g.uniform(5.0, 20.0)
    << ", integrator: " << (g.coin() ? "rk4" : "exact") << ", stop_on_collision: " << (g.coin(0.3) ? "true" : "false")
    << "}\n";
  const double tx = g.uniform(2.0, 6.0), ty = g.uniform(-2.0, 2.0);
  s << "world:\n  target: [" << tx << ", " << ty << "]\n  obstacles:\n";
  const int obstacles = g.integer(0, 3);
  if (obstacles == 0) s << "    []\n";
  for (int o = 0; o < obstacles; ++o) {
    const double f = g.uniform(0.3, 0.8);
    s << "    - {type: circle, center: [" << f * tx + g.uniform(-0.5, 0.5) << ", " << f * ty + g.uniform(-0.5, 0.5)
      << "], radius: " << g.uniform(0.1, 0.4) << "}\n";
  }
  if (g.coin()) s << "robot_defaults: {limits: {v_max: 0.5, omega_max: 4.0, accel_max: 2.0, wheel_speed_max: 0.6}}\n";
  s << "robots:\n";
  s << "  - {name: r1, pose: [0, 0, " << g.uniform(-kPi, kPi) << "]}\n";
  const bool preset = n == 3 && g.coin(0.4);
  for (int i = 1; i < n; ++i) {
    if (preset || g.coin(0.4))
      s << "  - {name: r" << i + 1 << ", pose: setpoints}\n";
    else
      s << "  - {name: r" << i + 1 << ", pose: [" << g.uniform(-1.2, 0.2) << ", " << g.uniform(-1.0, 1.0) << ", "
        << g.uniform(-kPi, kPi) << "]}\n";
  }
  s << "leader:\n";
  if (g.coin())
    s << "  reference: {type: limit_cycle, r_v: " << g.uniform(0.5, 1.5) << ", speed: " << g.uniform(0.05, 0.3) << "}\n";
  else
    s << "  reference: {type: line, speed: " << g.uniform(0.05, 0.3) << "}\n";
  s << "  tracking: {type: kanayama, k1: " << g.uniform(0.5, 5.0) << ", k2: " << g.uniform(5.0, 50.0)
    << ", k3: " << g.uniform(2.0, 20.0) << "}\n";
  if (n > 1) {
    s << "formation:\n";
    if (preset) {
      const char* presets[] = {"SB12C_SB13C", "SB12C_SB23C", "SB12C_SB13SB23C"};
      const int p = g.integer(0, 2);
      s << "  preset: " << presets[p] << "\n  l12: 0.2\n  psi12_deg: 240\n  k_l: " << g.uniform(0.5, 4.0)
        << "\n  k_psi: " << g.uniform(0.5, 4.0) << "\n";
      if (p == 0) s << "  l13: 0.25\n  psi13_deg: 120\n";
      if (p == 1) s << "  l23: 0.25\n  psi23_deg: 180\n";
      if (p == 2) s << "  l13: 0.2\n  l23: 0.2\n";
    } else {
      s << "  followers:\n";
      for (int i = 1; i < n; ++i) {
        s << "    - {robot: r" << i + 1;
        if (i >= 2 && g.coin(0.3)) {
          const int a = g.integer(0, i - 1);
          int b = g.integer(0, i - 2);
          if (b >= a) ++b;
          const double l = g.uniform(0.2, 0.4);
          s << ", leaders: [r" << a + 1 << ", r" << b + 1 << "], law: {type: separation_separation, l_a: " << l
            << ", l_b: " << l << "}}\n";
        } else {
          s << ", leaders: [r" << g.integer(1, i) << "], law: {type: separation_bearing, l: " << g.uniform(0.2, 0.4)
            << ", psi_deg: " << g.uniform(120.0, 240.0) << ", k_l: " << g.uniform(0.5, 4.0)
            << ", k_psi: " << g.uniform(0.5, 4.0) << "}}\n";
        }
      }
    }
  }
  if (g.coin()) {
    s << "faults:\n  sensing: {pose_noise_std: [" << g.uniform(0, 0.01) << ", " << g.uniform(0, 0.01) << ", "
      << g.uniform(0, 0.02) << "], rate: " << (g.coin() ? 0 : 10) << ", latency: " << g.uniform(0, 0.1)
      << ", drop_probability: " << g.uniform(0, 0.3) << "}\n";
    s << "  actuation: {dead_band: " << g.uniform(0, 0.01) << ", delay: " << g.uniform(0, 0.05) << "}\n";
    s << "  communication: {latency: " << g.uniform(0, 0.1) << ", drop_probability: " << g.uniform(0, 0.5)
      << ", on_loss: " << (g.coin() ? "hold" : "estimate") << "}\n";
    if (n > 1) s << "  dropouts: [{robot: r" << g.integer(2, n) << ", time: " << g.uniform(0, 10) << ", mode: "
                 << (g.coin() ? "stop" : "leave") << "}]\n";
  }
  return s.str();
}

bool finite(const Pose& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }
bool finite(const Twist& u) { return std::isfinite(u.v) && std::isfinite(u.omega); }
/// Not NaN (an infinite clearance means nothing to clear).
bool not_nan(double v) { return !std::isnan(v); }

TEST(Properties, RandomScenariosEndWithAStatusAndNoNaN) {
  Gen g{std::mt19937_64(20240611)};
  int runs = 0, rejected = 0, with_faults = 0, diverged = 0;
  std::map<RunStatus, int> statuses;
  while (runs < 50) {
    const std::string text = random_scenario(g, runs);
    Scenario sc;
    try {
      sc = load_scenario_text(text, "random.yaml", experiments::strategies());
    } catch (const ScenarioError&) {
      ++rejected;  // e.g. a random start overlapping an obstacle: draw again
      ASSERT_LT(rejected, 2000);
      continue;
    }
    ++runs;
    with_faults += !sc.faults.empty() ? 1 : 0;
    const experiments::RunResult run = experiments::simulate(sc, experiments::strategies());
    const RunSummary& s = run.summary;
    SCOPED_TRACE(text);
    EXPECT_NE(s.status, RunStatus::running);
    ++statuses[s.status];
    // invalid only as a run that left the physical envelope (divergence.hpp),
    // never one that went non-finite: that is caught a step earlier.
    if (s.status == RunStatus::invalid) {
      ++diverged;
      EXPECT_EQ(s.reason.rfind("diverged: ", 0), 0u) << s.reason;
      EXPECT_EQ(s.reason.find("non-finite"), std::string::npos) << s.reason;
    }
    for (const RobotRow& row : run.recorder->robots()) {
      ASSERT_TRUE(finite(row.frame.pose) && finite(row.frame.sensed)) << row.t;
      ASSERT_TRUE(finite(row.frame.command) && finite(row.frame.applied) && finite(row.frame.limited)) << row.t;
      ASSERT_TRUE(std::isfinite(row.frame.wheels.left) && std::isfinite(row.frame.wheels.right));
      ASSERT_TRUE(not_nan(row.frame.safety.obstacle_clearance) && not_nan(row.frame.safety.robot_clearance));
    }
    for (const LeaderRow& row : run.recorder->leader()) {
      ASSERT_TRUE(finite(row.frame.reference.pose) && std::isfinite(row.frame.reference.v) &&
                  std::isfinite(row.frame.reference.omega));
      ASSERT_TRUE(std::isfinite(row.frame.error.e1) && std::isfinite(row.frame.error.e2) && std::isfinite(row.frame.error.e3));
    }
    for (const ConstraintRow& row : run.recorder->constraints())
      ASSERT_TRUE(std::isfinite(row.sample.value) && std::isfinite(row.sample.setpoint));
    // A figure is measured (and finite) or absent, never NaN.
    const auto finite_or_absent = [](const std::optional<double>& v) { return !v || std::isfinite(*v); };
    EXPECT_TRUE(finite_or_absent(s.tracking.rms_position_error) && finite_or_absent(s.tracking.max_position_error));
    for (const ConstraintMetrics& c : s.constraints)
      EXPECT_TRUE(finite_or_absent(c.rms_error) && finite_or_absent(c.max_error) && finite_or_absent(c.final_error));
    for (const RobotMetrics& r : s.robots)
      EXPECT_TRUE(std::isfinite(r.path_length) && not_nan(r.min_obstacle_clearance) && not_nan(r.min_robot_clearance));
    for (const FallbackMetrics& f : s.faults.fallbacks)
      EXPECT_TRUE(finite_or_absent(f.max_l_error) && finite_or_absent(f.max_psi_error) && std::isfinite(f.event.l));
    const std::string json = experiments::summary_json(run);
    EXPECT_EQ(json.find("NaN"), std::string::npos);
    EXPECT_EQ(json.find(": nan"), std::string::npos) << json.substr(json.find("nan") - 40, 80);
  }
  EXPECT_GE(with_faults, 15);
  EXPECT_GE(statuses.size(), 2u);  // the draw covers more than one outcome
  // Unlimited random gains with faults do blow up at times (one run of the
  // 50 with this seed, 1.4e3 m/s); most runs must stay in the envelope.
  EXPECT_LE(diverged, 3);
  std::printf("%d runs, %d rejected, %d with faults, %d diverged\n", runs, rejected, with_faults, diverged);
}

/// Every formation law's command and samples at a geometry.
void expect_finite_law(const std::string& type, double d, const Pose& self, const std::vector<LeaderState>& leaders) {
  const auto& registry = experiments::strategies();
  const auto* entry = registry.formations.find(type);
  ASSERT_NE(entry, nullptr) << type;
  ParamValues values;
  for (const ParamInfo& p : entry->params) values[p.name] = p.default_value;
  auto law = entry->create(values);
  law->setup(FollowerGeometry{d});
  if (static_cast<std::size_t>(law->num_leaders()) != leaders.size()) return;
  std::vector<ConstraintSample> samples(static_cast<std::size_t>(law->num_constraints()));
  const FormationOutput out = law->command(self, leaders, samples);
  EXPECT_TRUE(finite(out.command)) << type << " d " << d << " self " << self.x << " " << self.y << " " << self.theta;
  for (const ConstraintSample& c : samples) EXPECT_TRUE(std::isfinite(c.value)) << type;
}

TEST(Properties, FormationLawsAreFiniteNearEverySingularGeometry) {
  const Twist moving{0.2, -0.3};
  std::vector<double> eps = {0.0, 1e-300, 1e-200, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3};
  std::vector<double> offsets = {0.05, 1e-3, 1e-9, 1e-15, 1e-300};
  for (const double d : offsets) {
    for (const double e : eps) {
      for (const double theta : {0.0, 0.7, -kPi / 2, kPi}) {
        // l -> 0: the follower's head on (or next to) the leader's centre.
        const Pose leader{1.0, 2.0, 0.3};
        const Pose self{leader.x - d * std::cos(theta) + e, leader.y - d * std::sin(theta) - e, theta};
        expect_finite_law("separation_bearing", d, self, {LeaderState{leader, moving}});
        // l-l: coincident leaders, and the head on both.
        const Pose b{leader.x + e, leader.y, -0.2};
        expect_finite_law("separation_separation", d, self, {LeaderState{leader, moving}, LeaderState{b, Twist{}}});
        // l-l: leaders and head collinear (and the heading along that line).
        const Pose far{leader.x + 0.4, leader.y + e, 0.0};
        const Pose on_line{leader.x - 0.2 - d, leader.y + e, 0.0};
        expect_finite_law("separation_separation", d, on_line, {LeaderState{leader, moving}, LeaderState{far, moving}});
        const Pose between{leader.x + 0.2 - d, leader.y - e, 0.0};
        expect_finite_law("separation_separation", d, between, {LeaderState{leader, moving}, LeaderState{far, moving}});
        // Heading perpendicular to the line through the leaders.
        const Pose perpendicular{leader.x + 0.2, leader.y + e, kPi / 2};
        expect_finite_law("separation_separation", d, perpendicular, {LeaderState{leader, moving}, LeaderState{far, moving}});
        expect_finite_law("separation_bearing", d, perpendicular, {LeaderState{leader, Twist{1e3, -1e3}}});
      }
    }
  }
}

}  // namespace
}  // namespace lcform
