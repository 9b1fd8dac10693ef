// Tests of Kanayama's tracking law (docs/equations.md section 2): its Lyapunov
// function along a feasible reference, convergence, the v_r = 0 case where the
// lateral error stays, critical damping in the linear regime, Jets, and the
// strategy shell "kanayama".
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lcform/controllers/kanayama_controller.hpp"
#include "lcform/controllers/kanayama_law.hpp"
#include "lcform/core/unicycle.hpp"

namespace lcform::controllers {
namespace {

// A reference that is itself a unicycle motion.
struct ReferenceState {
  Pose pose;
  double v = 0.0;      // [m/s]
  double omega = 0.0;  // [rad/s]
};

// Circle of radius R [m] at turn rate w [rad/s], starting at the origin heading +x.
ReferenceState circle(double t, double radius, double w) {
  return {{radius * std::sin(w * t), radius * (1.0 - std::cos(w * t)), w * t}, radius * w, w};
}

// One RK4 step of the continuous closed loop q' = f(q, law(q, ref(t))): the law
// is evaluated at every stage, so the step follows the law's own flow to
// O(dt^5) and V may only grow by that integration error.
template <class RefFn>
Pose closed_loop_rk4(const Pose& q, double t, double dt, const KanayamaGains& gains, RefFn ref) {
  auto rate = [&](const Pose& p, double time) {
    const ReferenceState r = ref(time);
    return unicycle_rate(p, kanayama_command(p, r.pose, r.v, r.omega, gains).twist);
  };
  auto shifted = [&](const Pose& k, double h) {
    return Pose{q.x + h * k.x, q.y + h * k.y, q.theta + h * k.theta};
  };
  const Pose k1 = rate(q, t);
  const Pose k2 = rate(shifted(k1, 0.5 * dt), t + 0.5 * dt);
  const Pose k3 = rate(shifted(k2, 0.5 * dt), t + 0.5 * dt);
  const Pose k4 = rate(shifted(k3, dt), t + dt);
  const double w = dt / 6.0;
  return {q.x + w * (k1.x + 2 * k2.x + 2 * k3.x + k4.x), q.y + w * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
          q.theta + w * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta)};
}

KanayamaError_<double> error_at(const Pose& q, const ReferenceState& r) {
  return kanayama_error(q, r.pose);
}

constexpr double kDt = 0.01;  // [s]

TEST(KanayamaLaw, CommandMatchesFormula) {
  const KanayamaGains g{1.5, 20.0, 7.0};
  const Pose q{0.3, -0.2, 0.4};
  const Pose r{0.5, 0.1, 1.0};
  const auto c = kanayama_command(q, r, 0.25, 0.1, g);
  const double dx = 0.2, dy = 0.3;
  const double e1 = std::cos(0.4) * dx + std::sin(0.4) * dy;
  const double e2 = -std::sin(0.4) * dx + std::cos(0.4) * dy;
  const double e3 = 0.6;
  EXPECT_NEAR(c.error.e1, e1, 1e-15);
  EXPECT_NEAR(c.error.e2, e2, 1e-15);
  EXPECT_NEAR(c.error.e3, e3, 1e-15);
  EXPECT_NEAR(c.twist.v, 0.25 * std::cos(e3) + 1.5 * e1, 1e-15);
  EXPECT_NEAR(c.twist.omega, 0.1 + 20.0 * 0.25 * e2 + 7.0 * 0.25 * std::sin(e3), 1e-14);
  // e3 is wrapped: a reference heading 2 pi further is the same reference.
  const auto wrapped = kanayama_command(q, Pose{r.x, r.y, r.theta + 2.0 * kPi}, 0.25, 0.1, g);
  EXPECT_NEAR(wrapped.error.e3, e3, 1e-14);
}

TEST(KanayamaLaw, LyapunovNeverIncreasesAndErrorsConverge) {
  const KanayamaGains gains{};  // k1 = 2, k2 = 25, k3 = 10
  auto ref = [](double t) { return circle(t, 1.0, 0.2); };  // v_r = 0.2 m/s
  Pose q{-0.2, 0.15, -0.5};  // well off the reference, e3 ~ 0.5 rad
  double v_prev = kanayama_lyapunov(error_at(q, ref(0.0)), gains.k2);
  const double v_start = v_prev;
  double worst_increase = -1.0;
  const int steps = static_cast<int>(std::lround(40.0 / kDt));
  for (int n = 0; n < steps; ++n) {
    q = closed_loop_rk4(q, n * kDt, kDt, gains, ref);
    const double v = kanayama_lyapunov(error_at(q, ref((n + 1) * kDt)), gains.k2);
    worst_increase = std::max(worst_increase, v - v_prev);
    v_prev = v;
  }
  // Tolerance for one step [m^2]: V may only grow by the RK4 error, O(dt^5),
  // and by rounding (eps V0 ~ 1e-17). Measured: 3.8e-18 m^2 with V0 = 0.036 m^2.
  constexpr double kStepTolerance = 1e-14;
  std::printf("max V increase per step %.3g m^2 (V0 = %.3g m^2)\n", worst_increase, v_start);
  EXPECT_LE(worst_increase, kStepTolerance);
  const KanayamaError_<double> e = error_at(q, ref(steps * kDt));
  EXPECT_LT(std::abs(e.e1), 1e-4);
  EXPECT_LT(std::abs(e.e2), 1e-4);
  EXPECT_LT(std::abs(e.e3), 1e-4);
  EXPECT_GT(v_start, 1e-2);  // there was something to decay
}

TEST(KanayamaLaw, LyapunovRateMatchesFiniteDifference) {
  // V' = -k1 e1^2 - (v_r k3 / k2) sin^2 e3 along the closed loop.
  const KanayamaGains gains{};
  auto ref = [](double t) { return circle(t, 1.0, 0.2); };
  const Pose q{-0.1, 0.05, 0.3};
  const double h = 1e-4;
  const double v_ahead = kanayama_lyapunov(error_at(closed_loop_rk4(q, 0.0, h, gains, ref), ref(h)), gains.k2);
  const double v_behind =
      kanayama_lyapunov(error_at(closed_loop_rk4(q, 0.0, -h, gains, ref), ref(-h)), gains.k2);
  const double rate = kanayama_lyapunov_rate(error_at(q, ref(0.0)), 0.2, gains);
  EXPECT_NEAR((v_ahead - v_behind) / (2.0 * h), rate, 1e-7);
  EXPECT_LT(rate, 0.0);
}

TEST(KanayamaLaw, LateralErrorStaysWhenReferenceStands) {
  // v_r = omega_r = 0: omega = 0 and v = k1 e1, so the robot only slides along
  // its heading; e1 decays, e2 does not move at all.
  const KanayamaGains gains{};
  auto ref = [](double) { return ReferenceState{{0.0, 0.0, 0.0}, 0.0, 0.0}; };
  Pose q{-0.3, -0.2, 0.4};
  const KanayamaError_<double> e_start = error_at(q, ref(0.0));
  for (int n = 0; n < static_cast<int>(20.0 / kDt); ++n) q = closed_loop_rk4(q, n * kDt, kDt, gains, ref);
  const KanayamaError_<double> e = error_at(q, ref(0.0));
  EXPECT_GT(std::abs(e_start.e2), 0.05);
  EXPECT_NEAR(e.e2, e_start.e2, 1e-12);
  EXPECT_NEAR(e.e3, e_start.e3, 1e-12);
  EXPECT_LT(std::abs(e.e1), 1e-12);
}

// Linear regime, straight reference: e2'' + k3 v_r e2' + k2 v_r^2 e2 = 0, so
// with k3 = 2 sqrt(k2) (zeta = 1) e2 never changes sign, while with zeta = 0.5
// it overshoots by about exp(-pi zeta / sqrt(1 - zeta^2)) = 16 %.
double min_lateral_error(double k3) {
  const KanayamaGains gains{2.0, 25.0, k3};
  auto ref = [](double t) { return ReferenceState{{0.2 * t, 0.0, 0.0}, 0.2, 0.0}; };
  Pose q{0.0, -1e-3, 0.0};  // e2 = 1e-3 m, e1 = e3 = 0
  double lowest = error_at(q, ref(0.0)).e2;
  for (int n = 0; n < static_cast<int>(30.0 / kDt); ++n) {
    q = closed_loop_rk4(q, n * kDt, kDt, gains, ref);
    lowest = std::min(lowest, error_at(q, ref((n + 1) * kDt)).e2);
  }
  return lowest;
}

TEST(KanayamaLaw, CriticalDampingHasNoOvershoot) {
  const double critical = min_lateral_error(10.0);
  const double underdamped = min_lateral_error(5.0);
  std::printf("min e2: critical %.3g m, zeta = 0.5 %.3g m (e2(0) = 1e-3 m)\n", critical, underdamped);
  EXPECT_GT(critical, -1e-9);
  EXPECT_LT(underdamped, -1e-4);
  const double zeta = 0.5;
  const double overshoot = std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta));  // 0.163
  EXPECT_NEAR(underdamped, -overshoot * 1e-3, 0.03 * overshoot * 1e-3);
}

TEST(KanayamaLaw, RunsOnJets) {
  using Jet = ceres::Jet<double, 1>;
  const KanayamaGains gains{};
  const Pose q{0.1, -0.2, 0.3};
  const Pose r{0.3, 0.1, 0.5};
  const auto c = kanayama_command(q, r, 0.2, 0.1, gains);
  // Seed d/dx of the robot: dv/dx = -k1 cos(theta), the only x-dependence of v.
  const auto cj = kanayama_command(Pose_<Jet>{Jet(q.x, 0), Jet(q.y), Jet(q.theta)},
                                   Pose_<Jet>{Jet(r.x), Jet(r.y), Jet(r.theta)}, Jet(0.2), Jet(0.1), gains);
  EXPECT_DOUBLE_EQ(cj.twist.v.a, c.twist.v);
  EXPECT_DOUBLE_EQ(cj.twist.omega.a, c.twist.omega);
  EXPECT_NEAR(cj.twist.v.v[0], -gains.k1 * std::cos(q.theta), 1e-15);
}

TEST(KanayamaController, ShellCallsTheLaw) {
  KanayamaController::Options o;
  o.k1 = 1.0;
  o.k2 = 16.0;
  o.k3 = 8.0;
  KanayamaController controller(o);
  Reference ref;
  ref.pose = {0.4, 0.2, 0.2};
  ref.v = 0.2;
  ref.omega = -0.1;
  const Pose q{0.1, 0.0, -0.1};
  const TrackingOutput out = controller.command(q, ref);
  const auto law = kanayama_command(q, ref.pose, ref.v, ref.omega, KanayamaGains{1.0, 16.0, 8.0});
  EXPECT_EQ(out.command.v, law.twist.v);
  EXPECT_EQ(out.command.omega, law.twist.omega);
  EXPECT_EQ(out.error.e1, law.error.e1);
  EXPECT_EQ(out.error.e2, law.error.e2);
  EXPECT_EQ(out.error.e3, law.error.e3);
  // The default gains are critically damped: k3 = 2 sqrt(k2).
  const KanayamaController::Options defaults;
  EXPECT_DOUBLE_EQ(defaults.k3, 2.0 * std::sqrt(defaults.k2));
}

}  // namespace
}  // namespace lcform::controllers
