// Construction and sampling of a polyline with corners rounded by arcs (see rounded_path.hpp).
#include "lcform/planners/rounded_path.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace lcform::planners {

namespace {
constexpr double kSamePoint = 1e-9;  // [m] points closer than this are one point
constexpr double kStraight = 1e-12;  // [rad] turns smaller than this need no arc
constexpr double kReversal = 1e-6;   // [rad] turns within this of pi cannot be rounded
constexpr double kFitSlack = 1e-12;  // [m] rounding slack when arcs exactly fill a segment

double heading_of(Vec2 d) {
  return std::atan2(d.y, d.x);
}
}  // namespace

RoundedPath build_rounded_path(const std::vector<Vec2>& points, double turn_radius) {
  RoundedPath path;
  auto fail = [&path](std::string why) {
    path.ok = false;
    path.message = std::move(why);
    path.pieces.clear();
    return path;
  };
  if (!(turn_radius > 0.0) || !std::isfinite(turn_radius)) return fail("turn_radius must be > 0");

  std::vector<Vec2> p;
  for (const Vec2& q : points) {
    if (!std::isfinite(q.x) || !std::isfinite(q.y)) return fail("a waypoint is not finite");
    if (p.empty() || norm(q - p.back()) > kSamePoint) p.push_back(q);
  }
  if (p.size() < 2) return fail("need at least two distinct points (the start and one waypoint)");

  const std::size_t n_segments = p.size() - 1;
  std::vector<double> length(n_segments);
  std::vector<double> heading(n_segments);
  for (std::size_t i = 0; i < n_segments; ++i) {
    length[i] = norm(p[i + 1] - p[i]);
    heading[i] = heading_of(p[i + 1] - p[i]);
  }
  // turn[k] and tangent[k]: the corner at point k (0 and the last have none).
  std::vector<double> turn(p.size(), 0.0);
  std::vector<double> tangent(p.size(), 0.0);
  for (std::size_t k = 1; k + 1 < p.size(); ++k) {
    turn[k] = wrap_angle(heading[k] - heading[k - 1]);
    if (std::abs(turn[k]) > kPi - kReversal) {
      std::ostringstream why;
      why << "waypoint " << k << " reverses the path; a reversal cannot be rounded by an arc";
      return fail(why.str());
    }
    if (std::abs(turn[k]) > kStraight) tangent[k] = turn_radius * std::tan(0.5 * std::abs(turn[k]));
  }
  for (std::size_t i = 0; i < n_segments; ++i) {
    if (tangent[i] + tangent[i + 1] > length[i] + kFitSlack) {
      std::ostringstream why;
      why << "segment " << i << " (" << length[i] << " m) is too short for turn_radius " << turn_radius
          << " m (its corner arcs need " << tangent[i] + tangent[i + 1] << " m)";
      return fail(why.str());
    }
  }

  double s = 0.0;
  auto add = [&](Vec2 start, double h0, double curvature, double len) {
    if (!(len > 0.0)) return;
    path.pieces.push_back({start, h0, curvature, len, s});
    s += len;
  };
  for (std::size_t i = 0; i < n_segments; ++i) {
    const Vec2 d = (1.0 / length[i]) * (p[i + 1] - p[i]);
    const double line_length = std::max(0.0, length[i] - tangent[i] - tangent[i + 1]);
    add(p[i] + tangent[i] * d, heading[i], 0.0, line_length);
    const std::size_t k = i + 1;  // the corner at the end of segment i
    if (tangent[k] > 0.0) {
      const double curvature = (turn[k] > 0.0 ? 1.0 : -1.0) / turn_radius;
      add(p[k] - tangent[k] * d, heading[i], curvature, turn_radius * std::abs(turn[k]));
    }
  }
  path.length = s;
  path.ok = !path.pieces.empty();
  if (!path.ok) path.message = "the path has zero length";
  return path;
}

PathSample sample_piece(const PathPiece& piece, double u) {
  PathSample out;
  out.curvature = piece.curvature;
  const double h = piece.heading0 + piece.curvature * u;
  if (piece.curvature == 0.0) {
    out.pose = {piece.start.x + u * std::cos(h), piece.start.y + u * std::sin(h), wrap_angle(h)};
  } else {
    // Integral of (cos, sin)(h0 + kappa v) dv from 0 to u.
    const double r = 1.0 / piece.curvature;
    out.pose = {piece.start.x + r * (std::sin(h) - std::sin(piece.heading0)),
                piece.start.y - r * (std::cos(h) - std::cos(piece.heading0)), wrap_angle(h)};
  }
  return out;
}

PathSample sample_rounded_path(const RoundedPath& path, double s) {
  const double clamped = std::clamp(s, 0.0, path.length);
  // The last piece whose start s0 <= clamped.
  auto it = std::upper_bound(path.pieces.begin(), path.pieces.end(), clamped,
                             [](double value, const PathPiece& piece) { return value < piece.s0; });
  const PathPiece& piece = it == path.pieces.begin() ? path.pieces.front() : *(it - 1);
  return sample_piece(piece, std::min(clamped - piece.s0, piece.length));
}

Reference reference_along_path(const RoundedPath& path, double speed, double t) {
  Reference r;
  if (path.pieces.empty()) return r;  // setup failed or not called
  const double s = speed * t;
  const PathSample p = sample_rounded_path(path, s);
  r.pose = p.pose;
  if (s >= path.length) {
    r.mode = ReferenceMode::arrived;  // held at the last point
    r.v = 0.0;
    r.omega = 0.0;
  } else {
    r.mode = ReferenceMode::trajectory;
    r.v = speed;
    r.omega = speed * p.curvature;
  }
  return r;
}

}  // namespace lcform::planners
