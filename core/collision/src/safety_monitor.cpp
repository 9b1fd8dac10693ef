// Per-frame clearances and the continuous check (see safety_monitor.hpp).
#include "lcform/collision/safety_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lcform::collision {

namespace {


/// Smallest |a + s (b - a)| over s in [0, 1] [m].
double closest_approach(Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  const double s = len2 > 0.0 ? std::clamp(-dot(a, d) / len2, 0.0, 1.0) : 0.0;
  return norm(a + s * d);
}

}  // namespace

SafetyMonitor::SafetyMonitor(const CollisionWorld& world, const Scenario& scenario)
    : world_(world), dt_(scenario.simulation.dt) {
  const std::size_t n = scenario.robots.size();
  radius_.resize(n);
  for (std::size_t i = 0; i < n; ++i) radius_[i] = scenario.robots[i].radius;
  previous_centre_.assign(n, Vec2{});
  previous_speed_.assign(n, 0.0);
  previous_touching_.assign(n, 0);
}

bool SafetyMonitor::measure(StepFrame& frame) {
  const std::size_t n = frame.robots.size();
  const bool has_previous = previous_step_ >= 0 && frame.step > previous_step_;
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    RobotFrame& rf = frame.robots[i];
    SafetySample& s = rf.safety;
    const Vec2 p{rf.pose.x, rf.pose.y};
    s = SafetySample{};

    // Obstacles: FCL.
    bool swept = false;
    if (world_.num_obstacles() > 0) {
      const DistanceResult nearest = world_.disc_distance(p, radius_[i]);
      s.obstacle_clearance = nearest.distance;
      s.obstacle = nearest.obstacle;
      if (has_previous && !(s.obstacle_clearance <= 0.0)) {
        const Vec2 p0 = previous_centre_[i];
        const double path = std::abs(previous_speed_[i]) * dt_ * static_cast<double>(frame.step - previous_step_);
        const double chord = norm(p - p0);
        const double bulge = 0.5 * std::sqrt(std::max(0.0, path * path - chord * chord));
        swept = world_.swept_disc_collides(p0, p, radius_[i] + bulge);
      }
    }

    // Other robots: analytic, at the frame and along straight lines since the previous one.
    bool swept_robot = false;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Pose& q = frame.robots[j].pose;
      const double reach = radius_[i] + radius_[j];
      const double c = std::hypot(p.x - q.x, p.y - q.y) - reach;
      if (c < s.robot_clearance) {
        s.robot_clearance = c;
        s.robot = static_cast<int>(j);
      }
      if (has_previous && c > 0.0) {
        const Vec2 before = previous_centre_[i] - previous_centre_[j];
        const Vec2 after = p - Vec2{q.x, q.y};
        swept_robot = swept_robot || closest_approach(before, after) <= reach;
      }
    }

    const bool touching = s.obstacle_clearance <= 0.0 || s.robot_clearance <= 0.0;
    s.in_collision = touching || swept || swept_robot;
    s.swept_only = !touching && (swept || swept_robot) && (previous_touching_[i] == 0);
    any = any || s.in_collision;
  }
  // Remember this frame only after every robot used the previous one.
  for (std::size_t i = 0; i < n; ++i) {
    const RobotFrame& rf = frame.robots[i];
    previous_centre_[i] = Vec2{rf.pose.x, rf.pose.y};
    previous_speed_[i] = rf.applied.v;
    previous_touching_[i] = (rf.safety.obstacle_clearance <= 0.0 || rf.safety.robot_clearance <= 0.0) ? 1 : 0;
  }
  previous_step_ = frame.step;
  return any;
}

}  // namespace lcform::collision
