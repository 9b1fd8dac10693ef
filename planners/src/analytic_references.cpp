// Options and evaluation of the analytic reference generators (see analytic_references.hpp).
#include "lcform/planners/analytic_references.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "lcform/planners/analytic_curves.hpp"

namespace lcform::planners {

namespace {
Reference trajectory_reference(const CurveSample<double>& c) {
  Reference r;
  r.pose = c.pose;
  r.v = c.v;
  r.omega = c.omega;
  r.mode = ReferenceMode::trajectory;
  r.obstacle = -1;
  return r;
}

SetupResult failed(std::string why) {
  SetupResult r;
  r.ok = false;
  r.message = std::move(why);
  return r;
}
}  // namespace

// ---- line ----

const ParamTable<LineReference::Options>& LineReference::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.tunable("speed", &Options::speed, "m/s", "speed along the line", Range::positive());
    t.degrees("heading_deg", &Options::heading, "direction of the line", Range::closed(-360.0, 360.0));
    t.flag("relative", &Options::relative,
           "true: heading_deg is relative to the leader's start heading; false: world frame");
    return t;
  }();
  return table;
}

SetupResult LineReference::setup(const PlanningProblem& problem) {
  const Pose& s = problem.leader_start;
  const double heading = options_.relative ? s.theta + options_.heading : options_.heading;
  start_ = {s.x, s.y, wrap_angle(heading)};
  return {};
}

Reference LineReference::reference(double t, const Pose& /*leader*/) {
  return trajectory_reference(line_sample(start_, start_.theta, options_.speed, t));
}

// ---- circle ----

const ParamTable<CircleReference::Options>& CircleReference::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.tunable("speed", &Options::speed, "m/s", "speed along the circle", Range::positive());
    t.tunable("radius", &Options::radius, "m", "radius of the circle", Range::positive());
    t.flag("clockwise", &Options::clockwise, "true: turn right (centre on the start's right)");
    return t;
  }();
  return table;
}

SetupResult CircleReference::setup(const PlanningProblem& problem) {
  start_ = problem.leader_start;
  return {};
}

Reference CircleReference::reference(double t, const Pose& /*leader*/) {
  return trajectory_reference(circle_sample(start_, options_.radius, options_.clockwise, options_.speed, t));
}

// ---- figure eight ----

const ParamTable<FigureEightReference::Options>& FigureEightReference::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.tunable("half_width", &Options::half_width, "m", "half the length of the eight (a)", Range::positive());
    t.tunable("half_height", &Options::half_height, "m", "half the width of each loop (b)", Range::positive());
    t.tunable("period", &Options::period, "s", "time of one full eight", Range::positive());
    return t;
  }();
  return table;
}

SetupResult FigureEightReference::setup(const PlanningProblem& problem) {
  start_ = problem.leader_start;
  return {};
}

Reference FigureEightReference::reference(double t, const Pose& /*leader*/) {
  return trajectory_reference(
      figure_eight_sample(start_, options_.half_width, options_.half_height, options_.period, t));
}

// ---- waypoints ----

const ParamTable<WaypointsReference::Options>& WaypointsReference::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.points("points", &Options::points, "m", "points to pass, after the leader's start position");
    t.tunable("speed", &Options::speed, "m/s", "constant speed along the path", Range::positive());
    t.tunable("turn_radius", &Options::turn_radius, "m", "radius of the arcs that round the corners",
           Range::positive());
    t.flag("relative", &Options::relative,
           "true: points in the leader's start frame (x ahead, y left); false: world frame");
    return t;
  }();
  return table;
}

GeneratorSpecs WaypointsReference::specs() const {
  GeneratorSpecs s;
  s.uses_leader_pose = false;  // the reference never looks at the leader's measured pose
  s.can_fail = true;  // corners too tight for turn_radius
  return s;
}

SetupResult WaypointsReference::setup(const PlanningProblem& problem) {
  const Pose& s = problem.leader_start;
  std::vector<Vec2> points{{s.x, s.y}};
  const double c = std::cos(s.theta);
  const double sn = std::sin(s.theta);
  for (const Vec2& p : options_.points) {
    points.push_back(options_.relative ? Vec2{s.x + c * p.x - sn * p.y, s.y + sn * p.x + c * p.y} : p);
  }
  path_ = build_rounded_path(points, options_.turn_radius);
  if (!path_.ok) return failed("waypoints: " + path_.message);
  return {};
}

Reference WaypointsReference::reference(double t, const Pose& /*leader*/) {
  return reference_along_path(path_, options_.speed, t);
}

}  // namespace lcform::planners
