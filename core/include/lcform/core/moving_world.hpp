// The world with moving obstacles (motion.hpp; docs/equations.md section
// 13.1): where an obstacle is at a time, and the world as it stands then.
#pragma once

#include "lcform/core/motion.hpp"
#include "lcform/core/world.hpp"

namespace lcform {

/// The reference point of an obstacle (what its motion moves) [m].
Vec2 obstacle_reference_point(const Obstacle& obstacle);

/// How far an obstacle has moved from where it is declared, at time t [m]
/// (zero for a static one).
Vec2 obstacle_displacement(const Obstacle& obstacle, double t);

/// The shape moved by `offset` [m].
Shape translated(const Shape& shape, Vec2 offset);

/// The world as it stands at time t: every moving obstacle moved to where it
/// is then, and no motion left (what a planner plans on).
World world_at(const World& world, double t);

/// The point of the obstacle's outline nearest to `point` [m] (for a point
/// inside, the nearest point of the outline too).
Vec2 nearest_outline_point(const Obstacle& obstacle, Vec2 point);

/// Whether any obstacle of the world moves.
bool has_moving_obstacles(const World& world);

}  // namespace lcform
