// Moving obstacles' motions in closed form (motion.hpp; docs/equations.md section 13.1).
#include "lcform/core/motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "lcform/core/moving_world.hpp"
#include "overloaded.hpp"

namespace lcform {

namespace {

using detail::Overloaded;

double heading_of(Vec2 v) { return (v.x == 0.0 && v.y == 0.0) ? 0.0 : std::atan2(v.y, v.x); }

/// Corner i of a waypoint path (the closing segment ends at points[0]).
Vec2 corner(const WaypointMotion& m, std::size_t i) { return m.points[i % m.points.size()]; }

/// Length of the whole path [m] (closed with `loop`).
double path_total(const WaypointMotion& m) { return m.arc.empty() ? 0.0 : m.arc.back(); }

/// Time at which a path without `loop` reaches its last point [s].
double path_end_time(const WaypointMotion& m) { return path_total(m) / m.speed; }

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

MotionState waypoint_state(const WaypointMotion& m, double t) {
  MotionState s;
  const double total = path_total(m);
  const std::size_t segments = m.arc.size() - 1;
  double along = m.speed * std::max(t, 0.0);
  if (m.loop) {
    along = std::fmod(along, total);  // exact
  } else if (along >= total) {
    const Vec2 last = m.points.back();
    s.position = last;
    s.heading = heading_of(last - m.points[m.points.size() - 2]);
    return s;  // standing at the end, velocity zero
  }
  // The segment k with arc[k] <= along < arc[k + 1].
  const auto it = std::upper_bound(m.arc.begin(), m.arc.end(), along);
  std::size_t k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - m.arc.begin() - 1, 0));
  k = std::min(k, segments - 1);
  const Vec2 a = corner(m, k), b = corner(m, k + 1);
  const double length = m.arc[k + 1] - m.arc[k];
  const double u = (along - m.arc[k]) / length;
  s.position = a + u * (b - a);
  const Vec2 direction = (1.0 / length) * (b - a);
  s.velocity = m.speed * direction;
  s.heading = heading_of(direction);
  return s;
}

}  // namespace

const char* motion_name(const ObstacleMotion& motion) {
  return std::visit(Overloaded{[](const ConstantVelocityMotion&) { return "constant_velocity"; },
                               [](const WaypointMotion&) { return "waypoints"; },
                               [](const CircularMotion&) { return "circle"; }},
                    motion);
}

void prepare_waypoints(WaypointMotion& m) {
  m.arc.assign(1, 0.0);
  const std::size_t corners = m.points.size() + (m.loop ? 1 : 0);
  for (std::size_t i = 1; i < corners; ++i) m.arc.push_back(m.arc.back() + norm(corner(m, i) - corner(m, i - 1)));
}

MotionState motion_state(const ObstacleMotion& motion, Vec2 start, double t) {
  return std::visit(Overloaded{[&](const ConstantVelocityMotion& m) {
                                 return MotionState{start + t * m.velocity, m.velocity, heading_of(m.velocity)};
                               },
                               [&](const WaypointMotion& m) { return waypoint_state(m, t); },
                               [&](const CircularMotion& m) {
                                 const double phi = m.phase + m.angular_speed * t;
                                 const double c = std::cos(phi), s = std::sin(phi);
                                 const Vec2 velocity{-m.radius * m.angular_speed * s, m.radius * m.angular_speed * c};
                                 return MotionState{m.center + m.radius * Vec2{c, s}, velocity, heading_of(velocity)};
                               }},
                    motion);
}

double motion_path_length(const ObstacleMotion& motion, double t0, double t1) {
  const double span = std::max(t1 - t0, 0.0);
  return std::visit(Overloaded{[&](const ConstantVelocityMotion& m) { return norm(m.velocity) * span; },
                               [&](const WaypointMotion& m) {
                                 if (m.loop) return m.speed * span;
                                 const double end = path_end_time(m);
                                 return m.speed * std::max(std::min(t1, end) - std::min(std::max(t0, 0.0), end), 0.0);
                               },
                               [&](const CircularMotion& m) { return m.radius * std::abs(m.angular_speed) * span; }},
                    motion);
}

double motion_peak_speed(const ObstacleMotion& motion) {
  return std::visit(Overloaded{[](const ConstantVelocityMotion& m) { return norm(m.velocity); },
                               [](const WaypointMotion& m) { return m.speed; },
                               [](const CircularMotion& m) { return m.radius * std::abs(m.angular_speed); }},
                    motion);
}

std::string motion_start_problem(const ObstacleMotion& motion, Vec2 start) {
  constexpr double kTolerance = 1e-6;  // [m]
  if (const auto* w = std::get_if<WaypointMotion>(&motion)) {
    if (!w->points.empty() && norm(start - w->points.front()) > kTolerance)
      return "the path must start where the obstacle is: its centre is (" + num(start.x) + ", " + num(start.y) +
             "), the first point (" + num(w->points.front().x) + ", " + num(w->points.front().y) + ")";
  } else if (const auto* c = std::get_if<CircularMotion>(&motion)) {
    const double r = norm(start - c->center);
    if (std::abs(r - c->radius) > kTolerance)
      return "the obstacle must lie on its circle: its centre is " + num(r) + " m from the circle's centre, the radius is " +
             num(c->radius) + " m";
  }
  return {};
}

// ---------------------------------------------------------------------------
// The world with moving obstacles (moving_world.hpp).

Vec2 obstacle_reference_point(const Obstacle& obstacle) { return bounding_circle(obstacle).center; }

Vec2 obstacle_displacement(const Obstacle& obstacle, double t) {
  if (!obstacle.motion) return {};
  // Relative to the motion's own position at t = 0, so that the shape is
  // exactly where it is declared at the start.
  const Vec2 start = obstacle_reference_point(obstacle);
  return motion_state(*obstacle.motion, start, t).position - motion_state(*obstacle.motion, start, 0.0).position;
}

Shape translated(const Shape& shape, Vec2 offset) {
  return std::visit(Overloaded{[&](const Circle& c) { return Shape{Circle{c.center + offset, c.radius}}; },
                               [&](const Box& b) { return Shape{Box{b.center + offset, b.size, b.angle}}; },
                               [&](const ConvexPolygon& p) {
                                 ConvexPolygon q = p;
                                 for (Vec2& v : q.vertices) v = v + offset;
                                 return Shape{q};
                               }},
                    shape);
}

World world_at(const World& world, double t) {
  World out = world;
  for (Obstacle& o : out.obstacles) {
    if (!o.motion) continue;
    o.shape = translated(o.shape, obstacle_displacement(o, t));
    o.motion.reset();
  }
  return out;
}

namespace {

Vec2 nearest_on_polygon(const std::vector<Vec2>& v, Vec2 p) {
  Vec2 best = v.front();
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2 a = v[i], ab = v[(i + 1) % v.size()] - a;
    const double len2 = dot(ab, ab);
    const double u = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    const Vec2 q = a + u * ab;
    const double d2 = dot(p - q, p - q);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = q;
    }
  }
  return best;
}

}  // namespace

Vec2 nearest_outline_point(const Obstacle& obstacle, Vec2 point) {
  return std::visit(Overloaded{[&](const Circle& c) {
                                 const Vec2 away = point - c.center;
                                 const double length = norm(away);
                                 return length > 0.0 ? c.center + (c.radius / length) * away
                                                     : c.center + Vec2{c.radius, 0.0};
                               },
                               [&](const Box& b) {
                                 // In the box's frame (no allocation: this runs inside the step).
                                 const double ca = std::cos(b.angle), sa = std::sin(b.angle);
                                 const Vec2 d = point - b.center;
                                 const double hx = 0.5 * b.size.x, hy = 0.5 * b.size.y;
                                 double x = ca * d.x + sa * d.y, y = -sa * d.x + ca * d.y;
                                 if (std::abs(x) <= hx && std::abs(y) <= hy) {
                                   // Inside: onto the nearest side.
                                   if (hx - std::abs(x) < hy - std::abs(y)) x = std::copysign(hx, x);
                                   else y = std::copysign(hy, y);
                                 } else {
                                   x = std::clamp(x, -hx, hx);
                                   y = std::clamp(y, -hy, hy);
                                 }
                                 return b.center + Vec2{ca * x - sa * y, sa * x + ca * y};
                               },
                               [&](const ConvexPolygon& p) { return nearest_on_polygon(p.vertices, point); }},
                    obstacle.shape);
}

bool has_moving_obstacles(const World& world) {
  return std::any_of(world.obstacles.begin(), world.obstacles.end(), [](const Obstacle& o) { return o.motion.has_value(); });
}

}  // namespace lcform
