// Simple polygons: the simplicity check, ear clipping and Hertel-Mehlhorn
// (the rules are in polygon.hpp).
#include "lcform/core/polygon.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace lcform {

namespace {

int sign(double v) { return (v > 0.0) - (v < 0.0); }

/// Orientation of c against the line a -> b: +1 left, -1 right, 0 on it.
int orientation(Vec2 a, Vec2 b, Vec2 c) { return sign(cross(b - a, c - a)); }

/// c lies on the closed segment a-b, given that the three are collinear.
bool on_segment(Vec2 a, Vec2 b, Vec2 c) {
  return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
         c.y <= std::max(a.y, b.y);
}

/// The closed segments a-b and c-d have a point in common (touching counts).
bool segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

std::string edge_name(std::size_t k, std::size_t n) {
  return "edge " + std::to_string(k) + " (vertices " + std::to_string(k) + " to " + std::to_string((k + 1) % n) + ")";
}

/// Strictly inside or on the boundary of the counter-clockwise triangle a b c.
bool in_triangle(Vec2 a, Vec2 b, Vec2 c, Vec2 p) {
  return cross(b - a, p - a) >= 0.0 && cross(c - b, p - b) >= 0.0 && cross(a - c, p - c) >= 0.0;
}

/// The vertices without those that lie on the straight line between their
/// neighbours (within round-off of the polygon's scale): they add nothing to
/// the region and would only be degenerate ears.
std::vector<Vec2> without_straight_vertices(const std::vector<Vec2>& v) {
  double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x, lo_y = lo_x, hi_y = -lo_x;
  for (const Vec2& p : v) {
    lo_x = std::min(lo_x, p.x);
    hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y);
    hi_y = std::max(hi_y, p.y);
  }
  const double scale = std::max(hi_x - lo_x, hi_y - lo_y);
  const double tolerance = 1e-14 * scale * scale;
  std::vector<Vec2> out = v;
  bool removed = true;
  while (removed && out.size() > 3) {
    removed = false;
    for (std::size_t i = 0; i < out.size() && out.size() > 3; ++i) {
      const Vec2 a = out[(i + out.size() - 1) % out.size()], b = out[i], c = out[(i + 1) % out.size()];
      if (std::abs(cross(b - a, c - b)) <= tolerance && dot(b - a, c - b) > 0.0) {
        out.erase(out.begin() + static_cast<std::ptrdiff_t>(i));
        removed = true;
      }
    }
  }
  return out;
}

/// Triangles (vertex indices, counter-clockwise) by ear clipping.
std::vector<std::array<int, 3>> ear_clipping(const std::vector<Vec2>& v) {
  std::vector<int> ring(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) ring[i] = static_cast<int>(i);
  std::vector<std::array<int, 3>> triangles;
  auto convex_at = [&](std::size_t k) {
    const std::size_t n = ring.size();
    const Vec2 a = v[static_cast<std::size_t>(ring[(k + n - 1) % n])];
    const Vec2 b = v[static_cast<std::size_t>(ring[k])];
    const Vec2 c = v[static_cast<std::size_t>(ring[(k + 1) % n])];
    return cross(b - a, c - b);
  };
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    std::size_t ear = n;
    for (std::size_t k = 0; k < n && ear == n; ++k) {
      if (!(convex_at(k) > 0.0)) continue;
      const int ia = ring[(k + n - 1) % n], ib = ring[k], ic = ring[(k + 1) % n];
      const Vec2 a = v[static_cast<std::size_t>(ia)], b = v[static_cast<std::size_t>(ib)], c = v[static_cast<std::size_t>(ic)];
      bool empty = true;
      // Only reflex vertices can lie in the triangle of a convex vertex of a simple polygon.
      for (std::size_t m = 0; m < n && empty; ++m) {
        const int im = ring[m];
        if (im == ia || im == ib || im == ic || convex_at(m) > 0.0) continue;
        const Vec2 p = v[static_cast<std::size_t>(im)];
        if ((p.x == a.x && p.y == a.y) || (p.x == c.x && p.y == c.y)) continue;
        if (in_triangle(a, b, c, p)) empty = false;
      }
      if (empty) ear = k;
    }
    if (ear == n) {
      // Round-off left no clean ear (never for exact input): clip the most
      // convex vertex, so that the loop ends; the pieces still cover the polygon.
      double best = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < n; ++k) {
        if (convex_at(k) > best) {
          best = convex_at(k);
          ear = k;
        }
      }
    }
    triangles.push_back({ring[(ear + n - 1) % n], ring[ear], ring[(ear + 1) % n]});
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(ear));
  }
  triangles.push_back({ring[0], ring[1], ring[2]});
  return triangles;
}

/// Position of vertex `a` in piece `p`, or -1.
int position(const std::vector<int>& p, int a) {
  const auto it = std::find(p.begin(), p.end(), a);
  return it == p.end() ? -1 : static_cast<int>(it - p.begin());
}

/// Piece `p` holds the directed edge a -> b.
bool has_edge(const std::vector<int>& p, int a, int b) {
  const int i = position(p, a);
  return i >= 0 && p[static_cast<std::size_t>((i + 1) % static_cast<int>(p.size()))] == b;
}

/// p rotated so that it starts at vertex `first`.
std::vector<int> rotated(const std::vector<int>& p, int first) {
  std::vector<int> out(p);
  std::rotate(out.begin(), out.begin() + position(p, first), out.end());
  return out;
}

}  // namespace

double twice_signed_area(const std::vector<Vec2>& v) {
  double area2 = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) area2 += cross(v[i], v[(i + 1) % v.size()]);
  return area2;
}

std::string simple_polygon_problem(std::vector<Vec2>& v) {
  const std::size_t n = v.size();
  if (n < 3) return "a polygon needs at least 3 vertices";
  if (n > kMaxPolygonVertices)
    return "a polygon has at most " + std::to_string(kMaxPolygonVertices) + " vertices, got " + std::to_string(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n];
    if (a.x == b.x && a.y == b.y)
      return "vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + " coincide";
  }
  // Consecutive edges share their vertex; they must not fold back onto each other.
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n], c = v[(i + 2) % n];
    if (orientation(a, b, c) == 0 && dot(b - a, c - b) < 0.0)
      return "the polygon is not simple: " + edge_name((i + 1) % n, n) + " folds back onto " + edge_name(i, n);
  }
  // Any other two edges must not meet at all (O(n^2), n <= kMaxPolygonVertices).
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // consecutive round the end
      if (segments_meet(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]))
        return "the polygon is not simple (it intersects itself): " + edge_name(i, n) + " meets " + edge_name(j, n);
    }
  }
  const double area2 = twice_signed_area(v);
  if (!(std::abs(area2) > 0.0)) return "the polygon has no area";
  if (area2 < 0.0) std::reverse(v.begin(), v.end());
  return {};
}

bool is_convex(const std::vector<Vec2>& ccw) {
  const std::size_t n = ccw.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = ccw[i], b = ccw[(i + 1) % n], c = ccw[(i + 2) % n];
    if (cross(b - a, c - b) < 0.0) return false;
  }
  return true;
}

bool point_in_polygon(const std::vector<Vec2>& v, Vec2 p) {
  bool inside = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const Vec2 a = v[j], b = v[i];
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) inside = !inside;
  }
  return inside;
}

std::vector<std::vector<Vec2>> convex_decomposition(const std::vector<Vec2>& ccw) {
  const std::vector<Vec2> v = without_straight_vertices(ccw);
  if (v.size() <= 3 || is_convex(v)) return {v};
  std::vector<std::vector<int>> pieces;
  for (const auto& t : ear_clipping(v)) pieces.push_back({t[0], t[1], t[2]});
  // The diagonals: the triangles' edges that are not polygon edges, each once.
  const int n = static_cast<int>(v.size());
  std::vector<std::array<int, 2>> diagonals;
  for (const auto& t : pieces) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[static_cast<std::size_t>(k)], b = t[static_cast<std::size_t>((k + 1) % 3)];
      const bool polygon_edge = (a + 1) % n == b || (b + 1) % n == a;
      if (!polygon_edge && a < b) diagonals.push_back({a, b});
    }
  }
  auto convex_corner = [&](int prev, int at, int next) {
    const Vec2 a = v[static_cast<std::size_t>(prev)], b = v[static_cast<std::size_t>(at)], c = v[static_cast<std::size_t>(next)];
    return cross(b - a, c - b) >= 0.0;
  };
  // Hertel-Mehlhorn: drop each diagonal that is not essential.
  for (const auto& [a, b] : diagonals) {
    int pi = -1, qi = -1;  // the piece with edge a -> b and the one with b -> a
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (has_edge(pieces[k], a, b)) pi = static_cast<int>(k);
      if (has_edge(pieces[k], b, a)) qi = static_cast<int>(k);
    }
    if (pi < 0 || qi < 0 || pi == qi) continue;
    const std::vector<int> p = rotated(pieces[static_cast<std::size_t>(pi)], b);  // b ... a
    const std::vector<int> q = rotated(pieces[static_cast<std::size_t>(qi)], a);  // a ... b
    // Corners after the merge: at a between p's vertex before a and q's after a; at b likewise.
    if (!convex_corner(p[p.size() - 2], a, q[1]) || !convex_corner(q[q.size() - 2], b, p[1])) continue;
    std::vector<int> merged(p);
    merged.insert(merged.end(), q.begin() + 1, q.end() - 1);
    pieces[static_cast<std::size_t>(pi)] = std::move(merged);
    pieces.erase(pieces.begin() + qi);
  }
  std::vector<std::vector<Vec2>> out;
  for (const auto& p : pieces) {
    std::vector<Vec2> piece;
    for (int i : p) piece.push_back(v[static_cast<std::size_t>(i)]);
    out.push_back(std::move(piece));
  }
  return out;
}

}  // namespace lcform
