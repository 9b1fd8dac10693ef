#include "lcform/core/world.hpp"

#include "lcform/core/surface_distance.hpp"
#include "overloaded.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lcform {

namespace {
using detail::Overloaded;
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
  return surface_distance_t(obstacle, point.x, point.y);
}

Circle bounding_circle(const Obstacle& obstacle) {
  return std::visit(Overloaded{[](const Circle& c) { return c; },
                               [](const Box& b) { return Circle{b.center, 0.5 * std::hypot(b.size.x, b.size.y)}; },
                               [](const Polygon& p) { return covering_circle(p.vertices); }},
                    obstacle.shape);
}

const char* shape_name(const Shape& shape) {
  return std::visit(Overloaded{[](const Circle&) { return "circle"; }, [](const Box&) { return "box"; },
                               [](const Polygon&) { return "polygon"; }},
                    shape);
}

}  // namespace lcform
