// Basic value types of lcform: poses, twists, points and angle wrapping.
// Units: metres, seconds, radians. Templated on the scalar so the same code
// runs on double and on ceres::Jet (docs/equations.md section 1).
#pragma once

#include <cmath>
#include <cstdint>

namespace lcform {

inline constexpr double kPi = 3.14159265358979323846;

inline constexpr double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline constexpr double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

/// Planar pose of a robot centre: x, y [m], heading theta [rad].
template <class T>
struct Pose_ {
  T x{};
  T y{};
  T theta{};
};

/// Unicycle input: linear speed v [m/s], angular speed omega [rad/s].
template <class T>
struct Twist_ {
  T v{};
  T omega{};
};

using Pose = Pose_<double>;
using Twist = Twist_<double>;

/// A point or vector in the plane [m].
struct Vec2 {
  double x{};
  double y{};
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }

/// Wraps an angle to (-pi, pi]. Written with atan2 so that its derivative is
/// exactly 1 for automatic differentiation; the branch only moves -pi to +pi.
/// (Used for ceres::Jet; double has the overload below.)
template <class T>
T wrap_angle(const T& angle) {
  using std::atan2;
  using std::cos;
  using std::sin;
  T wrapped = atan2(sin(angle), cos(angle));
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

/// The same for double, without trigonometry and exact: an angle already in
/// (-pi, pi] (most calls of the control loop) is returned as it is; one
/// within a turn of it is moved by one 2 pi, which is exact there (Sterbenz);
/// any other goes through the exact remainder of its division by 2 pi. Equal
/// to the template's result to within an ulp or two, and several times
/// faster (benchmarks/README.md). Non-template, so double arguments pick it.
inline double wrap_angle(double angle) {
  constexpr double kTwoPi = 2.0 * kPi;
  if (angle > -kPi && angle <= kPi) return angle;
  if (angle > kPi && angle <= 3.0 * kPi) return angle - kTwoPi;
  if (angle <= -kPi && angle > -3.0 * kPi) return angle + kTwoPi;
  double wrapped = std::remainder(angle, kTwoPi);  // in [-pi, pi], exact
  if (wrapped <= -kPi) wrapped += kTwoPi;
  return wrapped;
}

/// Head point of a robot, a distance d ahead of its centre (docs/equations.md 1).
template <class T>
void head_point(const Pose_<T>& pose, const T& d, T* hx, T* hy) {
  using std::cos;
  using std::sin;
  *hx = pose.x + d * cos(pose.theta);
  *hy = pose.y + d * sin(pose.theta);
}

}  // namespace lcform
