// The CBF safety filter (docs/equations.md section 14): the two-variable QP
// against brute force, the filter's untouched commands where nothing binds,
// the barrier kept non-negative on a head-on approach, the drive limits, the
// infeasible fallback, and its exact derivative on Jets; a robot with every
// drive limit fills the lines to their capacity exactly (issue 23), directly
// and through the simulator with more neighbours than the filter keeps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "lcform/controllers/cbf_filter.hpp"
#include "lcform/controllers/half_plane_qp.hpp"
#include "lcform/core/scenario_io.hpp"
#include "lcform/core/simulator.hpp"
#include "lcform/core/unicycle.hpp"
#include "lcform/experiments/strategies.hpp"

namespace lcform::controllers {
namespace {

using Line = QpLine<double>;
using V = QpVec<double>;

Line half_plane(double nx, double ny, double beta) {
  const double l = std::hypot(nx, ny);
  nx /= l;
  ny /= l;
  beta /= l;
  return Line{{beta * nx, beta * ny}, {ny, -nx}};
}

bool feasible(const std::vector<Line>& lines, double radius, V z, double tol) {
  if (std::hypot(z.x, z.y) > radius + tol) return false;
  for (const Line& l : lines)
    if (l.direction.x * (z.y - l.point.y) - l.direction.y * (z.x - l.point.x) < -tol) return false;
  return true;
}

/// The exact optimum by enumeration of every candidate active set of at most
/// two constraints, the disc |z| <= radius among them.
std::optional<V> brute_force(const std::vector<Line>& lines, double radius, V target) {
  const double target_norm = std::hypot(target.x, target.y);
  std::vector<V> candidates{target, {target.x * radius / target_norm, target.y * radius / target_norm}};
  for (const Line& l : lines) {
    const double t = (target.x - l.point.x) * l.direction.x + (target.y - l.point.y) * l.direction.y;
    candidates.push_back({l.point.x + t * l.direction.x, l.point.y + t * l.direction.y});
    // The line's two points on the circle (a line far from the origin binds with the disc).
    const double along = l.point.x * l.direction.x + l.point.y * l.direction.y;
    const double discriminant = along * along + radius * radius - (l.point.x * l.point.x + l.point.y * l.point.y);
    if (discriminant < 0.0) continue;
    for (const double s : {-along - std::sqrt(discriminant), -along + std::sqrt(discriminant)})
      candidates.push_back({l.point.x + s * l.direction.x, l.point.y + s * l.direction.y});
  }
  for (std::size_t i = 0; i < lines.size(); ++i)
    for (std::size_t j = i + 1; j < lines.size(); ++j) {
      const Line& a = lines[i];
      const Line& b = lines[j];
      const double den = a.direction.x * b.direction.y - a.direction.y * b.direction.x;
      if (std::abs(den) < 1e-12) continue;
      const double s = (b.direction.x * (a.point.y - b.point.y) - b.direction.y * (a.point.x - b.point.x)) / den;
      candidates.push_back({a.point.x + s * a.direction.x, a.point.y + s * a.direction.y});
    }
  std::optional<V> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const V& c : candidates) {
    if (!feasible(lines, radius, c, 1e-9)) continue;
    const double d = std::hypot(c.x - target.x, c.y - target.y);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

TEST(HalfPlaneQp, MatchesBruteForceOnRandomPrograms) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int solved = 0, infeasible = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int m = 1 + trial % 12;
    std::vector<Line> lines;
    // One draw per statement: the order of a call's arguments is unspecified
    // (g++ and clang draw them in opposite orders).
    for (int k = 0; k < m; ++k) {
      const double nx = u(rng);
      const double ny = u(rng);
      const double beta = 0.6 * u(rng);
      lines.push_back(half_plane(nx, ny, beta));
    }
    const double target_x = 2.0 * u(rng);
    const double target_y = 2.0 * u(rng);
    const V target{target_x, target_y};
    const double radius = 5.0;  // binds where a nearly degenerate draw puts a line far out
    V z;
    const std::size_t failed = solve_half_plane_qp<double>(lines, radius, target, false, z);
    const auto expected = brute_force(lines, radius, target);
    if (failed < lines.size()) {
      // Infeasible: then brute force finds nothing either.
      EXPECT_FALSE(expected.has_value()) << "trial " << trial;
      ++infeasible;
      continue;
    }
    ASSERT_TRUE(expected.has_value()) << "trial " << trial;
    EXPECT_NEAR(z.x, expected->x, 1e-9) << "trial " << trial;
    EXPECT_NEAR(z.y, expected->y, 1e-9) << "trial " << trial;
    ++solved;
  }
  EXPECT_GT(solved, 1000);
  EXPECT_GT(infeasible, 100);
}

TEST(HalfPlaneQp, LeastViolatingPointMinimisesTheWorstViolation) {
  // Two soft lines that exclude each other: z.x >= 1 and z.x <= -1; with the
  // hard line z.y <= 0.5 the least violation (1 for both) is on x = 0.
  std::vector<Line> lines{half_plane(0.0, -1.0, -0.5), half_plane(1.0, 0.0, 1.0), half_plane(-1.0, 0.0, 1.0)};
  V z;
  const std::size_t failed = solve_half_plane_qp<double>(lines, 3.0, V{0.2, 0.1}, false, z);
  ASSERT_EQ(failed, 2u);
  std::vector<Line> scratch(lines.size());
  const double worst = least_violating<double>(lines, 1, failed, 3.0, scratch, z);
  EXPECT_NEAR(worst, 1.0, 1e-12);
  EXPECT_NEAR(z.x, 0.0, 1e-12);
  EXPECT_LE(z.y, 0.5 + 1e-12);
}

SafetyFilterSetup robot_setup() {
  SafetyFilterSetup s;
  s.radius = 0.05;
  s.head_offset = 0.05;
  s.half_wheel_separation = 0.05;
  s.dt = 0.01;
  return s;
}

CbfFilter make_filter(double delta = 0.05, double gain = 3.0, const SafetyFilterSetup& setup = robot_setup()) {
  CbfFilter::Options o;
  o.safety_distance = delta;
  o.gain = gain;
  CbfFilter f(o);
  f.setup(setup);
  return f;
}

FilterNeighbour_<double> disc(double x, double y, double vx, double vy, double radius) {
  FilterNeighbour_<double> n;
  n.x = x;
  n.y = y;
  n.vx = vx;
  n.vy = vy;
  n.radius = radius;
  return n;
}

TEST(CbfFilter, LeavesTheCommandUntouchedWhereNoBarrierBinds) {
  CbfFilter f = make_filter();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // Neighbours far away or moving away: nothing binds.
    std::vector<FilterNeighbour_<double>> nbs;
    for (int k = 0; k < 5; ++k) {
      const double a = kPi * u(rng), r = 0.8 + 0.2 * std::abs(u(rng));
      nbs.push_back(disc(r * std::cos(a), r * std::sin(a), 0.2 * std::cos(a), 0.2 * std::sin(a), 0.1));
    }
    SafetyFilterInput_<double> in;
    in.pose = {0.01 * u(rng), 0.01 * u(rng), kPi * u(rng)};
    in.nominal = {0.3 * u(rng), 2.0 * u(rng)};
    in.neighbours = nbs;
    const auto out = f.filter(in);
    if (out.flags != kFilterNone) continue;
    ++checked;
    // Bit for bit: the same doubles, not a value rebuilt from (v, d omega).
    EXPECT_EQ(std::memcmp(&out.command, &in.nominal, sizeof(Twist)), 0);
  }
  EXPECT_GT(checked, 1900);
}

TEST(CbfFilter, ProjectsOntoOneActiveBarrierExactly) {
  // A disc straight ahead: the command is the projection of z0 onto the barrier's line.
  CbfFilter f = make_filter(0.05, 3.0);
  const auto nb = disc(0.5, 0.0, 0.0, 0.0, 0.1);
  SafetyFilterInput_<double> in;
  in.pose = {0.0, 0.0, 0.0};
  in.nominal = {1.0, 0.0};
  in.neighbours = std::span(&nb, 1);
  const auto out = f.filter(in);
  ASSERT_EQ(out.flags, kFilterActed);
  // h = (0.05, 0); p = h - c = (-0.45, 0); D = 0.05 + 0.05 + 0.1 + 0.05 = 0.25;
  // B = 0.2025 - 0.0625 = 0.14; a = (-0.9, 0); b = -3 * 0.14 = -0.42: -0.9 v >= -0.42.
  EXPECT_NEAR(out.command.v, 0.42 / 0.9, 1e-14);
  EXPECT_NEAR(out.command.omega, 0.0, 1e-14);
  EXPECT_NEAR(out.min_margin, 0.45 - 0.25, 1e-15);
}

TEST(CbfFilter, RespectsTheDriveLimitsWhenItActs) {
  SafetyFilterSetup s = robot_setup();
  s.limits.v_max = 0.3;
  s.limits.omega_max = 2.0;
  s.limits.accel_max = 1.0;
  s.limits.wheel_speed_max = 0.35;
  CbfFilter f = make_filter(0.05, 3.0, s);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int acted = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<FilterNeighbour_<double>> nbs;
    for (int k = 0; k < 3; ++k) {
      const double draws[4] = {0.4 * u(rng), 0.4 * u(rng), 0.3 * u(rng), 0.3 * u(rng)};  // in order, for every compiler
      nbs.push_back(disc(draws[0], draws[1], draws[2], draws[3], 0.05));
    }
    SafetyFilterInput_<double> in;
    in.pose = {0.0, 0.0, kPi * u(rng)};
    in.previous = {0.25 * u(rng), 1.5 * u(rng)};
    in.nominal = {in.previous.v + 0.005 * u(rng), in.previous.omega};
    in.neighbours = nbs;
    const auto out = f.filter(in);
    ASSERT_TRUE(std::isfinite(out.command.v) && std::isfinite(out.command.omega));
    if (!(out.flags & kFilterActed)) continue;
    ++acted;
    const double tol = 1e-9;
    EXPECT_LE(std::abs(out.command.v), 0.3 + tol);
    EXPECT_LE(std::abs(out.command.omega), 2.0 + tol);
    EXPECT_LE(std::abs(out.command.v - in.previous.v), 1.0 * s.dt + tol);
    EXPECT_LE(std::abs(out.command.v) + 0.05 * std::abs(out.command.omega), 0.35 + tol);
  }
  EXPECT_GT(acted, 500);
}

/// Every drive limit (docs/equations.md section 8), each finite: the filter
/// writes all its hard lines.
SafetyFilterSetup every_limit_setup() {
  SafetyFilterSetup s = robot_setup();
  s.limits.v_max = 0.3;               // [m/s]
  s.limits.omega_max = 2.0;           // [rad/s]
  s.limits.accel_max = 1.0;           // [m/s^2]: 0.01 m/s a step
  s.limits.angular_accel_max = 20.0;  // [rad/s^2]: 0.2 rad/s a step
  s.limits.wheel_speed_max = 0.35;    // [m/s]
  return s;
}

/// The filtered command `u` meets each of the five limits about `previous`
/// (the lines are in z = (v, d omega): 1e-9 m/s there).
void expect_within_every_limit(const Twist& u, const Twist& previous, const DriveLimits& l, double dt, double r,
                               double d) {
  const double tol = 1e-9, omega_tol = tol / d;
  EXPECT_LE(std::abs(u.v), l.v_max + tol);
  EXPECT_LE(std::abs(u.omega), l.omega_max + omega_tol);
  EXPECT_LE(std::abs(u.v - previous.v), l.accel_max * dt + tol);
  EXPECT_LE(std::abs(u.omega - previous.omega), l.angular_accel_max * dt + omega_tol);
  EXPECT_LE(std::abs(u.v) + r * std::abs(u.omega), l.wheel_speed_max + tol);
}

TEST(CbfFilter, LineCapacityCountsEveryDriveLimitAndEveryNeighbour) {
  // Hard lines: |v| 2, |omega| 2, acceleration 2, angular acceleration 2,
  // wheels 4 (|v +- r omega|, both signs) = 12; then one per neighbour.
  for (std::size_t n = 0; n < 5; ++n) EXPECT_EQ(cbf_line_capacity(n), 12u + n) << n;
}

TEST(CbfFilter, EveryDriveLimitFillsTheLinesToTheirCapacityExactly) {
  // Every limit finite and every neighbour a line (none degenerate): the law
  // writes exactly cbf_line_capacity(n) lines, into a vector of exactly that
  // size (an off-by-one writes past it: AddressSanitizer's heap-buffer-overflow).
  const SafetyFilterSetup s = every_limit_setup();
  const CbfParams_<double> params{0.05, 3.0, 1.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Line unwritten{{nan, nan}, {nan, nan}};
  for (const double far : {0.0, 1.0}) {  // the discs binding, and far away (the law's command untouched)
    const FilterNeighbour_<double> nbs[] = {disc(0.3 + far, 0.0, -0.2, 0.0, 0.05), disc(0.0, 0.3 + far, 0.0, 0.0, 0.05),
                                            disc(-0.3 - far, 0.1, 0.2, 0.0, 0.05)};
    SafetyFilterInput_<double> in;
    in.pose = {0.0, 0.0, 0.0};
    in.previous = {0.2, 0.5};
    in.nominal = {0.2, 0.5};
    in.neighbours = nbs;
    std::vector<Line> lines(cbf_line_capacity(in.neighbours.size()), unwritten);
    std::vector<Line> scratch(cbf_line_capacity(in.neighbours.size()));
    const auto out = cbf_filter_command<double>(params, s, in, lines, scratch);
    std::size_t written = 0;
    for (const Line& l : lines) written += std::isnan(l.point.x) ? 0 : 1;
    EXPECT_EQ(written, lines.size()) << "far " << far;
    EXPECT_EQ(out.flags != kFilterNone, far == 0.0) << "far " << far;
    expect_within_every_limit(out.command, in.previous, s.limits, s.dt, s.half_wheel_separation, s.head_offset);
  }
}

TEST(CbfFilter, DirectCallWithEveryDriveLimitRespectsEachOfThem) {
  // Random binding neighbours, 0 to 4 of them, each call with lines and
  // scratch of exactly cbf_line_capacity(n): where the filter acts, its
  // command meets every one of the five limits (the QP keeps the hard lines).
  const SafetyFilterSetup s = every_limit_setup();
  const CbfParams_<double> params{0.05, 3.0, 1.0};
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int acted = 0, infeasible = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<FilterNeighbour_<double>> nbs;
    for (int k = 0; k < trial % 5; ++k) {
      const double draws[4] = {0.4 * u(rng), 0.4 * u(rng), 0.3 * u(rng), 0.3 * u(rng)};  // in order, for every compiler
      nbs.push_back(disc(draws[0], draws[1], draws[2], draws[3], 0.05));
    }
    SafetyFilterInput_<double> in;
    const double theta = kPi * u(rng);
    in.pose = {0.0, 0.0, theta};
    const double pv = 0.2 * u(rng);
    const double pw = 2.0 * u(rng);
    in.previous = {pv, pw};  // within every limit: |v| + r |omega| <= 0.3
    const double nv = 0.01 * u(rng);
    const double nw = 0.2 * u(rng);
    in.nominal = {pv + nv, pw + nw};
    in.neighbours = nbs;
    std::vector<Line> lines(cbf_line_capacity(nbs.size()));
    std::vector<Line> scratch(cbf_line_capacity(nbs.size()));
    const auto out = cbf_filter_command<double>(params, s, in, lines, scratch);
    ASSERT_TRUE(std::isfinite(out.command.v) && std::isfinite(out.command.omega)) << "trial " << trial;
    if (!(out.flags & kFilterActed)) continue;
    ++acted;
    infeasible += (out.flags & kFilterInfeasible) ? 1 : 0;
    SCOPED_TRACE(trial);
    expect_within_every_limit(out.command, in.previous, s.limits, s.dt, s.half_wheel_separation, s.head_offset);
  }
  // Both ways the filter acts (seed 29: 779 acted, 753 of them infeasible):
  EXPECT_GT(acted - infeasible, 10);  // the QP's optimum keeps the limits
  EXPECT_GT(infeasible, 300);         // and so does the least-violating point
}

#ifndef NDEBUG
TEST(CbfFilterDeathTest, UndersizedLinesFailLoudlyWhereAssertionsAreOn) {
  // With assertions on (the sanitizer tree, CMAKE_BUILD_TYPE=None): one line
  // fewer than the capacity aborts, naming it, before anything is written.
  const SafetyFilterSetup s = every_limit_setup();
  const FilterNeighbour_<double> nb = disc(0.3, 0.0, 0.0, 0.0, 0.05);
  SafetyFilterInput_<double> in;
  in.neighbours = std::span(&nb, 1);
  std::vector<Line> lines(cbf_line_capacity(1) - 1);
  std::vector<Line> scratch(cbf_line_capacity(1));
  EXPECT_DEATH(cbf_filter_command<double>(CbfParams_<double>{}, s, in, lines, scratch), "cbf_line_capacity");
}
#endif

/// Checks every frame of a run (called once a step): where a robot's filter acted, its filtered
/// command meets each of the robot's five limits about the command it sent
/// the step before (zero at the first).
class EveryLimitObserver final : public StepObserver {
 public:
  void on_step(const Simulator& sim, const StepFrame& frame) override {
    const Scenario& sc = sim.scenario();
    previous_.resize(frame.robots.size());
    for (std::size_t i = 0; i < frame.robots.size(); ++i) {
      const RobotFrame& rf = frame.robots[i];
      const RobotSpec& spec = sc.robots[i];
      // Every robot sees the other team's three robots (more than max_neighbours).
      if (std::isfinite(rf.filter_margin)) ++sensed;
      if (rf.filter_flags & kFilterActed) {
        ++acted;
        SCOPED_TRACE("step " + std::to_string(frame.step) + " robot " + std::to_string(i));
        expect_within_every_limit(rf.filtered, previous_[i], spec.limits, sc.simulation.dt,
                                  spec.half_wheel_separation(), spec.head_offset);
      }
      previous_[i] = rf.limited;
    }
    ++steps;
  }
  long steps = 0, sensed = 0, acted = 0;

 private:
  std::vector<Twist> previous_;
};

TEST(CbfFilter, FullRunWithEveryDriveLimitAndMoreNeighboursThanItKeeps) {
  // two_formations.yaml (two 3-robot teams head on) with all five limits on
  // every robot and a filter that keeps only the nearest neighbour of the
  // three it senses (sensing_range 10 m: the other team, all run long).
  LoadOptions options;
  for (const char* set : {"robot_defaults.limits={v_max: 0.5, omega_max: 4.0, accel_max: 1.0, angular_accel_max: 20.0, "
                          "wheel_speed_max: 0.6}",
                          "robot_defaults.safety_filter={type: cbf, safety_distance: 0.05, gain: 3.0, sensing_range: "
                          "10.0, max_neighbours: 1}",
                          "simulation.duration=30"})
    options.overrides.push_back(parse_override(set));
  const Scenario sc = load_scenario_file(std::string(LCFORM_SOURCE_DIR) + "/experiments/scenarios/two_formations.yaml",
                                         experiments::strategies(), options);
  ASSERT_EQ(sc.robots.size(), 6u);
  for (const RobotSpec& r : sc.robots) {
    ASSERT_EQ(r.limits.angular_accel_max, 20.0);
    ASSERT_EQ(r.limits.wheel_speed_max, 0.6);
  }
  Simulator sim(sc, experiments::strategies());
  EveryLimitObserver check;
  StepObserver* observers[] = {&check};
  sim.run(observers);
  EXPECT_NE(sim.status(), RunStatus::invalid) << sim.end_reason();
  EXPECT_GT(check.steps, 2000);
  EXPECT_EQ(check.sensed, 6 * check.steps);  // a neighbour at every step of every robot
  EXPECT_GT(check.acted, 1000);  // 1704 robot-steps (the run reaches at t = 24.76 s)
}

TEST(CbfFilter, InfeasibleSqueezeFallsBackFlaggedAndFinite) {
  // Two discs closing in from ahead and behind faster than the robot may move.
  SafetyFilterSetup s = robot_setup();
  s.limits.v_max = 0.1;
  s.limits.omega_max = 1.0;
  CbfFilter f = make_filter(0.05, 3.0, s);
  const FilterNeighbour_<double> nbs[] = {disc(0.35, 0.0, -1.0, 0.0, 0.1), disc(-0.3, 0.0, 1.0, 0.0, 0.1)};
  SafetyFilterInput_<double> in;
  in.pose = {0.0, 0.0, 0.0};
  in.nominal = {0.05, 0.0};
  in.neighbours = nbs;
  const auto out = f.filter(in);
  EXPECT_EQ(out.flags, kFilterActed | kFilterInfeasible);
  EXPECT_TRUE(std::isfinite(out.command.v) && std::isfinite(out.command.omega));
  EXPECT_LE(std::abs(out.command.v), 0.1 + 1e-12);
  EXPECT_LE(std::abs(out.command.omega), 1.0 + 1e-12);
}

/// Two robots drive straight at each other; each filters its command against
/// the other, a reciprocal neighbour: the disc of radius r + d about its head
/// point. The barrier B = |h_0 - h_1|^2 - D^2, D = 2 (r + d) + delta, never
/// goes below zero.
double head_on_min_barrier(double speed, double dt, double offset_y, double* closest) {
  SafetyFilterSetup s = robot_setup();
  s.dt = dt;
  CbfFilter f[2] = {make_filter(0.05, 3.0, s), make_filter(0.05, 3.0, s)};
  Pose pose[2] = {{0.0, 0.0, 0.0}, {3.0, offset_y, kPi}};
  Twist applied[2] = {{speed, 0.0}, {speed, 0.0}};
  const double reach = 0.05 + 0.05 + 0.1 + 0.05;
  double min_b = std::numeric_limits<double>::infinity();
  *closest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < static_cast<int>(20.0 / dt); ++k) {
    Twist next[2];
    for (int i = 0; i < 2; ++i) {
      const int j = 1 - i;
      auto nb = disc(pose[j].x + 0.05 * std::cos(pose[j].theta), pose[j].y + 0.05 * std::sin(pose[j].theta), 0.0,
                     0.0, 0.1);
      nb.reciprocal = true;
      SafetyFilterInput_<double> in;
      in.pose = pose[i];
      in.nominal = {speed, 0.0};
      in.previous = applied[i];
      in.neighbours = std::span(&nb, 1);
      next[i] = f[i].filter(in).command;
    }
    for (int i = 0; i < 2; ++i) {
      applied[i] = next[i];
      pose[i] = integrate(Integrator::rk4, pose[i], applied[i], dt);
    }
    for (int i = 0; i < 2; ++i) {
      const int j = 1 - i;
      const double hx = pose[i].x + 0.05 * std::cos(pose[i].theta), hy = pose[i].y + 0.05 * std::sin(pose[i].theta);
      const double dx = hx - pose[j].x - 0.05 * std::cos(pose[j].theta), dy = hy - pose[j].y - 0.05 * std::sin(pose[j].theta);
      min_b = std::min(min_b, dx * dx + dy * dy - reach * reach);
    }
    *closest = std::min(*closest, std::hypot(pose[0].x - pose[1].x, pose[0].y - pose[1].y) - 0.1);
  }
  return min_b;
}

TEST(CbfFilter, HeadOnApproachKeepsTheBarrierNonNegative) {
  for (const double dt : {0.01, 0.05}) {
    for (const double offset : {0.0, 0.02}) {
      double closest = 0.0;
      const double min_b = head_on_min_barrier(0.3, dt, offset, &closest);
      EXPECT_GE(min_b, 0.0) << "dt " << dt << " offset " << offset;
      EXPECT_GT(closest, 0.05) << "dt " << dt << " offset " << offset;  // the footprints keep their safety distance
    }
  }
}

TEST(CbfFilter, BacksAwayFromAnObstacleThatKeepsComing) {
  // A disc obstacle drives at the robot at 0.2 m/s (its exact velocity is
  // known): the robot, asked to go on at 0.3 m/s, ends up reversing, and
  // B = |h - c|^2 - D^2 stays non-negative.
  for (const double dt : {0.01, 0.1}) {
    SafetyFilterSetup s = robot_setup();
    s.dt = dt;
    CbfFilter f = make_filter(0.05, 3.0, s);
    Pose pose{0.0, 0.0, 0.0};
    const double reach = 0.05 + 0.05 + 0.2 + 0.05;
    double min_b = std::numeric_limits<double>::infinity(), min_v = 0.0;
    for (int k = 0; k < static_cast<int>(15.0 / dt); ++k) {
      const double t = k * dt;
      const auto nb = disc(3.0 - 0.2 * t, 0.0, -0.2, 0.0, 0.2);
      SafetyFilterInput_<double> in;
      in.pose = pose;
      in.nominal = {0.3, 0.0};
      in.neighbours = std::span(&nb, 1);
      const Twist u = f.filter(in).command;
      min_v = std::min(min_v, u.v);
      pose = integrate(Integrator::rk4, pose, u, dt);
      const double dx = pose.x + 0.05 - (3.0 - 0.2 * (t + dt)), dy = pose.y;
      min_b = std::min(min_b, dx * dx + dy * dy - reach * reach);
    }
    EXPECT_GE(min_b, 0.0) << "dt " << dt;
    EXPECT_LT(min_v, -0.19) << "dt " << dt;  // it backs away at nearly the obstacle's speed
  }
}

TEST(CbfFilter, JetDerivativeOfTheGainMatchesCentralDifferences) {
  const auto nb_d = disc(0.5, 0.1, -0.1, 0.0, 0.1);
  auto filtered = [&](double gain) {
    CbfFilter f = make_filter(0.05, gain);
    SafetyFilterInput_<double> in;
    in.pose = {0.0, 0.0, 0.1};
    in.nominal = {0.5, 0.3};
    in.neighbours = std::span(&nb_d, 1);
    return f.filter(in).command;
  };
  CbfFilter_<Jet>::Options o;
  o.gain = Jet(3.0, 0);
  CbfFilter_<Jet> f(o);
  f.setup(robot_setup());
  FilterNeighbour_<Jet> nb;
  nb.x = Jet(0.5);
  nb.y = Jet(0.1);
  nb.vx = Jet(-0.1);
  nb.vy = Jet(0.0);
  nb.radius = 0.1;
  SafetyFilterInput_<Jet> in;
  in.pose = {Jet(0.0), Jet(0.0), Jet(0.1)};
  in.nominal = {Jet(0.5), Jet(0.3)};
  in.neighbours = std::span(&nb, 1);
  const auto out = f.filter(in);
  ASSERT_EQ(out.flags, kFilterActed);
  const double h = 1e-6;
  const Twist plus = filtered(3.0 + h), minus = filtered(3.0 - h);
  EXPECT_NEAR(out.command.v.v[0], (plus.v - minus.v) / (2 * h), 1e-7);
  EXPECT_NEAR(out.command.omega.v[0], (plus.omega - minus.omega) / (2 * h), 1e-7);
  EXPECT_NEAR(out.command.v.a, filtered(3.0).v, 1e-15);
}

}  // namespace
}  // namespace lcform::controllers
