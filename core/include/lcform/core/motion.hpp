// Moving obstacles (docs/equations.md section 13.1): an obstacle's shape is
// declared where it is at t = 0 and a motion carries it, translating it
// without turning it. The motion moves the obstacle's reference point (its
// bounding_circle centre: a disc's or box's centre, a polygon's vertex
// centroid) along a path given in closed form, so its position at any time
// is exact (evaluated at t, never integrated: no drift over a long run).
//
//   constant_velocity  c(t) = c0 + v t
//   waypoints          along the polyline points[0], points[1], ... at a
//                      constant speed; `loop` closes it back to points[0]
//                      and goes round for ever, else it stops at the last
//                      point. The reference point starts at points[0].
//   circle             c(t) = center + radius (cos(phi0 + w t), sin(phi0 + w t)),
//                      phi0 the angle of c0 about `center` (c0 lies on the circle)
//
// A MotionState also carries the velocity (exact: the derivative of the path)
// and the heading, the direction of the velocity [rad] (where it stands
// still: the direction it last moved in, 0 if it never moves).
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "lcform/core/types.hpp"

namespace lcform {

struct ConstantVelocityMotion {
  Vec2 velocity;  // [m/s]
};

struct WaypointMotion {
  std::vector<Vec2> points;  // the path's corners [m], at least two, each different from the one before
  double speed = 0.0;        // along the path [m/s], > 0
  bool loop = false;         // go back to points[0] and round again; else stop at the last point
  /// arc[i]: path length from points[0] to corner i [m]; with `loop` one more
  /// entry, the length of the closed path. Filled by prepare_waypoints.
  std::vector<double> arc;
};

struct CircularMotion {
  Vec2 center;                 // [m]
  double radius = 0.0;         // [m], > 0
  double angular_speed = 0.0;  // [rad/s], counter-clockwise positive
  double phase = 0.0;          // angle of the start position about `center` [rad] (set by the loader)
};

using ObstacleMotion = std::variant<ConstantVelocityMotion, WaypointMotion, CircularMotion>;

/// "constant_velocity", "waypoints" or "circle".
const char* motion_name(const ObstacleMotion& motion);

/// Fills `motion.arc` from its points (once, when the motion is read).
void prepare_waypoints(WaypointMotion& motion);

struct MotionState {
  Vec2 position;         // of the reference point [m]
  Vec2 velocity;         // [m/s]
  double heading = 0.0;  // direction of motion [rad] in (-pi, pi]
};

/// The state at time t [s] of a reference point that is at `start` at t = 0
/// (for waypoints `start` is points[0], for a circle a point on it).
/// No allocation, no exceptions.
MotionState motion_state(const ObstacleMotion& motion, Vec2 start, double t);

/// The length of the path the reference point travels over [t0, t1] [m]
/// (exact for these motions: the speed is constant while it moves).
double motion_path_length(const ObstacleMotion& motion, double t0, double t1);

/// The largest speed of the motion [m/s].
double motion_peak_speed(const ObstacleMotion& motion);

/// Why `motion` cannot carry a reference point that starts at `start` (empty
/// if it can): a waypoint path that does not start there, a circle it does
/// not lie on. Tolerance 1e-6 m.
std::string motion_start_problem(const ObstacleMotion& motion, Vec2 start);

}  // namespace lcform
