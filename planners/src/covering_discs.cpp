// Covering discs of boxes and convex polygons, the area they give up, and gap
// comparisons (the rule and the exact box formula are in covering_discs.hpp).
#include "lcform/planners/covering_discs.hpp"

#include "lcform/core/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>

namespace lcform::planners {

namespace {

// Fewer slices are taken when their largest disc is at most 1 % larger than the rule's.
constexpr double kFewerDiscsSlack = 1.01;

std::vector<Vec2> vertices_of(const Obstacle& obstacle) {
  if (const auto* b = std::get_if<Box>(&obstacle.shape)) return box_corners(*b);
  if (const auto* p = std::get_if<Polygon>(&obstacle.shape)) return p->vertices;
  return {};
}

// Keeps the part of a convex polygon with lo <= dot(p, axis) <= hi
// (Sutherland-Hodgman against the two half-planes).
std::vector<Vec2> clip_to_slab(const std::vector<Vec2>& polygon, Vec2 axis, double lo, double hi) {
  auto clip = [](const std::vector<Vec2>& in, Vec2 n, double offset) {
    // Keeps dot(p, n) <= offset.
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Vec2 a = in[i];
      const Vec2 b = in[(i + 1) % in.size()];
      const double da = dot(a, n) - offset;
      const double db = dot(b, n) - offset;
      if (da <= 0.0) out.push_back(a);
      if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) out.push_back(a + (da / (da - db)) * (b - a));
    }
    return out;
  };
  return clip(clip(polygon, axis, hi), -1.0 * axis, -lo);
}

// The edge direction of a convex polygon with the smallest extent across it.
Vec2 long_axis(const std::vector<Vec2>& v) {
  Vec2 best{1.0, 0.0};
  double best_width = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2 e = v[(i + 1) % v.size()] - v[i];
    const double len = norm(e);
    if (!(len > 0.0)) continue;
    const Vec2 axis = (1.0 / len) * e;
    const Vec2 across{-axis.y, axis.x};
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const Vec2& p : v) {
      lo = std::min(lo, dot(p, across));
      hi = std::max(hi, dot(p, across));
    }
    if (hi - lo < best_width - 1e-12) {
      best_width = hi - lo;
      best = axis;
    }
  }
  return best;
}

double cap_area(double r, double d) {
  if (d >= r) return 0.0;
  return r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d);
}

bool segments_cross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(b - a, c - a);
  const double d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c);
  const double d4 = cross(d - c, b - c);
  return ((d1 > 0.0) != (d2 > 0.0)) && ((d3 > 0.0) != (d4 > 0.0));
}

}  // namespace

namespace {

// The discs of n equal slices along `axis` (see the rule in the header).
std::vector<Circle> slice_discs(const std::vector<Vec2>& v, Vec2 axis, double lo, double hi, int n) {
  const Vec2 across{-axis.y, axis.x};
  const double length = hi - lo;
  std::vector<Circle> discs;
  for (int k = 0; k < n; ++k) {
    const double a = lo + length * k / n;
    const double b = k + 1 == n ? hi : lo + length * (k + 1) / n;
    const std::vector<Vec2> slice = clip_to_slab(v, axis, a, b);
    if (slice.empty()) continue;
    double s_lo = std::numeric_limits<double>::infinity(), s_hi = -s_lo;
    for (const Vec2& p : slice) {
      s_lo = std::min(s_lo, dot(p, across));
      s_hi = std::max(s_hi, dot(p, across));
    }
    const Vec2 centre = (0.5 * (a + b)) * axis + (0.5 * (s_lo + s_hi)) * across;
    double r = 0.0;
    for (const Vec2& p : slice) r = std::max(r, norm(p - centre));
    discs.push_back({centre, r * (1.0 + 1e-12)});  // round-off must not leave a corner uncovered
  }
  return discs;
}

double largest_radius(const std::vector<Circle>& discs) {
  double r = 0.0;
  for (const Circle& c : discs) r = std::max(r, c.radius);
  return r;
}

}  // namespace

namespace {

// The rule of the header on one convex polygon.
std::vector<Circle> convex_covering_discs(const std::vector<Vec2>& v, const CoveringRule& rule) {
  if (v.empty()) return {};
  const Vec2 axis = long_axis(v);
  const Vec2 across{-axis.y, axis.x};
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  double lo_w = lo, hi_w = -lo;
  for (const Vec2& p : v) {
    lo = std::min(lo, dot(p, axis));
    hi = std::max(hi, dot(p, axis));
    lo_w = std::min(lo_w, dot(p, across));
    hi_w = std::max(hi_w, dot(p, across));
  }
  const double width = std::max(hi_w - lo_w, 1e-12);
  const double aspect = rule.aspect > 0.0 ? rule.aspect : 1.0;
  // Clamped as a double before the cast: a tiny aspect makes the count
  // overflow int (infinite for an aspect of 5e-324, which fuzz_step drew).
  const double slices = std::ceil((hi - lo) / (aspect * width) - 1e-9);
  const int n_rule = static_cast<int>(std::clamp(slices, 1.0, static_cast<double>(std::max(1, rule.max_discs))));
  std::vector<Circle> discs = slice_discs(v, axis, lo, hi, n_rule);
  // Fewer discs when they are hardly larger (round shapes such as a hexagon:
  // two discs of the same radius as one would only give up more space).
  const double target_radius = kFewerDiscsSlack * largest_radius(discs);
  for (int n = 1; n < n_rule; ++n) {
    std::vector<Circle> fewer = slice_discs(v, axis, lo, hi, n);
    if (largest_radius(fewer) <= target_radius) return fewer;
  }
  return discs;
}

}  // namespace

std::vector<Circle> covering_discs(const Obstacle& obstacle, const CoveringRule& rule) {
  if (const auto* c = std::get_if<Circle>(&obstacle.shape)) return {*c};
  if (const auto* b = std::get_if<Box>(&obstacle.shape)) return convex_covering_discs(box_corners(*b), rule);
  // A polygon: each convex piece of its decomposition by the rule (a convex
  // polygon is one piece), so that no disc spans a concave notch.
  std::vector<Circle> discs;
  for (const std::vector<Vec2>& piece : convex_decomposition(std::get<Polygon>(obstacle.shape).vertices)) {
    const std::vector<Circle> more = convex_covering_discs(piece, rule);
    discs.insert(discs.end(), more.begin(), more.end());
  }
  return discs;
}

double shape_area(const Obstacle& obstacle) {
  if (const auto* c = std::get_if<Circle>(&obstacle.shape)) return kPi * c->radius * c->radius;
  const std::vector<Vec2> v = vertices_of(obstacle);
  double twice = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) twice += cross(v[i], v[(i + 1) % v.size()]);
  return 0.5 * std::abs(twice);
}

double box_covering_excess_area(const Box& box, const CoveringRule& rule) {
  const std::vector<Circle> discs = covering_discs(Obstacle{"", box}, rule);
  const double length = std::max(box.size.x, box.size.y);
  const double width = std::min(box.size.x, box.size.y);
  const double n = static_cast<double>(discs.size());
  const double r = std::hypot(0.5 * length / n, 0.5 * width);
  return 2.0 * n * cap_area(r, 0.5 * width) + 2.0 * cap_area(r, 0.5 * length / n);
}

double covering_excess_area(const Obstacle& obstacle, const std::vector<Circle>& discs, double cell) {
  if (discs.empty() || !(cell > 0.0)) return 0.0;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Circle& c : discs) {
    x0 = std::min(x0, c.center.x - c.radius);
    x1 = std::max(x1, c.center.x + c.radius);
    y0 = std::min(y0, c.center.y - c.radius);
    y1 = std::max(y1, c.center.y + c.radius);
  }
  const long nx = static_cast<long>(std::ceil((x1 - x0) / cell));
  const long ny = static_cast<long>(std::ceil((y1 - y0) / cell));
  long outside_shape_inside_union = 0;
  for (long i = 0; i < nx; ++i) {
    for (long j = 0; j < ny; ++j) {
      const Vec2 p{x0 + (i + 0.5) * cell, y0 + (j + 0.5) * cell};
      if (surface_distance(obstacle, p) <= 0.0) continue;
      for (const Circle& c : discs) {
        if (norm(p - c.center) <= c.radius) {
          ++outside_shape_inside_union;
          break;
        }
      }
    }
  }
  return static_cast<double>(outside_shape_inside_union) * cell * cell;
}

GapComparison compare_gaps(const Obstacle& a, const Obstacle& b, const CoveringRule& rule) {
  GapComparison out;
  const auto* ca = std::get_if<Circle>(&a.shape);
  const auto* cb = std::get_if<Circle>(&b.shape);
  if (ca && cb) {
    out.shape_gap = norm(ca->center - cb->center) - ca->radius - cb->radius;
  } else if (ca || cb) {
    const Circle& c = ca ? *ca : *cb;
    out.shape_gap = surface_distance(ca ? b : a, c.center) - c.radius;
  } else {
    // Disjoint polygons (convex or not): the closest pair has a vertex of one of them.
    const std::vector<Vec2> va = vertices_of(a), vb = vertices_of(b);
    double gap = std::numeric_limits<double>::infinity();
    for (const Vec2& p : va) gap = std::min(gap, surface_distance(b, p));
    for (const Vec2& p : vb) gap = std::min(gap, surface_distance(a, p));
    for (std::size_t i = 0; i < va.size() && gap > 0.0; ++i)
      for (std::size_t j = 0; j < vb.size(); ++j)
        if (segments_cross(va[i], va[(i + 1) % va.size()], vb[j], vb[(j + 1) % vb.size()])) gap = 0.0;
    out.shape_gap = gap;
  }
  out.cover_gap = std::numeric_limits<double>::infinity();
  for (const Circle& da : covering_discs(a, rule))
    for (const Circle& db : covering_discs(b, rule))
      out.cover_gap = std::min(out.cover_gap, norm(da.center - db.center) - da.radius - db.radius);
  return out;
}

}  // namespace lcform::planners
