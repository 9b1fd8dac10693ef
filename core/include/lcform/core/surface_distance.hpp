// The signed distance from a point to an obstacle's surface, templated on the
// scalar (double, or ceres::Jet for the tuner's clearance term), exact for
// every shape: discs, boxes and simple polygons, convex or concave.
// world.cpp's surface_distance is this on double; the polygon case is
// shape_distance.hpp's polygon_distance (the tuner's outline_distance uses
// the same): one implementation.
//
//   disc:    |p - c| - r
//   box:     in the box frame q = |p_local| - size / 2 per axis:
//            |q| where both components are > 0 (off a corner), else max(q_x, q_y)
//   polygon: the distance to the nearest edge (as a segment), negative when p
//            is inside by the crossing number (for a concave polygon the
//            nearest supporting line of a convex one is not enough: it may be
//            an edge whose segment is far away)
// Negative inside; units metres. For T = Jet the value is differentiable
// wherever the nearest feature is unique and p is off the surface; on the
// medial axis one of the equal features is taken.
#pragma once

#include <cmath>
#include <limits>
#include <variant>
#include <vector>

#include "lcform/core/shape_distance.hpp"
#include "lcform/core/world.hpp"

namespace lcform {

/// Signed distance from (px, py) to the obstacle's surface [m] (negative inside).
template <class T>
T surface_distance_t(const Obstacle& obstacle, const T& px, const T& py) {
  using std::abs;
  using std::sqrt;
  if (const auto* c = std::get_if<Circle>(&obstacle.shape)) {
    const T dx = px - c->center.x, dy = py - c->center.y;
    return sqrt(dx * dx + dy * dy) - c->radius;
  }
  if (const auto* b = std::get_if<Box>(&obstacle.shape)) {
    const double ca = std::cos(b->angle), sa = std::sin(b->angle);
    const T dx = px - b->center.x, dy = py - b->center.y;
    const T qx = abs(ca * dx + sa * dy) - 0.5 * b->size.x;
    const T qy = abs(-sa * dx + ca * dy) - 0.5 * b->size.y;
    if (qx > 0.0 && qy > 0.0) return sqrt(qx * qx + qy * qy);
    return qx > qy ? qx : qy;
  }
  return polygon_distance(std::get<Polygon>(obstacle.shape).vertices, px, py);
}

}  // namespace lcform
