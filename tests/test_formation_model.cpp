// Tests of the formation outputs, their model rows and the pure formation laws
// (docs/equations.md sections 3-4): the model against finite differences and exact
// Jet derivatives of the geometry, the sequential l-psi / l-l solve against the
// paper's 4x4 system G2 u23 = p - F2 u1, and the singular cases (never NaN).
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "lcform/controllers/formation_geometry.hpp"
#include "lcform/controllers/formation_laws.hpp"
#include "lcform/controllers/formation_placement.hpp"
#include "lcform/core/unicycle.hpp"

namespace lcform::controllers {
namespace {

using Jet = ceres::Jet<double, 1>;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Pose random_pose(std::mt19937_64& rng, double half_width) {
  return {uniform(rng, -half_width, half_width), uniform(rng, -half_width, half_width),
          uniform(rng, -kPi, kPi)};
}

Twist random_twist(std::mt19937_64& rng) { return {uniform(rng, -0.5, 0.5), uniform(rng, -2.0, 2.0)}; }

// Outputs of a pair after both robots moved for time t [s] with held twists.
PairOutputs_<double> outputs_after(const Pose& leader, const Twist& u_leader, const Pose& follower,
                                   const Twist& u_follower, double d, double t) {
  return pair_outputs(integrate_exact(leader, u_leader, t), integrate_exact(follower, u_follower, t), d);
}

// Finite differences: step h = 1e-5 s gives truncation ~h^2 |z'''| ~ 1e-9 and
// rounding ~eps |z| / h ~ 1e-11; the tolerance is 1e-6 of the rate's scale.
constexpr double kStep = 1e-5;
constexpr double kRelTol = 1e-6;

TEST(FormationModel, PairRatesMatchFiniteDifferencesOfGeometry) {
  std::mt19937_64 rng(20240601);
  double worst = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    const Pose leader = random_pose(rng, 1.0);
    const Pose follower = random_pose(rng, 1.0);
    const Twist ui = random_twist(rng);
    const Twist uj = random_twist(rng);
    const double d = uniform(rng, 0.01, 0.2);
    const PairOutputs_<double> z = pair_outputs(leader, follower, d);
    if (z.l < 0.05) continue;  // psi' ~ 1/l: keep the finite difference well conditioned
    const PairOutputs_<double> ahead = outputs_after(leader, ui, follower, uj, d, kStep);
    const PairOutputs_<double> behind = outputs_after(leader, ui, follower, uj, d, -kStep);
    const double l_fd = (ahead.l - behind.l) / (2.0 * kStep);
    const double psi_fd = wrap_angle(ahead.psi - behind.psi) / (2.0 * kStep);
    const PairRates_<double> model = pair_rates(z, ui, uj, d);
    // Natural scales of the two rows: the sizes of their terms.
    const double l_scale = std::abs(ui.v) + std::abs(uj.v) + d * std::abs(uj.omega);
    const double psi_scale = l_scale / z.l + std::abs(ui.omega);
    EXPECT_NEAR(model.l_dot, l_fd, kRelTol * l_scale) << "trial " << trial;
    EXPECT_NEAR(model.psi_dot, psi_fd, kRelTol * psi_scale) << "trial " << trial;
    EXPECT_NEAR(distance_rate(z, ui, uj, d), model.l_dot, 1e-15 * l_scale);
    worst = std::max({worst, std::abs(model.l_dot - l_fd) / l_scale,
                      std::abs(model.psi_dot - psi_fd) / psi_scale});
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("worst_relative_error", text);
  EXPECT_LT(worst, kRelTol);
}

// The two rows of the l-l model of follower k to leaders a and b: each is the
// l' row of one pair, with that leader's own twist.
TEST(FormationModel, SeparationSeparationRowsMatchFiniteDifferences) {
  std::mt19937_64 rng(77);
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Pose a = random_pose(rng, 1.0);
    const Pose b = random_pose(rng, 1.0);
    const Pose k = random_pose(rng, 1.0);
    const Twist ua = random_twist(rng);
    const Twist ub = random_twist(rng);
    const Twist uk = random_twist(rng);
    const double d = uniform(rng, 0.01, 0.2);
    const PairOutputs_<double> za = pair_outputs(a, k, d);
    const PairOutputs_<double> zb = pair_outputs(b, k, d);
    if (za.l < 0.05 || zb.l < 0.05) continue;
    const double la_fd =
        (outputs_after(a, ua, k, uk, d, kStep).l - outputs_after(a, ua, k, uk, d, -kStep).l) /
        (2.0 * kStep);
    const double lb_fd =
        (outputs_after(b, ub, k, uk, d, kStep).l - outputs_after(b, ub, k, uk, d, -kStep).l) /
        (2.0 * kStep);
    const double scale_a = std::abs(ua.v) + std::abs(uk.v) + d * std::abs(uk.omega);
    const double scale_b = std::abs(ub.v) + std::abs(uk.v) + d * std::abs(uk.omega);
    EXPECT_NEAR(distance_rate(za, ua, uk, d), la_fd, kRelTol * scale_a);
    EXPECT_NEAR(distance_rate(zb, ub, uk, d), lb_fd, kRelTol * scale_b);
    ++checked;
  }
  EXPECT_GT(checked, 400);
}

// Exact check: seed each pose with its unicycle rate as a Jet derivative; the
// Jet derivative of the outputs is then their exact time derivative.
TEST(FormationModel, PairRatesEqualJetTimeDerivatives) {
  std::mt19937_64 rng(5);
  auto with_rate = [](double value, double rate) {
    Jet j(value);
    j.v[0] = rate;
    return j;
  };
  auto moving = [&](const Pose& q, const Twist& u) {
    const Pose rate = unicycle_rate(q, u);
    return Pose_<Jet>{with_rate(q.x, rate.x), with_rate(q.y, rate.y), with_rate(q.theta, rate.theta)};
  };
  for (int trial = 0; trial < 200; ++trial) {
    const Pose leader = random_pose(rng, 1.0);
    const Pose follower = random_pose(rng, 1.0);
    const Twist ui = random_twist(rng);
    const Twist uj = random_twist(rng);
    const double d = uniform(rng, 0.01, 0.2);
    const PairOutputs_<Jet> zj = pair_outputs(moving(leader, ui), moving(follower, uj), Jet(d));
    if (zj.l.a < 0.05) continue;
    const PairRates_<double> model = pair_rates(pair_outputs(leader, follower, d), ui, uj, d);
    EXPECT_NEAR(zj.l.v[0], model.l_dot, 1e-12 * (1.0 + std::abs(model.l_dot)));
    EXPECT_NEAR(zj.psi.v[0], model.psi_dot, 1e-12 * (1.0 + std::abs(model.psi_dot)));
  }
}

// --- The paper's 4x4 system of topology SB12C & SB13SB23C --------------------

struct Gains4 {
  double k1 = 1.5, k2 = 2.5, k3 = 0.8, k4 = 3.0;  // [1/s]
};

TEST(FormationLaws, SequentialSolveEqualsPaper4x4System) {
  std::mt19937_64 rng(31337);
  const Gains4 k;
  int checked = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const double d = uniform(rng, 0.02, 0.1);
    const Pose p1 = random_pose(rng, 0.5);
    const Pose p2 = random_pose(rng, 0.5);
    const Pose p3 = random_pose(rng, 0.5);
    const Twist u1 = random_twist(rng);
    const PairOutputs_<double> z12 = pair_outputs(p1, p2, d);
    const PairOutputs_<double> z13 = pair_outputs(p1, p3, d);
    const PairOutputs_<double> z23 = pair_outputs(p2, p3, d);
    if (std::min({z12.l, z13.l, z23.l}) < 0.05 || std::abs(std::sin(z23.gamma - z13.gamma)) < 0.1)
      continue;
    const double l12d = uniform(rng, 0.1, 0.3), psi12d = uniform(rng, -kPi, kPi);
    const double l13d = uniform(rng, 0.1, 0.3), l23d = uniform(rng, 0.1, 0.3);

    // Paper: z = (l12, psi12, l13, l23), z' = G2 u23 + F2 u1 (docs/equations.md section 4).
    Eigen::Matrix4d G2;
    G2 << std::cos(z12.gamma), d * std::sin(z12.gamma), 0, 0,  //
        -std::sin(z12.gamma) / z12.l, d * std::cos(z12.gamma) / z12.l, 0, 0,  //
        0, 0, std::cos(z13.gamma), d * std::sin(z13.gamma),  //
        -std::cos(z23.psi), 0, std::cos(z23.gamma), d * std::sin(z23.gamma);
    Eigen::Matrix<double, 4, 2> F2;
    F2 << -std::cos(z12.psi), 0,  //
        std::sin(z12.psi) / z12.l, -1,  //
        -std::cos(z13.psi), 0,  //
        0, 0;
    const Eigen::Vector4d p(k.k1 * (l12d - z12.l), k.k2 * wrap_angle(psi12d - z12.psi),
                            k.k3 * (l13d - z13.l), k.k4 * (l23d - z23.l));
    const Eigen::Vector4d u23 = G2.fullPivLu().solve(p - F2 * Eigen::Vector2d(u1.v, u1.omega));

    // Ours: robot 2 by l-psi to robot 1, then robot 3 by l-l to robots 1 and 2
    // with robot 2's command of the same step.
    const SeparationBearingLaw sb{l12d, psi12d, k.k1, k.k2, {}};
    const SeparationSeparationLaw ss{l13d, l23d, k.k3, k.k4, {}};
    const auto r2 = separation_bearing_command(p1, u1, p2, d, sb);
    const auto r3 = separation_separation_command(p1, u1, p2, r2.command, p3, d, ss);
    ASSERT_FALSE(r2.singular);
    ASSERT_FALSE(r3.singular);
    const double scale = 1.0 + u23.cwiseAbs().maxCoeff();
    EXPECT_NEAR(r2.command.v, u23(0), 1e-10 * scale) << "trial " << trial;
    EXPECT_NEAR(r2.command.omega, u23(1), 1e-10 * scale) << "trial " << trial;
    EXPECT_NEAR(r3.command.v, u23(2), 1e-10 * scale) << "trial " << trial;
    EXPECT_NEAR(r3.command.omega, u23(3), 1e-10 * scale) << "trial " << trial;
    // Paper: det G2 = (d / l12) d sin(g23 - g13); ours is normalised (no d, no l).
    EXPECT_NEAR(G2.determinant(), d / z12.l * d * std::sin(z23.gamma - z13.gamma), 1e-12);
    EXPECT_NEAR(r3.normalised_det, std::sin(z23.gamma - z13.gamma), 1e-12);
    EXPECT_NEAR(r2.normalised_det, 1.0, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

// Applying the command makes the model give exactly z' = p.
TEST(FormationLaws, CommandGivesRequestedOutputRates) {
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 300; ++trial) {
    const double d = uniform(rng, 0.02, 0.1);
    const Pose leader = random_pose(rng, 0.5);
    const Pose follower = random_pose(rng, 0.5);
    const Twist ui = random_twist(rng);
    const SeparationBearingLaw law{0.2, deg_to_rad(260.0), 2.0, 3.0, {}};
    const auto r = separation_bearing_command(leader, ui, follower, d, law);
    if (r.outputs.l < 0.05) continue;
    const PairRates_<double> rates = pair_rates(r.outputs, ui, r.command, d);
    EXPECT_NEAR(rates.l_dot, law.k_l * (law.l_d - r.outputs.l), 1e-12);
    EXPECT_NEAR(rates.psi_dot, law.k_psi * wrap_angle(law.psi_d - r.outputs.psi), 1e-10);
  }
}

TEST(FormationLaws, LawsRunOnJetsWithTheSameValues) {
  const Pose a{0.1, -0.2, 0.3}, b{-0.15, 0.1, -0.2}, k{-0.3, -0.25, 0.5};
  const Twist ua{0.2, 0.1}, ub{0.18, -0.3};
  const double d = 0.05;
  // Only leader a's x carries a derivative (a common shift of all poses would not
  // change the command: the laws are invariant under translation).
  auto jet_pose = [](const Pose& q) { return Pose_<Jet>{Jet(q.x), Jet(q.y), Jet(q.theta)}; };
  auto seeded = [](const Pose& q) { return Pose_<Jet>{Jet(q.x, 0), Jet(q.y), Jet(q.theta)}; };
  auto jet_twist = [](const Twist& u) { return Twist_<Jet>{Jet(u.v), Jet(u.omega)}; };
  const SeparationBearingLaw sb{};
  const SeparationSeparationLaw ss{};
  const auto r = separation_bearing_command(a, ua, k, d, sb);
  const auto rj = separation_bearing_command(seeded(a), jet_twist(ua), jet_pose(k), Jet(d), sb);
  EXPECT_DOUBLE_EQ(rj.command.v.a, r.command.v);
  EXPECT_DOUBLE_EQ(rj.command.omega.a, r.command.omega);
  const auto s = separation_separation_command(a, ua, b, ub, k, d, ss);
  const auto sj = separation_separation_command(seeded(a), jet_twist(ua), jet_pose(b),
                                                jet_twist(ub), jet_pose(k), Jet(d), ss);
  EXPECT_DOUBLE_EQ(sj.command.v.a, s.command.v);
  EXPECT_DOUBLE_EQ(sj.command.omega.a, s.command.omega);
  // A derivative did flow through (leader a's x moved the follower's command).
  EXPECT_NE(rj.command.v.v[0], 0.0);
  EXPECT_TRUE(std::isfinite(sj.command.omega.v[0]));
}

// --- Singular geometry: detected, damped, bounded, never NaN -----------------

void expect_safe(const FormationSolve_<double>& r, const SingularityGuard& g) {
  EXPECT_TRUE(r.singular);
  EXPECT_TRUE(std::isfinite(r.command.v));
  EXPECT_TRUE(std::isfinite(r.command.omega));
  EXPECT_LE(std::abs(r.command.v), g.v_bound * (1.0 + 1e-15));
  EXPECT_LE(std::abs(r.command.omega), g.omega_bound * (1.0 + 1e-15));
}

TEST(FormationLaws, HeadExactlyOnLeaderIsSingularAndFinite) {
  // d and the coordinates are exact binary numbers, so the head lands exactly on the leader.
  const double d = 0.0625;
  const Pose leader{1.0, 0.5, 0.7};
  const Pose follower{1.0 - d, 0.5, 0.0};
  const SeparationBearingLaw sb{};
  const auto r = separation_bearing_command(leader, Twist{0.2, 0.3}, follower, d, sb);
  ASSERT_EQ(r.outputs.l, 0.0);
  EXPECT_TRUE(std::isfinite(r.outputs.psi));
  expect_safe(r, sb.guard);
  const SeparationSeparationLaw ss{};
  const auto s = separation_separation_command(leader, Twist{0.2, 0.3}, Pose{0.5, 0.5, 0.0},
                                               Twist{0.2, 0.0}, follower, d, ss);
  ASSERT_EQ(s.outputs_a.l, 0.0);
  expect_safe(s, ss.guard);
}

TEST(FormationLaws, CollinearLeadersGiveZeroDeterminantAndFiniteCommand) {
  // Both leaders on the x axis behind the follower's head: both are seen at
  // bearing atan2(+0, -x) = pi, so g_ak = g_bk exactly and det = 0 exactly.
  const double d = 0.0625;
  const Pose a{0.0, 0.0, 0.0}, b{0.1, 0.0, 0.0}, k{0.25, 0.0, 0.0};
  const SeparationSeparationLaw ss{};
  const auto s = separation_separation_command(a, Twist{0.2, 0.1}, b, Twist{0.2, -0.1}, k, d, ss);
  ASSERT_EQ(s.normalised_det, 0.0);
  expect_safe(s, ss.guard);
}

TEST(FormationLaws, TinyOrZeroHeadOffsetIsSingularAndFinite) {
  const Pose leader{0.0, 0.0, 0.0}, follower{-0.25, 0.05, 0.4};
  for (const double d : {0.0, 1e-300, 1e-12, 1e-4}) {
    const SeparationBearingLaw sb{};
    const auto r = separation_bearing_command(leader, Twist{0.2, 0.3}, follower, d, sb);
    expect_safe(r, sb.guard);
    const SeparationSeparationLaw ss{};
    const auto s = separation_separation_command(leader, Twist{0.2, 0.3}, Pose{-0.25, -0.2, 0.0},
                                                 Twist{0.2, 0.0}, follower, d, ss);
    expect_safe(s, ss.guard);
  }
  // Just above d_min the law is regular again.
  const SeparationBearingLaw sb{};
  EXPECT_FALSE(separation_bearing_command(leader, Twist{0.2, 0.3}, follower, 2e-3, sb).singular);
}

TEST(SmallSolve, DampedLeastSquaresMatchesNormalEquations) {
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    System2_<double> s;
    for (auto& row : s.a)
      for (double& e : row) e = uniform(rng, -1.0, 1.0);
    s.c[0] = uniform(rng, -1.0, 1.0);
    s.c[1] = uniform(rng, -1.0, 1.0);
    const double lambda = uniform(rng, 0.01, 0.5);
    const Vec2_<double> x = solve_damped_least_squares(s, lambda);
    Eigen::Matrix2d A;
    A << s.a[0][0], s.a[0][1], s.a[1][0], s.a[1][1];
    const Eigen::Vector2d c(s.c[0], s.c[1]);
    // The minimiser of |Ax - c|^2 + lambda^2 |x|^2: (A^T A + lambda^2 I) x = A^T c.
    const Eigen::Vector2d ref =
        (A.transpose() * A + lambda * lambda * Eigen::Matrix2d::Identity()).ldlt().solve(A.transpose() * c);
    EXPECT_NEAR(x.x0, ref(0), 1e-9 * (1.0 + ref.norm()));
    EXPECT_NEAR(x.x1, ref(1), 1e-9 * (1.0 + ref.norm()));
  }
  System2_<double> zero;  // A = 0: the damped solution is 0, not NaN
  zero.c[0] = 1.0;
  zero.c[1] = -2.0;
  const Vec2_<double> x = solve_damped_least_squares(zero, 0.05);
  EXPECT_EQ(x.x0, 0.0);
  EXPECT_EQ(x.x1, 0.0);
}

TEST(SmallSolve, BoundTwistKeepsCurvature) {
  const Twist u = bound_twist(Twist{2.0, -1.0}, 0.5, 5.0);
  EXPECT_DOUBLE_EQ(u.v, 0.5);
  EXPECT_DOUBLE_EQ(u.omega, -0.25);
  const Twist w = bound_twist(Twist{0.1, 40.0}, 0.5, 5.0);
  EXPECT_DOUBLE_EQ(w.omega, 5.0);
  EXPECT_DOUBLE_EQ(w.v, 0.0125);
  const Twist same = bound_twist(Twist{0.3, 1.0}, 0.5, 5.0);
  EXPECT_EQ(same.v, 0.3);
  EXPECT_EQ(same.omega, 1.0);
}

// --- Placement on the set-points ---------------------------------------------

TEST(FormationPlacement, BearingOfPiIsStraightBehind) {
  const Pose leader{0.4, -0.3, 0.7};
  const double d = 0.05;
  const Pose p = place_separation_bearing(leader, 0.2, kPi, 0.7, d);
  // Head 0.2 m behind the leader's centre, centre a further d behind.
  EXPECT_NEAR(p.x, leader.x - 0.25 * std::cos(0.7), 1e-15);
  EXPECT_NEAR(p.y, leader.y - 0.25 * std::sin(0.7), 1e-15);
  const PairOutputs_<double> z = pair_outputs(leader, p, d);
  EXPECT_NEAR(z.l, 0.2, 1e-15);
  EXPECT_NEAR(wrap_angle(z.psi - kPi), 0.0, 1e-15);
}

TEST(FormationPlacement, MirrorPicksTheRightSideOfTheLeaderLine) {
  const Vec2 a{0.0, 0.0}, b{0.3, 0.1};
  const double d = 0.05, theta = 1.0;
  for (const bool mirror : {false, true}) {
    const std::optional<Pose> p = place_separation_separation(a, b, 0.2, 0.25, theta, d, mirror);
    ASSERT_TRUE(p.has_value());
    const Vec2 head{p->x + d * std::cos(theta), p->y + d * std::sin(theta)};
    EXPECT_NEAR(norm(head - a), 0.2, 1e-15);
    EXPECT_NEAR(norm(head - b), 0.25, 1e-15);
    // mirror = false: left of the directed line a -> b.
    EXPECT_EQ(cross(b - a, head - a) > 0.0, !mirror);
  }
  // Circles too far apart, one inside the other, or concentric: no placement.
  EXPECT_FALSE(place_separation_separation(a, Vec2{1.0, 0.0}, 0.2, 0.2, 0.0, d, false));
  EXPECT_FALSE(place_separation_separation(a, Vec2{0.05, 0.0}, 0.3, 0.1, 0.0, d, false));
  EXPECT_FALSE(place_separation_separation(a, a, 0.2, 0.2, 0.0, d, false));
}

}  // namespace
}  // namespace lcform::controllers
