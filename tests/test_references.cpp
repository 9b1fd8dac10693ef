// Tests of the analytic references: each is a feasible unicycle motion (pose
// derivatives match v_r and omega_r by central differences), plus their geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "lcform/planners/analytic_curves.hpp"
#include "lcform/planners/analytic_references.hpp"
#include "lcform/planners/rounded_path.hpp"

namespace lcform::planners {
namespace {

const Pose kStart{0.5, -0.3, 0.7};

PlanningProblem problem_from(const Pose& start) {
  PlanningProblem p;
  p.leader_start = start;
  return p;
}

// Central differences of the pose against (v cos theta, v sin theta, omega) at times ts.
// `skip(t)` leaves out times next to a curvature jump.
void expect_feasible(ReferenceGenerator& gen, const std::vector<double>& ts, double h,
                     const std::function<bool(double)>& skip = {}) {
  double worst_position = 0.0;
  double worst_heading = 0.0;
  int checked = 0;
  for (const double t : ts) {
    if (skip && skip(t)) continue;
    const Reference r = gen.reference(t, kStart);
    const Reference a = gen.reference(t + h, kStart);
    const Reference b = gen.reference(t - h, kStart);
    const double vx = (a.pose.x - b.pose.x) / (2 * h);
    const double vy = (a.pose.y - b.pose.y) / (2 * h);
    const double w = wrap_angle(a.pose.theta - b.pose.theta) / (2 * h);
    worst_position = std::max(
        worst_position, std::hypot(vx - r.v * std::cos(r.pose.theta), vy - r.v * std::sin(r.pose.theta)));
    worst_heading = std::max(worst_heading, std::abs(w - r.omega));
    EXPECT_EQ(r.mode, ReferenceMode::trajectory);
    ++checked;
  }
  EXPECT_GT(checked, static_cast<int>(ts.size() / 2));
  EXPECT_LT(worst_position, 1e-7);
  EXPECT_LT(worst_heading, 1e-7);
}

std::vector<double> times(double from, double to, int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(from + (to - from) * (i + 0.5) / n);
  return out;
}

void expect_starts_at(ReferenceGenerator& gen, const Pose& start, bool with_heading) {
  const Reference r0 = gen.reference(0.0, start);
  EXPECT_NEAR(r0.pose.x, start.x, 1e-12);
  EXPECT_NEAR(r0.pose.y, start.y, 1e-12);
  if (with_heading) {
    EXPECT_NEAR(wrap_angle(r0.pose.theta - start.theta), 0.0, 1e-12);
  }
}

TEST(AnalyticReferences, LineIsFeasibleAndRelativeToTheStartHeading) {
  LineReference::Options o;
  o.speed = 0.3;
  o.heading = deg_to_rad(30.0);
  LineReference line(o);
  ASSERT_TRUE(line.setup(problem_from(kStart)).ok);
  expect_starts_at(line, kStart, false);
  expect_feasible(line, times(0.0, 20.0, 50), 1e-5);
  const Reference r = line.reference(10.0, kStart);
  EXPECT_NEAR(r.pose.theta, 0.7 + deg_to_rad(30.0), 1e-12);
  EXPECT_NEAR(std::hypot(r.pose.x - kStart.x, r.pose.y - kStart.y), 3.0, 1e-12);
  EXPECT_EQ(r.omega, 0.0);
  o.relative = false;
  LineReference absolute(o);
  ASSERT_TRUE(absolute.setup(problem_from(kStart)).ok);
  EXPECT_NEAR(absolute.reference(1.0, kStart).pose.theta, deg_to_rad(30.0), 1e-12);
}

TEST(AnalyticReferences, CircleIsFeasibleTangentToTheStartAndTurnsTheRightWay) {
  for (const bool clockwise : {false, true}) {
    CircleReference::Options o;
    o.radius = 0.8;
    o.speed = 0.25;
    o.clockwise = clockwise;
    CircleReference circle(o);
    ASSERT_TRUE(circle.setup(problem_from(kStart)).ok);
    expect_starts_at(circle, kStart, true);
    expect_feasible(circle, times(0.0, 40.0, 60), 1e-5);
    const Reference r = circle.reference(3.0, kStart);
    EXPECT_NEAR(r.omega, (clockwise ? -1.0 : 1.0) * 0.25 / 0.8, 1e-15);
    // Every point lies on the circle whose centre is radius to the start's left (or right).
    const double side = clockwise ? -1.0 : 1.0;
    const Vec2 centre{kStart.x - side * 0.8 * std::sin(kStart.theta),
                      kStart.y + side * 0.8 * std::cos(kStart.theta)};
    for (const double t : times(0.0, 40.0, 17))
      EXPECT_NEAR(norm(Vec2{circle.reference(t, kStart).pose.x, circle.reference(t, kStart).pose.y} - centre),
                  0.8, 1e-12);
    // Back at the start after one lap.
    const double lap = 2 * kPi * 0.8 / 0.25;
    EXPECT_NEAR(circle.reference(lap, kStart).pose.x, kStart.x, 1e-12);
    EXPECT_NEAR(circle.reference(lap, kStart).pose.y, kStart.y, 1e-12);
  }
}

TEST(AnalyticReferences, FigureEightIsFeasibleAndPeriodic) {
  FigureEightReference::Options o;
  o.half_width = 1.2;
  o.half_height = 0.4;
  o.period = 40.0;
  FigureEightReference eight(o);
  ASSERT_TRUE(eight.setup(problem_from(kStart)).ok);
  expect_starts_at(eight, kStart, true);
  expect_feasible(eight, times(0.0, 80.0, 200), 1e-5);
  double min_v = 1e9;
  for (const double t : times(0.0, 40.0, 400)) min_v = std::min(min_v, eight.reference(t, kStart).v);
  // |c'| >= w a |cos(w t)| or 2 w b |cos(2 w t)|: never below min(w a, 2 w b) / sqrt(2)-ish; > 0 here.
  EXPECT_GT(min_v, 0.05);
  const Reference back = eight.reference(40.0, kStart);
  EXPECT_NEAR(back.pose.x, kStart.x, 1e-12);
  EXPECT_NEAR(back.pose.y, kStart.y, 1e-12);
  // Half a period: back through the start (the crossing of the eight), heading mirrored.
  const Reference mid = eight.reference(20.0, kStart);
  EXPECT_NEAR(mid.pose.x, kStart.x, 1e-12);
  EXPECT_NEAR(mid.pose.y, kStart.y, 1e-12);
  // Extent along the start frame: the curve's x axis is at kStart.theta - atan2(2b, a).
  const double alpha = kStart.theta - std::atan2(0.8, 1.2);
  const Reference quarter = eight.reference(10.0, kStart);
  EXPECT_NEAR((quarter.pose.x - kStart.x) * std::cos(alpha) + (quarter.pose.y - kStart.y) * std::sin(alpha),
              1.2, 1e-12);
}

TEST(AnalyticReferences, WaypointsAreFeasibleWithBoundedCurvature) {
  WaypointsReference::Options o;  // defaults: (1,0), (1,1), (0,1) in the start frame, R = 0.2 m
  WaypointsReference wp(o);
  ASSERT_TRUE(wp.setup(problem_from(kStart)).ok);
  const RoundedPath& path = wp.path();
  // Three 1 m segments, two 90-degree corners: 3 - 4 R + 2 (pi/2) R.
  EXPECT_NEAR(path.length, 3.0 - 4 * 0.2 + kPi * 0.2, 1e-12);
  ASSERT_EQ(path.pieces.size(), 5u);
  expect_starts_at(wp, kStart, true);
  const double duration = path.length / o.speed;
  auto near_junction = [&](double t) {
    for (const PathPiece& piece : path.pieces)
      if (std::abs(t - piece.s0 / o.speed) < 1e-4) return true;
    return false;
  };
  expect_feasible(wp, times(0.0, duration, 300), 1e-5, near_junction);
  double max_omega = 0.0;
  for (const double t : times(0.0, duration, 1000))
    max_omega = std::max(max_omega, std::abs(wp.reference(t, kStart).omega));
  EXPECT_NEAR(max_omega, o.speed / o.turn_radius, 1e-12);
  // Heading is continuous across every junction.
  for (const PathPiece& piece : path.pieces) {
    const double t = piece.s0 / o.speed;
    EXPECT_NEAR(
        wrap_angle(wp.reference(t + 1e-9, kStart).pose.theta - wp.reference(t - 1e-9, kStart).pose.theta),
        0.0, 1e-6);
  }
  // Ends exactly at the last waypoint (start frame (0, 1)) and holds still.
  const Reference end = wp.reference(duration + 5.0, kStart);
  EXPECT_NEAR(end.pose.x, kStart.x - std::sin(kStart.theta), 1e-12);
  EXPECT_NEAR(end.pose.y, kStart.y + std::cos(kStart.theta), 1e-12);
  EXPECT_EQ(end.mode, ReferenceMode::arrived);
  EXPECT_EQ(end.v, 0.0);
  // The rounded corner passes R (1/cos(45 deg) - 1) = 0.0828 m inside the corner point.
  double closest = 1e9;
  const Vec2 corner{kStart.x + std::cos(kStart.theta), kStart.y + std::sin(kStart.theta)};
  for (const double t : times(0.0, duration, 20000)) {
    const Reference r = wp.reference(t, kStart);
    closest = std::min(closest, norm(Vec2{r.pose.x, r.pose.y} - corner));
  }
  EXPECT_NEAR(closest, 0.2 * (std::sqrt(2.0) - 1.0), 1e-6);
}

TEST(RoundedPath, RejectsReversalsTightCornersAndTooFewPoints) {
  EXPECT_FALSE(build_rounded_path({{0, 0}, {1, 0}, {0, 0}}, 0.1).ok);              // reversal
  EXPECT_FALSE(build_rounded_path({{0, 0}, {0.1, 0}, {0.1, 1}, {1, 1}}, 0.2).ok);  // arcs do not fit
  EXPECT_FALSE(build_rounded_path({{0, 0}, {0, 0}}, 0.2).ok);                      // one distinct point
  EXPECT_FALSE(build_rounded_path({{0, 0}, {1, 0}}, 0.0).ok);                      // no radius
  const RoundedPath straight = build_rounded_path({{0, 0}, {1, 0}, {1, 0}, {2, 0}}, 0.2);
  ASSERT_TRUE(straight.ok) << straight.message;
  EXPECT_NEAR(straight.length, 2.0, 1e-15);  // repeated point dropped, collinear corner needs no arc
  // Exactly fitting arcs (tangent lengths R tan 45 = 0.5 on a 1 m segment).
  EXPECT_TRUE(build_rounded_path({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 0.5).ok);
}

TEST(RoundedPath, ArcPieceIsExact) {
  const PathPiece arc{{0.0, 0.0}, 0.0, 1.0 / 0.5, 0.5 * kPi / 2, 0.0};  // quarter circle, R = 0.5, left
  const PathSample end = sample_piece(arc, arc.length);
  EXPECT_NEAR(end.pose.x, 0.5, 1e-15);
  EXPECT_NEAR(end.pose.y, 0.5, 1e-15);
  EXPECT_NEAR(end.pose.theta, kPi / 2, 1e-15);
}

TEST(AnalyticCurves, TemplatedSamplesAgreeWithTheShells) {
  const CurveSample<double> c = figure_eight_sample(kStart, 1.0, 0.5, 60.0, 7.0);
  FigureEightReference eight(FigureEightReference::Options{});
  ASSERT_TRUE(eight.setup(problem_from(kStart)).ok);
  const Reference r = eight.reference(7.0, kStart);
  EXPECT_EQ(c.pose.x, r.pose.x);
  EXPECT_EQ(c.omega, r.omega);
}

}  // namespace
}  // namespace lcform::planners
