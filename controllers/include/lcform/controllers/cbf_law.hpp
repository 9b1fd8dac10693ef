// The control-barrier-function safety filter for a unicycle on its head
// point (docs/equations.md section 14), as a pure function templated on the
// scalar (double and ceres::Jet): single-integrator barrier certificates on
// the head point h = p + d (cos theta, sin theta) (Wang, Ames, Egerstedt,
// "Safety barrier certificates for collisions-free multirobot systems",
// IEEE T-RO 2017), mapped to (v, omega) by the head offset d as the
// Robotarium's unicycle barrier certificates do: h' = R(theta) (v, d omega).
//
// With z = (v, d omega) (so that |h'| = |z|), neighbour j a disc at c_j of
// radius rho_j moving with w_j (another robot: the disc of radius r_j + d_j
// about its head point), and D_j = r + d + rho_j + delta (the footprint of
// radius r lies within r + d of h; delta the safety distance):
//
//   B_j = |h - c_j|^2 - D_j^2                                   [m^2]
//   B_j' = 2 (h - c_j) . (R z - w_j) >= -gamma B_j              (the barrier certificate)
//   <=>  a_j . z >= b_j,  a_j = 2 R^T (h - c_j),  b_j = 2 (h - c_j) . w_j - gamma B_j
//
// A reciprocal neighbour (a robot whose filter keeps clear of this one too)
// gets b_j = -gamma B_j / 2: each robot takes half and the two halves add up
// to B' >= -gamma B whatever the other does within its half.
//
// The filter leaves the law's command z0 untouched where it meets every
// barrier (bit for bit). Else it solves min |z - z0|^2 subject to the
// barriers and the drive limits written in z (|v| <= v_max, |omega| <=
// omega_max, the acceleration limits about the previous command, |v +- r
// omega| <= wheel_speed_max) and |z| <= R (half_plane_qp.hpp). Where the
// barriers and the limits have no common point, it takes the point of the
// limits that violates the barriers least (normalised violation
// b_j / |a_j| - a_j . z / |a_j| [m/s]), flagged kFilterInfeasible; if even
// the limits leave nothing (rounding), it brakes: z = 0. Never NaN.
#pragma once

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <span>

#include "lcform/controllers/half_plane_qp.hpp"
#include "lcform/core/fixed_buffer.hpp"
#include "lcform/core/safety_filter.hpp"

namespace lcform::controllers {

template <class T>
struct CbfParams_ {
  T safety_distance = T(0.05);  // delta [m]
  T gain = T(3.0);              // gamma [1/s]
  double max_speed = 1.0;       // bound on |z| [m/s] where the drive limits give none
};

/// The most hard lines (the drive limits written in z) cbf_filter_command
/// writes, one term per limit in the order it writes them: |v| <= v_max (2),
/// |omega| <= omega_max (2), the acceleration about the previous command (2),
/// the angular acceleration (2), |v +- r omega| <= wheel_speed_max (4).
/// The writer checks each of its blocks against its term.
inline constexpr std::size_t kCbfSpeedLines = 2, kCbfTurnRateLines = 2, kCbfAccelLines = 2,
                             kCbfAngularAccelLines = 2, kCbfWheelLines = 4;
inline constexpr std::size_t kCbfHardLines =
    kCbfSpeedLines + kCbfTurnRateLines + kCbfAccelLines + kCbfAngularAccelLines + kCbfWheelLines;

/// The number of constraint lines the filter may need with `neighbours`
/// neighbours: every hard line, then one barrier line per neighbour
/// (docs/equations.md section 14.3). least_violating's scratch needs
/// least_violating_scratch_capacity of it, no more.
inline constexpr std::size_t cbf_line_capacity(std::size_t neighbours) { return kCbfHardLines + neighbours; }

/// Filters `in.nominal`. `lines` and `scratch` hold at least
/// cbf_line_capacity(in.neighbours.size()) lines (sized before the run;
/// every write is checked where assertions are on, fixed_buffer.hpp).
template <class T>
SafetyFilterOutput_<T> cbf_filter_command(const CbfParams_<T>& params, const SafetyFilterSetup& robot,
                                          const SafetyFilterInput_<T>& in, std::span<QpLine<T>> lines,
                                          std::span<QpLine<T>> scratch) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  // The caller's storage, checked against the capacity whatever limits the robot has.
  assert(lines.size() >= cbf_line_capacity(in.neighbours.size()) && "cbf_filter_command: lines < cbf_line_capacity");
  assert(scratch.size() >= least_violating_scratch_capacity(cbf_line_capacity(in.neighbours.size())) &&
         "cbf_filter_command: scratch < least_violating_scratch_capacity");
  SafetyFilterOutput_<T> out;
  out.command = in.nominal;
  out.min_margin = std::numeric_limits<double>::infinity();
  const double d = robot.head_offset;
  const T c = cos(in.pose.theta), s = sin(in.pose.theta);
  const T hx = in.pose.x + d * c, hy = in.pose.y + d * s;
  const QpVec<T> z0{in.nominal.v, d * in.nominal.omega};

  // Hard lines first (the drive limits), then one barrier line per neighbour.
  std::size_t count = 0;
  // g . z <= limit as a line: n = -g / |g|, n . z >= -limit / |g|.
  auto hard = [&](double gx, double gy, const T& limit) {
    const double length = std::hypot(gx, gy);
    const double nx = -gx / length, ny = -gy / length;
    const T beta = -limit / length;
    LCFORM_ASSERT_FITS(count, lines);
    lines[count++] = QpLine<T>{{beta * nx, beta * ny}, {T(ny), T(-nx)}};
  };
  // Each limit's block writes exactly its term of kCbfHardLines.
  [[maybe_unused]] std::size_t block = 0;
  auto end_block = [&]([[maybe_unused]] std::size_t term) {
    assert(count - block == term && "a drive limit wrote other than its kCbf*Lines");
    block = count;
  };
  const DriveLimits& lim = robot.limits;
  const double inf = std::numeric_limits<double>::infinity();
  const double r = robot.half_wheel_separation;
  if (lim.v_max < inf) {
    hard(1.0, 0.0, T(lim.v_max));
    hard(-1.0, 0.0, T(lim.v_max));
    end_block(kCbfSpeedLines);
  }
  if (lim.omega_max < inf) {
    hard(0.0, 1.0, T(d * lim.omega_max));
    hard(0.0, -1.0, T(d * lim.omega_max));
    end_block(kCbfTurnRateLines);
  }
  if (lim.accel_max < inf) {
    hard(1.0, 0.0, in.previous.v + lim.accel_max * robot.dt);
    hard(-1.0, 0.0, -(in.previous.v - lim.accel_max * robot.dt));
    end_block(kCbfAccelLines);
  }
  if (lim.angular_accel_max < inf) {
    hard(0.0, 1.0, d * (in.previous.omega + lim.angular_accel_max * robot.dt));
    hard(0.0, -1.0, -(d * (in.previous.omega - lim.angular_accel_max * robot.dt)));
    end_block(kCbfAngularAccelLines);
  }
  if (lim.wheel_speed_max < inf) {
    // v +- r omega = z1 +- (r / d) z2.
    hard(1.0, r / d, T(lim.wheel_speed_max));
    hard(-1.0, -r / d, T(lim.wheel_speed_max));
    hard(1.0, -r / d, T(lim.wheel_speed_max));
    hard(-1.0, r / d, T(lim.wheel_speed_max));
    end_block(kCbfWheelLines);
  }
  const std::size_t num_hard = count;
  assert(num_hard <= kCbfHardLines);

  bool violated = false;
  bool degenerate = false;
  for (const FilterNeighbour_<T>& nb : in.neighbours) {
    const T px = hx - nb.x, py = hy - nb.y;
    const T reach = T(robot.radius + d + nb.radius) + params.safety_distance;  // D_j [m]
    const T distance2 = px * px + py * py;
    const T barrier = distance2 - reach * reach;
    out.min_margin = std::min(out.min_margin, std::sqrt(value_of(distance2)) - value_of(reach));
    // a = 2 R^T p, b = 2 p . w - gamma B.
    const T ax = 2.0 * (c * px + s * py), ay = 2.0 * (-s * px + c * py);
    // A reciprocal neighbour's own filter takes the other half of the budget.
    const T b = nb.reciprocal ? -0.5 * params.gain * barrier : 2.0 * (px * nb.vx + py * nb.vy) - params.gain * barrier;
    const double a_length = std::hypot(value_of(ax), value_of(ay));
    if (!(a_length > 1e-12)) {
      // The head point on the neighbour's centre: no direction moves it away; the
      // constraint is left out and the step flagged infeasible.
      degenerate = true;
      continue;
    }
    const T length = sqrt(ax * ax + ay * ay);
    const T nx = ax / length, ny = ay / length, beta = b / length;
    if (value_of(nx * z0.x + ny * z0.y) < value_of(beta)) violated = true;
    LCFORM_ASSERT_FITS(count, lines);
    lines[count++] = QpLine<T>{{beta * nx, beta * ny}, {ny, -nx}};
  }
  if (!violated && !degenerate) return out;  // no barrier binds: the law's command, untouched

  // The disc |z| <= R: it contains the drive limits' box and the law's command.
  const double v_lim = std::min(lim.v_max, lim.wheel_speed_max);
  const double w_lim = std::min(lim.omega_max, lim.wheel_speed_max / r);
  const double radius_value =
      std::max(std::hypot(v_lim < inf ? v_lim : params.max_speed, w_lim < inf ? d * w_lim : params.max_speed),
               std::hypot(value_of(z0.x), value_of(z0.y)));
  const T radius = T(radius_value);
  const std::span<const QpLine<T>> all(lines.data(), count);
  QpVec<T> z;
  const std::size_t failed = solve_half_plane_qp<T>(all, radius, z0, false, z);
  out.flags |= kFilterActed;
  if (failed < count || degenerate) {
    out.flags |= kFilterInfeasible;
    if (failed < num_hard) {
      z = QpVec<T>{};  // the limits alone failed (rounding): brake
    } else if (failed < count) {
      least_violating<T>(all, num_hard, failed, radius, scratch, z);
    }
  }
  if (!std::isfinite(value_of(z.x)) || !std::isfinite(value_of(z.y))) {
    z = QpVec<T>{};
    out.flags |= kFilterInfeasible;
  }
  out.command = Twist_<T>{z.x, z.y / d};
  return out;
}

}  // namespace lcform::controllers
