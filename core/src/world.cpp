#include "lcform/core/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lcform {

namespace {
template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;
}  // namespace

std::vector<Vec2> box_corners(const Box& box) {
  const Vec2 ax{std::cos(box.angle), std::sin(box.angle)};
  const Vec2 ay{-ax.y, ax.x};
  const double hx = 0.5 * box.size.x;
  const double hy = 0.5 * box.size.y;
  return {box.center + (-hx) * ax + (-hy) * ay, box.center + hx * ax + (-hy) * ay, box.center + hx * ax + hy * ay,
          box.center + (-hx) * ax + hy * ay};
}

namespace {

// Signed distance to a convex counter-clockwise polygon: outside, the
// distance to the nearest edge; inside, minus the distance to the nearest edge.
double polygon_signed_distance(const std::vector<Vec2>& v, Vec2 p) {
  bool inside = true;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2 a = v[i];
    const Vec2 b = v[(i + 1) % v.size()];
    const Vec2 ab = b - a;
    if (cross(ab, p - a) < 0.0) inside = false;
    const double len2 = dot(ab, ab);
    const double u = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    nearest = std::min(nearest, norm(p - (a + u * ab)));
  }
  return inside ? -nearest : nearest;
}

Circle covering_circle(const std::vector<Vec2>& v) {
  Vec2 c{0.0, 0.0};
  for (const Vec2& p : v) c = c + p;
  c = (1.0 / static_cast<double>(v.size())) * c;
  double r = 0.0;
  for (const Vec2& p : v) r = std::max(r, norm(p - c));
  return {c, r};
}

}  // namespace

double surface_distance(const Obstacle& obstacle, Vec2 point) {
  return std::visit(Overloaded{[&](const Circle& c) { return norm(point - c.center) - c.radius; },
                               [&](const Box& b) {
                                 // In the box frame: the classic box distance.
                                 const Vec2 d = point - b.center;
                                 const double ca = std::cos(b.angle), sa = std::sin(b.angle);
                                 const double qx = std::abs(ca * d.x + sa * d.y) - 0.5 * b.size.x;
                                 const double qy = std::abs(-sa * d.x + ca * d.y) - 0.5 * b.size.y;
                                 const double outside = std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
                                 return outside + std::min(std::max(qx, qy), 0.0);
                               },
                               [&](const ConvexPolygon& p) { return polygon_signed_distance(p.vertices, point); }},
                    obstacle.shape);
}

Circle bounding_circle(const Obstacle& obstacle) {
  return std::visit(Overloaded{[](const Circle& c) { return c; },
                               [](const Box& b) { return Circle{b.center, 0.5 * std::hypot(b.size.x, b.size.y)}; },
                               [](const ConvexPolygon& p) { return covering_circle(p.vertices); }},
                    obstacle.shape);
}

const char* shape_name(const Shape& shape) {
  return std::visit(Overloaded{[](const Circle&) { return "circle"; }, [](const Box&) { return "box"; },
                               [](const ConvexPolygon&) { return "polygon"; }},
                    shape);
}

}  // namespace lcform
