// Closed-loop tests of the formation laws (docs/equations.md section 4): with
// z' = p each formation error decays as e0 exp(-k t) while the leaders move.
// The simulation holds each command over a step (zero-order hold) and moves
// every robot along its exact arc (lcform::integrate_exact), so the only
// departure from e0 exp(-k t) is the hold: it must shrink in proportion to dt.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "lcform/controllers/formation_laws.hpp"
#include "lcform/controllers/formation_placement.hpp"
#include "lcform/core/unicycle.hpp"

namespace lcform::controllers {
namespace {

constexpr double kHeadOffset = 0.05;  // d [m]
constexpr double kDuration = 5.0;     // [s]
constexpr double kDt = 0.01;          // [s]

// The first leader: 0.2 m/s with a turn rate that swings both ways.
Twist leader_twist(double t) { return {0.2, 0.3 * std::sin(0.5 * t)}; }

// Largest |e(t) - e0 exp(-k t)| of each tracked error over the run.
struct Deviation {
  double first = 0.0;   // [m]
  double second = 0.0;  // [m] or [rad]
  bool any_singular = false;
};

void record(const char* name, double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  ::testing::Test::RecordProperty(name, text);
}

// l-psi follower to the leader, starting 0.03 m and 10 degrees off its set-points.
constexpr double kLpsiOffsetL = 0.03;                  // [m]
const double kLpsiOffsetPsi = deg_to_rad(10.0);        // [rad]

SeparationBearingLaw lpsi_law() {
  SeparationBearingLaw law;
  law.l_d = 0.2;
  law.psi_d = deg_to_rad(260.0);  // the seed's set-point
  law.k_l = 2.0;
  law.k_psi = 1.5;
  return law;
}

Deviation run_separation_bearing(double dt) {
  const SeparationBearingLaw law = lpsi_law();
  Pose leader{0.0, 0.0, 0.0};
  Pose follower = place_separation_bearing(leader, law.l_d + kLpsiOffsetL,
                                           law.psi_d + kLpsiOffsetPsi, 0.0, kHeadOffset);
  Deviation dev;
  double e0_l = 0.0, e0_psi = 0.0;
  const int steps = static_cast<int>(std::lround(kDuration / dt));
  for (int n = 0; n <= steps; ++n) {
    const double t = n * dt;
    const Twist u_leader = leader_twist(t);
    const auto r = separation_bearing_command(leader, u_leader, follower, kHeadOffset, law);
    const double e_l = law.l_d - r.outputs.l;
    const double e_psi = wrap_angle(law.psi_d - r.outputs.psi);
    if (n == 0) {
      e0_l = e_l;
      e0_psi = e_psi;
      EXPECT_NEAR(e0_l, -kLpsiOffsetL, 1e-12);  // placement is exact
      EXPECT_NEAR(e0_psi, -kLpsiOffsetPsi, 1e-12);
    }
    dev.first = std::max(dev.first, std::abs(e_l - e0_l * std::exp(-law.k_l * t)));
    dev.second = std::max(dev.second, std::abs(e_psi - e0_psi * std::exp(-law.k_psi * t)));
    dev.any_singular = dev.any_singular || r.singular;
    leader = integrate_exact(leader, u_leader, dt);
    follower = integrate_exact(follower, r.command, dt);
  }
  return dev;
}

// Topology SB12C & SB13SB23C: robot 2 keeps l-psi to robot 1 (from its
// set-points), robot 3 keeps l-l to robots 1 and 2, starting 0.03 m and
// -0.02 m off its two distance set-points.
constexpr double kLlOffsetA = 0.03;   // [m]
constexpr double kLlOffsetB = -0.02;  // [m]

Deviation run_separation_separation(double dt) {
  SeparationBearingLaw law2 = lpsi_law();
  law2.psi_d = deg_to_rad(150.0);  // robot 2 behind-left of robot 1
  SeparationSeparationLaw law3;
  law3.l_a_d = 0.2;
  law3.l_b_d = 0.2;
  law3.k_a = 2.0;
  law3.k_b = 1.0;
  Pose p1{0.0, 0.0, 0.0};
  Pose p2 = place_separation_bearing(p1, law2.l_d, law2.psi_d, 0.0, kHeadOffset);
  // Left of the line p1 -> p2, which points behind-left: robot 3 ends behind-right of robot 1.
  const std::optional<Pose> start3 =
      place_separation_separation({p1.x, p1.y}, {p2.x, p2.y}, law3.l_a_d + kLlOffsetA,
                                  law3.l_b_d + kLlOffsetB, 0.0, kHeadOffset, false);
  EXPECT_TRUE(start3.has_value());
  Pose p3 = start3.value_or(Pose{});
  Deviation dev;
  double e0_a = 0.0, e0_b = 0.0;
  const int steps = static_cast<int>(std::lround(kDuration / dt));
  for (int n = 0; n <= steps; ++n) {
    const double t = n * dt;
    const Twist u1 = leader_twist(t);
    const auto r2 = separation_bearing_command(p1, u1, p2, kHeadOffset, law2);
    const auto r3 = separation_separation_command(p1, u1, p2, r2.command, p3, kHeadOffset, law3);
    const double e_a = law3.l_a_d - r3.outputs_a.l;
    const double e_b = law3.l_b_d - r3.outputs_b.l;
    if (n == 0) {
      e0_a = e_a;
      e0_b = e_b;
      EXPECT_NEAR(e0_a, -kLlOffsetA, 1e-12);  // placement is exact
      EXPECT_NEAR(e0_b, -kLlOffsetB, 1e-12);
    }
    dev.first = std::max(dev.first, std::abs(e_a - e0_a * std::exp(-law3.k_a * t)));
    dev.second = std::max(dev.second, std::abs(e_b - e0_b * std::exp(-law3.k_b * t)));
    dev.any_singular = dev.any_singular || r2.singular || r3.singular;
    p1 = integrate_exact(p1, u1, dt);
    p2 = integrate_exact(p2, r2.command, dt);
    p3 = integrate_exact(p3, r3.command, dt);
  }
  return dev;
}

// The bounds: deviation <= C dt with C stated per error. Measured at
// dt = 0.01 s (recorded as test properties): l-psi 1.75e-4 m and 6.6e-4 rad,
// l-l 8.8e-5 m and 7.5e-5 m; each C leaves about a factor 2 of margin.
// Halving dt must halve the deviation: ratio in [1.6, 2.5].
void expect_first_order(const Deviation& coarse, const Deviation& fine, double c_first,
                        double c_second, const std::string& tag) {
  EXPECT_FALSE(coarse.any_singular);
  EXPECT_FALSE(fine.any_singular);
  EXPECT_LT(coarse.first, c_first * kDt) << tag;
  EXPECT_LT(coarse.second, c_second * kDt) << tag;
  EXPECT_LT(fine.first, c_first * 0.5 * kDt) << tag;
  EXPECT_LT(fine.second, c_second * 0.5 * kDt) << tag;
  const double ratio_first = coarse.first / fine.first;
  const double ratio_second = coarse.second / fine.second;
  EXPECT_GE(ratio_first, 1.6) << tag;
  EXPECT_LE(ratio_first, 2.5) << tag;
  EXPECT_GE(ratio_second, 1.6) << tag;
  EXPECT_LE(ratio_second, 2.5) << tag;
  record((tag + "_dev_first_dt").c_str(), coarse.first);
  record((tag + "_dev_first_half_dt").c_str(), fine.first);
  record((tag + "_dev_second_dt").c_str(), coarse.second);
  record((tag + "_dev_second_half_dt").c_str(), fine.second);
}

TEST(FormationClosedLoop, SeparationBearingErrorsDecayExponentially) {
  const Deviation coarse = run_separation_bearing(kDt);
  const Deviation fine = run_separation_bearing(0.5 * kDt);
  std::printf("l-psi: dev l %.4g / %.4g m, dev psi %.4g / %.4g rad (dt, dt/2)\n", coarse.first,
              fine.first, coarse.second, fine.second);
  // C in [m/s] for l and [rad/s] for psi.
  expect_first_order(coarse, fine, 0.035, 0.13, "lpsi");
}

TEST(FormationClosedLoop, SeparationSeparationErrorsDecayExponentially) {
  const Deviation coarse = run_separation_separation(kDt);
  const Deviation fine = run_separation_separation(0.5 * kDt);
  std::printf("l-l: dev l13 %.4g / %.4g m, dev l23 %.4g / %.4g m (dt, dt/2)\n", coarse.first,
              fine.first, coarse.second, fine.second);
  // C in [m/s] for both distances.
  expect_first_order(coarse, fine, 0.018, 0.015, "ll");
}

}  // namespace
}  // namespace lcform::controllers
