// The signed distance from a point to an obstacle's surface, templated on the
// scalar (double, or ceres::Jet for the tuner's clearance term), exact for
// every shape: discs, boxes and simple polygons, convex or concave.
// world.cpp's surface_distance is this on double: one implementation.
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

#include "lcform/core/world.hpp"

namespace lcform {

namespace detail {

template <class T>
T polygon_surface_distance_t(const std::vector<Vec2>& v, const T& px, const T& py) {
  using std::sqrt;
  bool inside = false;
  T nearest_sq = T(std::numeric_limits<double>::infinity());
  const std::size_t n = v.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = v[j];
    const Vec2 b = v[i];
    const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
    const T rx = px - a.x, ry = py - a.y;
    T u = len2 > 0.0 ? (rx * ex + ry * ey) / len2 : T(0.0);
    if (u < 0.0) u = T(0.0);
    if (u > 1.0) u = T(1.0);
    const T qx = rx - u * ex, qy = ry - u * ey;
    const T d2 = qx * qx + qy * qy;
    if (d2 < nearest_sq) nearest_sq = d2;
    // Crossing number of a ray towards +x.
    if ((a.y > py) != (b.y > py) && px < a.x + (py - a.y) * (ex / ey)) inside = !inside;
  }
  const T d = sqrt(nearest_sq);
  return inside ? T(-d) : d;
}

}  // namespace detail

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
  return detail::polygon_surface_distance_t(std::get<Polygon>(obstacle.shape).vertices, px, py);
}

}  // namespace lcform
