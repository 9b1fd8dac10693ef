// The world a formation moves in: obstacles, a target and an arrival radius.
// Obstacles hold a shape variant so that boxes and polygons can be added
// next to circles without changing the code that stores or loops over them;
// every shape answers `surface_distance` and `bounding_circle`.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "lcform/core/motion.hpp"
#include "lcform/core/types.hpp"

namespace lcform {

/// A disc obstacle: centre [m], radius [m].
struct Circle {
  Vec2 center;
  double radius = 0.0;
};

/// A rectangle: centre [m], full side lengths along its own axes [m], and
/// the angle of its first axis from the world x axis [rad].
struct Box {
  Vec2 center;
  Vec2 size;
  double angle = 0.0;
};

/// A simple polygon, convex or concave, vertices in counter-clockwise order
/// [m] (the loader accepts either order, refuses a self-intersecting one and
/// stores it counter-clockwise; polygon.hpp has the check and the convex
/// decomposition that FCL and the covering discs use).
struct Polygon {
  std::vector<Vec2> vertices;
};

/// The name the shape had while only convex polygons were accepted; kept
/// while code outside core (tuning/) still spells it. Prefer Polygon.
using ConvexPolygon = Polygon;

using Shape = std::variant<Circle, Box, Polygon>;

/// The corners of a box, counter-clockwise.
std::vector<Vec2> box_corners(const Box& box);

struct Obstacle {
  std::string name;
  Shape shape;  // where it is at t = 0
  /// How it moves (moving_world.hpp); absent: it stands still.
  std::optional<ObstacleMotion> motion = std::nullopt;
};

/// Signed distance from a point to the obstacle's surface [m] (negative
/// inside), exact for every shape (concave polygons too): surface_distance_t
/// of surface_distance.hpp on double.
double surface_distance(const Obstacle& obstacle, Vec2 point);

/// A circle that covers the obstacle (the obstacle itself for a disc; for a
/// box or polygon the circle about its vertex centroid through its farthest vertex).
Circle bounding_circle(const Obstacle& obstacle);

/// "circle", "box" or "polygon".
const char* shape_name(const Shape& shape);

struct OccupancyMap;  // occupancy_map.hpp

struct World {
  /// The scenario's obstacles, then (with a map) the map's boxes.
  std::vector<Obstacle> obstacles;
  /// Where the leader is sent; absent for runs that only track an analytic
  /// reference (they end after their duration with status `completed`).
  std::optional<Vec2> target;
  double arrival_radius = 0.05;  // [m] leader centre within this of the target: reached
  /// `world.map`: an occupancy map whose blocked cells are the boxes
  /// obstacles[map_first_obstacle..] (occupancy_map.hpp); null without one.
  std::shared_ptr<const OccupancyMap> map;
  std::size_t map_first_obstacle = 0;
  /// Obstacle i is one of the map's boxes.
  bool from_map(std::size_t i) const { return map != nullptr && i >= map_first_obstacle; }
};

}  // namespace lcform
