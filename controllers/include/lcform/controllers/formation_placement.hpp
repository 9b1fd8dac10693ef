// Where a follower stands when its formation set-points hold exactly: the
// inverse of the formation outputs of docs/equations.md section 3 (and its
// "Geometry of the set-points" paragraph in section 4).
//
// Used to place followers at the start of a run and by the tests. The
// distance l runs from a leader's CENTRE to the follower's HEAD, which lies d
// ahead of the follower's centre along the follower's heading theta.
#pragma once

#include <cmath>
#include <optional>

#include "lcform/core/types.hpp"

namespace lcform::controllers {

/// The follower's centre, given where its head must be and its heading [rad].
inline Pose centre_behind_head(Vec2 head, double theta, double d) {
  return {head.x - d * std::cos(theta), head.y - d * std::sin(theta), wrap_angle(theta)};
}

/// l-psi: the head at p_i - l (cos(psi + theta_i - pi), sin(psi + theta_i - pi)),
/// which inverts psi = wrap(atan2(r) - theta_i + pi) with r = p_i - h.
/// l [m] > 0, psi [rad], theta and d as above.
inline Pose place_separation_bearing(const Pose& leader, double l, double psi, double theta,
                                     double d) {
  const double direction = psi + leader.theta - kPi;  // of r = p_i - h
  const Vec2 head{leader.x - l * std::cos(direction), leader.y - l * std::sin(direction)};
  return centre_behind_head(head, theta, d);
}

/// l-l: the head on the intersection of the circle of radius l_a [m] about
/// leader a's centre and the circle of radius l_b [m] about leader b's centre.
/// mirror = false gives the intersection to the LEFT of the directed line from
/// a to b (cross(p_b - p_a, h - p_a) > 0), mirror = true the one to its RIGHT.
/// Empty when the circles do not meet (or the centres coincide); where they
/// touch, both choices give the touching point.
inline std::optional<Pose> place_separation_separation(Vec2 leader_a, Vec2 leader_b, double l_a,
                                                       double l_b, double theta, double d,
                                                       bool mirror) {
  const Vec2 ab = leader_b - leader_a;
  const double dist = norm(ab);
  if (!(dist > 0.0) || !(l_a > 0.0) || !(l_b > 0.0)) return std::nullopt;
  // Distance from a, along a->b, of the chord through both intersections.
  const double along = (l_a * l_a - l_b * l_b + dist * dist) / (2.0 * dist);
  const double across2 = l_a * l_a - along * along;
  if (across2 < 0.0) return std::nullopt;
  const double across = std::sqrt(across2);
  const Vec2 unit = (1.0 / dist) * ab;
  const Vec2 left{-unit.y, unit.x};
  const double side = mirror ? -1.0 : 1.0;
  const Vec2 head = leader_a + along * unit + (side * across) * left;
  return centre_behind_head(head, theta, d);
}

}  // namespace lcform::controllers
