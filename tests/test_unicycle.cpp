// The unicycle integrators and the differential drive (docs/equations.md section 1).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lcform/core/drive.hpp"
#include "lcform/core/unicycle.hpp"

namespace lcform {
namespace {

// A sequence of held commands that changes every 0.1 s.
Twist command_at(int segment) {
  return {0.2 + 0.1 * std::sin(0.7 * segment), 1.5 * std::cos(1.3 * segment)};
}

// Integrates 2 s of piecewise-constant commands with n sub-steps per 0.1 s segment.
Pose run(Integrator method, int substeps) {
  Pose q{0.1, -0.2, 0.3};
  const double dt = 0.1 / substeps;
  for (int segment = 0; segment < 20; ++segment)
    for (int k = 0; k < substeps; ++k) q = integrate(method, q, command_at(segment), dt);
  return q;
}

double distance(const Pose& a, const Pose& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                   wrap_angle(a.theta - b.theta) * wrap_angle(a.theta - b.theta));
}

TEST(Unicycle, ExactStepIsTheArc) {
  // Constant turn: the centre moves on a circle of radius v/omega.
  const Pose q0{1.0, 2.0, 0.4};
  const Twist u{0.3, 0.8};
  const double R = u.v / u.omega;
  const Vec2 centre{q0.x - R * std::sin(q0.theta), q0.y + R * std::cos(q0.theta)};
  Pose q = q0;
  for (int k = 0; k < 1000; ++k) q = integrate_exact(q, u, 0.01);
  const double theta = q0.theta + u.omega * 10.0;
  EXPECT_NEAR(q.x, centre.x + R * std::sin(theta), 1e-12);
  EXPECT_NEAR(q.y, centre.y - R * std::cos(theta), 1e-12);
  EXPECT_NEAR(wrap_angle(q.theta - theta), 0.0, 1e-12);
}

TEST(Unicycle, ExactStepIsExactForStraightMotion) {
  const Pose q = integrate_exact(Pose{0, 0, 0.5}, Twist{0.2, 0.0}, 3.0);
  EXPECT_NEAR(q.x, 0.6 * std::cos(0.5), 1e-15);
  EXPECT_NEAR(q.y, 0.6 * std::sin(0.5), 1e-15);
}

TEST(Unicycle, Rk4ConvergesAtFourthOrderAgainstTheExactArc) {
  // The exact step is exact for every sub-step count: its result is the reference.
  const Pose exact = run(Integrator::exact, 1);
  EXPECT_LT(distance(exact, run(Integrator::exact, 8)), 1e-12);
  std::vector<double> errors;
  for (int n : {1, 2, 4, 8}) errors.push_back(distance(run(Integrator::rk4, n), exact));
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const double ratio = errors[i] / errors[i + 1];
    EXPECT_GT(ratio, 13.0) << "halving dt from level " << i;
    EXPECT_LT(ratio, 19.0) << "halving dt from level " << i;
  }
  EXPECT_GT(errors[0], 1e-9);  // the test has something to measure
}

TEST(Drive, WheelSpeedsRoundTrip) {
  const double r = 0.05;  // half the wheel separation
  const Twist u{0.3, -2.0};
  const WheelSpeeds w = to_wheels(u, r);
  EXPECT_DOUBLE_EQ(w.right, 0.3 + r * -2.0);
  EXPECT_DOUBLE_EQ(w.left, 0.3 - r * -2.0);
  const Twist back = from_wheels(w, r);
  EXPECT_NEAR(back.v, u.v, 1e-15);
  EXPECT_NEAR(back.omega, u.omega, 1e-14);
}

TEST(Drive, WheelSaturationKeepsTheCurvature) {
  DriveLimits limits;
  limits.wheel_speed_max = 0.5;
  const Twist cmd{0.45, 3.0};  // right wheel 0.6 m/s
  const auto out = apply_limits(cmd, cmd, 0.01, limits, 0.05);
  EXPECT_EQ(out.flags, kLimitWheel);
  const WheelSpeeds w = to_wheels(out.applied, 0.05);
  EXPECT_NEAR(std::max(std::abs(w.left), std::abs(w.right)), 0.5, 1e-15);
  EXPECT_NEAR(out.applied.omega / out.applied.v, cmd.omega / cmd.v, 1e-12);
}

TEST(Drive, SpeedLimitsScaleBothAndKeepTheCurvature) {
  DriveLimits limits;
  limits.v_max = 0.2;
  limits.omega_max = 1.0;
  const Twist cmd{0.4, 1.0};
  const auto out = apply_limits(cmd, cmd, 0.01, limits, 0.05);
  EXPECT_EQ(out.flags, kLimitSpeed);
  EXPECT_NEAR(out.applied.v, 0.2, 1e-15);
  EXPECT_NEAR(out.applied.omega, 0.5, 1e-15);
}

TEST(Drive, AccelerationLimitsAgainstThePreviousCommand) {
  DriveLimits limits;
  limits.accel_max = 1.0;
  limits.angular_accel_max = 10.0;
  const auto out = apply_limits(Twist{0.2, -1.0}, Twist{0.0, 0.0}, 0.01, limits, 0.05);
  EXPECT_EQ(out.flags, kLimitAccel);
  EXPECT_NEAR(out.applied.v, 0.01, 1e-15);
  EXPECT_NEAR(out.applied.omega, -0.1, 1e-15);
}

TEST(Drive, NoLimitLeavesTheCommandAlone) {
  const Twist cmd{0.2, 0.3};
  const auto out = apply_limits(cmd, Twist{}, 0.01, DriveLimits{}, 0.05);
  EXPECT_EQ(out.flags, kLimitNone);
  EXPECT_EQ(out.applied.v, cmd.v);
  EXPECT_EQ(out.applied.omega, cmd.omega);
}

TEST(Angles, WrapToHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(deg_to_rad(260.0)), deg_to_rad(-100.0), 1e-15);
  EXPECT_NEAR(wrap_angle(0.25), 0.25, 1e-16);
}

}  // namespace
}  // namespace lcform
