#include "lcform/core/world.hpp"

#include <cmath>

namespace lcform {

namespace {
template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;
}  // namespace

double surface_distance(const Obstacle& obstacle, Vec2 point) {
  return std::visit(Overloaded{[&](const Circle& c) { return norm(point - c.center) - c.radius; }},
                    obstacle.shape);
}

Circle bounding_circle(const Obstacle& obstacle) {
  return std::visit(Overloaded{[](const Circle& c) { return c; }}, obstacle.shape);
}

}  // namespace lcform
