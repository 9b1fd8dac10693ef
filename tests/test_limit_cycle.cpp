// Tests of the pure limit-cycle math: attracting cycle, exact radial solution, rotation sense,
// Jacobian, curvature, direction rule and segment test (docs/equations.md section 5).
#include <gtest/gtest.h>

#include <cmath>

#include "lcform/planners/limit_cycle_field.hpp"

namespace lcform::planners {
namespace {

// One RK4 step of the UNnormalised field over field time h.
Vec2 rk4_field_step(Vec2 p, double s, double r_v, double h) {
  auto f = [&](Vec2 a) {
    const FieldVec<double> v = limit_cycle_field(a.x, a.y, s, r_v);
    return Vec2{v.x, v.y};
  };
  const Vec2 k1 = f(p);
  const Vec2 k2 = f(p + (0.5 * h) * k1);
  const Vec2 k3 = f(p + (0.5 * h) * k2);
  const Vec2 k4 = f(p + h * k3);
  return p + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

double exact_radius(double rho0, double r_v, double t) {
  const double c = r_v * r_v / (rho0 * rho0) - 1.0;
  return std::sqrt(r_v * r_v / (1.0 + c * std::exp(-2.0 * r_v * r_v * t)));
}

struct Flow {
  double final_radius;
  double max_radius_error;  // vs the exact solution along the way [m]
  double final_angle;       // unwrapped polar angle [rad]
};

Flow integrate(Vec2 p0, double s, double r_v, double duration, double h) {
  Vec2 p = p0;
  const double rho0 = norm(p0);
  double angle = std::atan2(p.y, p.x);
  double max_error = 0.0;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 1; k <= steps; ++k) {
    const double before = std::atan2(p.y, p.x);
    p = rk4_field_step(p, s, r_v, h);
    angle += wrap_angle(std::atan2(p.y, p.x) - before);
    max_error = std::max(max_error, std::abs(norm(p) - exact_radius(rho0, r_v, k * h)));
  }
  return {norm(p), max_error, angle};
}

TEST(LimitCycleField, CycleAttractsFromInsideAndOutsideAlongTheExactSolution) {
  const double r_v = 1.0;
  for (const double rho0 : {0.3, 0.9, 1.1, 2.0}) {
    const Flow flow = integrate({rho0 * std::cos(0.7), rho0 * std::sin(0.7)}, kClockwise, r_v, 4.0, 1e-4);
    // After 4 s of field time exp(-2 r_v^2 t) = 3e-4: the radius is at r_v to ~1e-4 |C|.
    EXPECT_NEAR(flow.final_radius, exact_radius(rho0, r_v, 4.0), 1e-10) << rho0;
    EXPECT_NEAR(flow.final_radius, r_v, 1e-3 * std::abs(r_v * r_v / (rho0 * rho0) - 1.0)) << rho0;
    EXPECT_LT(flow.max_radius_error, 1e-12) << rho0;  // measured <= 6.2e-15
  }
  // Another radius: the cycle sits at r_v, not at 1.
  const Flow flow = integrate({0.2, 0.0}, kCounterClockwise, 1.7, 3.0, 1e-4);
  EXPECT_NEAR(flow.final_radius, exact_radius(0.2, 1.7, 3.0), 1e-10);
  EXPECT_NEAR(flow.final_radius, 1.7, 1e-5);  // C exp(-2 r_v^2 t) r_v / 2 = 1.8e-6
}

TEST(LimitCycleField, ClockwiseForPlusOneCounterClockwiseForMinusOne) {
  // phi' = -s exactly: after field time T the polar angle has moved by -s T.
  const double duration = 2.5;
  const Flow cw = integrate({0.5, 0.4}, kClockwise, 1.0, duration, 1e-4);
  const Flow ccw = integrate({0.5, 0.4}, kCounterClockwise, 1.0, duration, 1e-4);
  const double phi0 = std::atan2(0.4, 0.5);
  EXPECT_NEAR(cw.final_angle, phi0 - duration, 1e-9);
  EXPECT_NEAR(ccw.final_angle, phi0 + duration, 1e-9);
}

TEST(LimitCycleField, JacobianMatchesFiniteDifferences) {
  const double h = 1e-6;
  for (const double s : {kClockwise, kCounterClockwise}) {
    for (const Vec2 p : {Vec2{0.3, -0.8}, Vec2{1.5, 0.2}, Vec2{-0.7, 0.7}}) {
      const FieldJacobian<double> j = limit_cycle_jacobian(p.x, p.y, s, 1.2);
      const auto fxp = limit_cycle_field(p.x + h, p.y, s, 1.2);
      const auto fxm = limit_cycle_field(p.x - h, p.y, s, 1.2);
      const auto fyp = limit_cycle_field(p.x, p.y + h, s, 1.2);
      const auto fym = limit_cycle_field(p.x, p.y - h, s, 1.2);
      EXPECT_NEAR(j.dfx_dx, (fxp.x - fxm.x) / (2 * h), 1e-8);
      EXPECT_NEAR(j.dfy_dx, (fxp.y - fxm.y) / (2 * h), 1e-8);
      EXPECT_NEAR(j.dfx_dy, (fyp.x - fym.x) / (2 * h), 1e-8);
      EXPECT_NEAR(j.dfy_dy, (fyp.y - fym.y) / (2 * h), 1e-8);
    }
  }
}

TEST(LimitCycleField, CurvatureMatchesHeadingChangeAlongTheNormalisedFlow) {
  const Vec2 q{0.4, -0.2};  // obstacle centre (world frame)
  const double r_v = 1.0;
  const double h = 1e-4;  // path length of each side of the central difference [m]
  for (const double s : {kClockwise, kCounterClockwise}) {
    for (const Vec2 rel : {Vec2{0.3, 0.1}, Vec2{-1.4, 0.6}, Vec2{0.0, -2.5}, Vec2{0.8, 0.8}}) {
      const Vec2 p = q + rel;
      const Vec2 hint{1.0, 0.0};
      const Vec2 ahead = rk4_unit_field_step(p, q, s, r_v, h, hint);
      const Vec2 behind = rk4_unit_field_step(p, q, s, r_v, -h, hint);
      const Vec2 da = unit_field_direction(ahead, q, s, r_v, hint);
      const Vec2 db = unit_field_direction(behind, q, s, r_v, hint);
      const double fd = wrap_angle(std::atan2(da.y, da.x) - std::atan2(db.y, db.x)) / (2.0 * h);
      const double kappa = limit_cycle_curvature(rel.x, rel.y, s, r_v);
      EXPECT_NEAR(kappa, fd, 1e-6 * (1.0 + std::abs(kappa))) << rel.x << " " << rel.y;
    }
  }
}

TEST(LimitCycleField, CurvatureOnTheCycleIsMinusSOverRv) {
  for (const double r_v : {0.5, 1.0, 2.0}) {
    for (double phi = -3.0; phi < 3.2; phi += 0.5) {
      const double x = r_v * std::cos(phi);
      const double y = r_v * std::sin(phi);
      EXPECT_NEAR(limit_cycle_curvature(x, y, kClockwise, r_v), -1.0 / r_v, 1e-12);
      EXPECT_NEAR(limit_cycle_curvature(x, y, kCounterClockwise, r_v), 1.0 / r_v, 1e-12);
    }
  }
  // The centre, where f = 0: defined as 0, not NaN.
  EXPECT_EQ(limit_cycle_curvature(0.0, 0.0, kClockwise, 1.0), 0.0);
}

TEST(LimitCycleField, FieldAtTheCentreGivesAFiniteUnitStep) {
  const Vec2 q{1.0, 2.0};
  const Vec2 d = unit_field_direction(q, q, kClockwise, 1.0, Vec2{1.0, 0.0});
  EXPECT_NEAR(norm(d), 1.0, 1e-15);
  EXPECT_NEAR(d.y, -1.0, 1e-15);  // clockwise tangent at the hint direction (1, 0)
  const Vec2 p = rk4_unit_field_step(q, q, kClockwise, 1.0, 0.002, Vec2{1.0, 0.0});
  EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
  // The direction turns fast near the centre (curvature ~ 1/rho), so the RK4
  // chord is shorter than the step; it must still leave the centre.
  EXPECT_GT(norm(p - q), 0.001);
  EXPECT_LE(norm(p - q), 0.002 + 1e-15);
}

TEST(LimitCycleGeometry, LineCoefficientsAndSignedDistance) {
  const Line l = line_through({1.0, 2.0}, {4.0, 6.0});
  EXPECT_DOUBLE_EQ(l.a, 4.0);
  EXPECT_DOUBLE_EQ(l.b, -3.0);
  EXPECT_DOUBLE_EQ(l.c, 4.0 * 2.0 - 6.0 * 1.0);
  // A point 1 m to the right of R -> G (direction (0.6, 0.8), right normal (0.8, -0.6)).
  EXPECT_NEAR(signed_distance(l, Vec2{1.0 + 0.8, 2.0 - 0.6}), 1.0, 1e-14);
  EXPECT_NEAR(signed_distance(l, Vec2{1.0 - 1.6, 2.0 + 1.2}), -2.0, 1e-14);
  EXPECT_EQ(signed_distance(line_through({1.0, 1.0}, {1.0, 1.0}), Vec2{3.0, 0.0}), 0.0);
}

TEST(LimitCycleGeometry, DirectionRuleIncludingVerticalLinesAndTie) {
  // Horizontal, heading +x: the right is -y.
  EXPECT_EQ(rotation_direction({0, 0}, {4, 0}, {2, -0.5}), kClockwise);
  EXPECT_EQ(rotation_direction({0, 0}, {4, 0}, {2, 0.5}), kCounterClockwise);
  // Vertical, heading +y: the right is +x.
  EXPECT_EQ(rotation_direction({1, 0}, {1, 4}, {1.5, 2}), kClockwise);
  EXPECT_EQ(rotation_direction({1, 0}, {1, 4}, {0.5, 2}), kCounterClockwise);
  // Vertical, heading -y: the right is -x.
  EXPECT_EQ(rotation_direction({1, 4}, {1, 0}, {1.5, 2}), kCounterClockwise);
  EXPECT_EQ(rotation_direction({1, 4}, {1, 0}, {0.5, 2}), kClockwise);
  EXPECT_NEAR(signed_distance(line_through({1, 0}, {1, 4}), {1.5, 2}), 0.5, 1e-15);
  // Tie: Q on the line, and the degenerate R == G: clockwise.
  EXPECT_EQ(rotation_direction({0, 0}, {4, 0}, {2, 0}), kClockwise);
  EXPECT_EQ(rotation_direction({1, 0}, {1, 4}, {1, 2}), kClockwise);
  EXPECT_EQ(rotation_direction({1, 1}, {1, 1}, {2, 2}), kClockwise);
}

TEST(LimitCycleGeometry, SegmentTestUsesTheSegmentNotTheLine) {
  const Vec2 r{0, 0};
  const Vec2 g{4, 0};
  EXPECT_TRUE(segment_enters_circle(r, g, {2, 0.5}, 1.0));
  EXPECT_TRUE(segment_enters_circle(r, g, {2, -0.99}, 1.0));
  EXPECT_FALSE(segment_enters_circle(r, g, {2, 1.5}, 1.0));
  // Behind the robot and beyond the target: near the line, far from the segment.
  EXPECT_FALSE(segment_enters_circle(r, g, {-2, 0.5}, 1.0));
  EXPECT_FALSE(segment_enters_circle(r, g, {6, 0.5}, 1.0));
  EXPECT_NEAR(distance_to_segment(r, g, {-2, 0.5}), std::hypot(2.0, 0.5), 1e-15);
  EXPECT_NEAR(distance_to_segment(r, g, {6, 0.5}), std::hypot(2.0, 0.5), 1e-15);
  // But an end point inside the circle counts.
  EXPECT_TRUE(segment_enters_circle(r, g, {-0.5, 0.5}, 1.0));
  EXPECT_TRUE(segment_enters_circle(r, g, {4.5, 0.5}, 1.0));
}

TEST(LimitCycleGeometry, SegmentTestTangencyAndVerticalAndDegenerate) {
  // Tangent at exactly r: touching is not entering; a hair more radius enters.
  EXPECT_EQ(distance_to_segment({0, 1}, {4, 1}, {2, 0}), 1.0);
  EXPECT_FALSE(segment_enters_circle({0, 1}, {4, 1}, {2, 0}, 1.0));
  EXPECT_TRUE(segment_enters_circle({0, 1}, {4, 1}, {2, 0}, 1.0 + 1e-12));
  // Vertical segment x = 1 from y = -3 to 3.
  EXPECT_EQ(distance_to_segment({1, -3}, {1, 3}, {0, 0}), 1.0);
  EXPECT_FALSE(segment_enters_circle({1, -3}, {1, 3}, {0, 0}, 1.0));
  EXPECT_TRUE(segment_enters_circle({1, -3}, {1, 3}, {0.5, 0}, 1.0));
  EXPECT_FALSE(segment_enters_circle({1, -3}, {1, 3}, {0.5, 5}, 1.0));  // beyond the end
  EXPECT_NEAR(distance_to_segment({1, -3}, {1, 3}, {0.5, 5}), std::hypot(0.5, 2.0), 1e-15);
  // R == G: the distance to that point.
  EXPECT_NEAR(distance_to_segment({1, 1}, {1, 1}, {4, 5}), 5.0, 1e-15);
  EXPECT_TRUE(segment_enters_circle({1, 1}, {1, 1}, {1.5, 1}, 1.0));
  EXPECT_FALSE(segment_enters_circle({1, 1}, {1, 1}, {4, 5}, 1.0));
}

TEST(LimitCycleGeometry, MisalignmentAndTargetSide) {
  EXPECT_NEAR(misalignment_to_target({0, 0}, {1, 1}, {1, 0}), kPi / 4, 1e-15);
  EXPECT_NEAR(misalignment_to_target({0, 0}, {1, -1}, {1, 0}), -kPi / 4, 1e-15);
  EXPECT_TRUE(on_target_side({1, 0.5}, {3, 0}, {0, 0}));
  EXPECT_FALSE(on_target_side({-1, 0.5}, {3, 0}, {0, 0}));
  EXPECT_FALSE(on_target_side({0, 1}, {3, 0}, {0, 0}));  // exactly abeam: not yet
}

}  // namespace
}  // namespace lcform::planners
