// Signed distance from a point to an obstacle's surface on the scalar T
// (double or Jet), for cost terms that are differentiated through a run
// (the tuner's clearance barrier). An obstacle's outline is prepared once
// (outline_of: a disc, or a polygon's vertices, a box as its four corners);
// the distance is exact for discs and for any simple polygon, convex or not:
// the distance to the nearest edge, negative inside (even-odd crossing test).
// Its derivative is that of the nearest edge's distance (piecewise smooth).
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "lcform/core/scalar.hpp"
#include "lcform/core/world.hpp"

namespace lcform {

struct ObstacleOutline {
  bool is_circle = true;
  Vec2 center;                // disc
  double radius = 0.0;        // disc [m]
  std::vector<Vec2> vertices; // polygon, either order [m]
};

inline ObstacleOutline outline_of(const Obstacle& o) {
  ObstacleOutline out;
  if (const auto* c = std::get_if<Circle>(&o.shape)) {
    out.center = c->center;
    out.radius = c->radius;
  } else if (const auto* b = std::get_if<Box>(&o.shape)) {
    out.is_circle = false;
    out.vertices = box_corners(*b);
  } else {
    out.is_circle = false;
    out.vertices = std::get<ConvexPolygon>(o.shape).vertices;
  }
  return out;
}

/// Signed distance from (px, py) to a simple polygon's surface (vertices in
/// either order) [m], negative inside. Also what surface_distance_t
/// (surface_distance.hpp) and FCL's concave-polygon depth use: one polygon distance.
template <class T>
T polygon_distance(const std::vector<Vec2>& vertices, const T& px, const T& py) {
  using std::sqrt;
  bool inside = false;
  T nearest_sq = T(std::numeric_limits<double>::infinity());
  const std::size_t n = vertices.size();
  const double x = value_of(px), y = value_of(py);
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = vertices[j];
    const Vec2 b = vertices[i];
    // Even-odd rule on the values: does the edge cross the ray to +x?
    if ((b.y > y) != (a.y > y) && x < (a.x - b.x) * (y - b.y) / (a.y - b.y) + b.x) inside = !inside;
    const double ex = b.x - a.x, ey = b.y - a.y, len2 = ex * ex + ey * ey;
    const T rx = px - a.x, ry = py - a.y;
    T u = len2 > 0.0 ? T((rx * ex + ry * ey) / len2) : T(0.0);
    if (u < 0.0) u = T(0.0);
    if (u > 1.0) u = T(1.0);
    const T qx = rx - u * ex, qy = ry - u * ey;
    const T d2 = qx * qx + qy * qy;
    if (d2 < nearest_sq) nearest_sq = d2;
  }
  const T d = sqrt(nearest_sq);
  return inside ? T(-d) : d;
}

/// Signed distance from (px, py) to the outline's surface [m], negative inside.
template <class T>
T outline_distance(const ObstacleOutline& s, const T& px, const T& py) {
  using std::sqrt;
  if (s.is_circle) {
    const T dx = px - s.center.x;
    const T dy = py - s.center.y;
    return sqrt(dx * dx + dy * dy) - s.radius;
  }
  return polygon_distance(s.vertices, px, py);
}

}  // namespace lcform
