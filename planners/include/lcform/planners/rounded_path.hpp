// A polyline whose corners are rounded by circular arcs of one turn radius,
// sampled by arc length: the path of the "waypoints" reference.
//
// No paper equation: a feasible unicycle path with bounded curvature
// (|kappa| <= 1 / turn_radius) for tracking tests (docs/equations.md section 2
// asks the reference to be a feasible unicycle motion). Each piece is a line
// (curvature 0) or an arc (curvature +-1/turn_radius), both written as
// heading(u) = heading0 + curvature u, so one formula samples both.
// Units: metres, radians.
#pragma once

#include <string>
#include <vector>

#include "lcform/core/reference_generator.hpp"
#include "lcform/core/types.hpp"

namespace lcform::planners {

struct PathPiece {
  Vec2 start;              // position at the piece start [m]
  double heading0 = 0.0;   // heading at the piece start [rad]
  double curvature = 0.0;  // 0: line; +1/R: left arc; -1/R: right arc [1/m]
  double length = 0.0;     // [m]
  double s0 = 0.0;         // arc length of the whole path at the piece start [m]
};

struct RoundedPath {
  bool ok = false;
  std::string message;  // why not, when !ok
  std::vector<PathPiece> pieces;
  double length = 0.0;  // total arc length [m]
};

/// Builds the path through points[0], points[1], ... with each interior corner
/// replaced by an arc of `turn_radius` [m] tangent to both segments. Repeated
/// points are dropped. Fails (ok = false) with fewer than two distinct points,
/// a turn_radius <= 0, a reversal (turn of 180 degrees), or a segment too short
/// for the arcs at its two ends (tangent lengths R tan(turn/2) must fit).
RoundedPath build_rounded_path(const std::vector<Vec2>& points, double turn_radius);

/// A point of the path: pose [m, m, rad] and curvature [1/m].
struct PathSample {
  Pose pose;
  double curvature = 0.0;
};

/// The point at arc length s [m], clamped to [0, length]. No allocation.
/// At a junction the later piece is used. path.pieces must not be empty.
PathSample sample_rounded_path(const RoundedPath& path, double s);

/// Pose at a distance u [m] along a piece (line or arc), exact.
PathSample sample_piece(const PathPiece& piece, double u);

/// The reference of a point moving along `path` at constant `speed` [m/s],
/// `t` [s] after its start: mode trajectory with omega = speed * curvature,
/// then arrived (held at the end, v = omega = 0). An empty path gives a
/// default Reference. Shared by the waypoint and OMPL-path generators.
Reference reference_along_path(const RoundedPath& path, double speed, double t);

}  // namespace lcform::planners
