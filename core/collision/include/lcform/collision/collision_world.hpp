// One collision world per scenario, built once with FCL and a broadphase
// manager, shared by the safety monitor and by the OMPL validity checker.
// Robots are discs of their footprint radius. (Contract agreed between the
// safety monitor and the planners; implemented in core/collision/src.)
//
// Shapes, chosen so that every robot-obstacle distance is exact: the plane is
// z = 0; a robot is an fcl::Sphered of its footprint radius centred in it, and
// obstacles are prisms standing on it, tall enough that their caps are never
// nearest: a disc is an fcl::Cylinderd, a box an fcl::Boxd, a polygon one
// fcl::Convexd extrusion per piece of its convex decomposition (polygon.hpp:
// ear clipping, then Hertel-Mehlhorn; a convex polygon is one piece). The
// sphere's section in the plane is the disc, so sphere-prism distance =
// disc-polygon distance. FCL has closed forms for sphere-cylinder and
// sphere-box (exact to ~1e-15 m, also in penetration). For a polygon,
// lcform's closed form in the plane (libccd's GJK, which FCL would call,
// allocates at every query and is good to ~1e-9 m): outside a piece, the
// centre's distance to the piece's edges, minus the radius, and the least
// over the pieces is the polygon's; with the centre inside a piece, the
// depth: the piece's sides as FCL half-spaces for a convex polygon, the
// distance to the polygon's own edges for a concave one (a diagonal between
// pieces is no surface; libccd's MPR penetration depth is only directional,
// 0.6 m off). Cylinder-cylinder GJK (1.8e-4 m off) is never used:
// robot-robot distance is analytic, |p_i - p_j| - r_i - r_j, in the safety
// monitor.
//
// Queries do not allocate (scratch objects are made once; no query reaches
// libccd). Queries reuse
// that scratch, so one CollisionWorld must not be queried from two threads.
#pragma once

#include <cstddef>
#include <memory>

#include "lcform/core/types.hpp"
#include "lcform/core/world.hpp"

namespace lcform::collision {

struct DistanceResult {
  double distance = 0.0;  // signed: footprint surface to obstacle surface [m]; < 0 in contact
  int obstacle = -1;      // index into World::obstacles, -1 if the world is empty
};

/// Obstacles are where the World declares them (t = 0). A moving obstacle
/// (World::obstacles[i].motion) is left out of the tree, so disc_distance,
/// disc_collides and swept_disc_collides see the static obstacles only; the
/// safety monitor queries each moving one by obstacle_distance and
/// obstacle_swept_collides in its own frame (the robot's position minus the
/// obstacle's displacement). A planner that plans on the world at a time
/// builds its CollisionWorld from world_at(world, t) (moving_world.hpp).
class CollisionWorld {
 public:
  /// Builds one FCL object per obstacle and a dynamic AABB tree over the static ones.
  explicit CollisionWorld(const World& world);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Signed distance from a disc of `radius` at `centre` to the nearest obstacle.
  DistanceResult disc_distance(Vec2 centre, double radius) const;
  /// True if the disc touches or overlaps an obstacle.
  bool disc_collides(Vec2 centre, double radius) const;
  /// True if a disc moving in a straight line from `from` to `to` touches an
  /// obstacle anywhere on the way (continuous check: no tunnelling). The swept
  /// disc is exactly a capsule (fcl::Capsuled lying in the plane, for the
  /// tree's candidates); the test is closed-form in the plane: the segment's
  /// distance to a disc's centre, or to a box's or polygon piece's edges with
  /// either end inside it a hit. Touching counts.
  bool swept_disc_collides(Vec2 from, Vec2 to, double radius) const;

  /// Signed distance from the disc to one obstacle, without the broadphase
  /// (for checks against brute force, and for moving obstacles) [m].
  double obstacle_distance(std::size_t obstacle, Vec2 centre, double radius) const;
  /// swept_disc_collides against one obstacle alone (for moving obstacles).
  bool obstacle_swept_collides(std::size_t obstacle, Vec2 from, Vec2 to, double radius) const;

  std::size_t num_obstacles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lcform::collision
