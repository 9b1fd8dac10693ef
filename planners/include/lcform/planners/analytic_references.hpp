// Reference generators "line", "circle", "figure_eight" and "waypoints": closed-form unicycle motions
// for tracking without obstacles (no paper equation; the feasible references of docs/equations.md section 2).
//
// Thin shells over analytic_curves.hpp and rounded_path.hpp: they hold the
// options and the start pose, and evaluate the curve at the time t given to
// reference(t, leader), taken as the time since the start of the run [s]
// (t = 0 at the leader's start pose). They are stateless in time, so
// advance() does nothing, and they ignore the leader's measured pose.
// Mode `trajectory`; the waypoints reference holds still at its last point
// (mode `arrived`, v = omega = 0) once its path is run through.
#pragma once

#include <utility>
#include <vector>

#include "lcform/core/params.hpp"
#include "lcform/core/reference_generator.hpp"
#include "lcform/planners/rounded_path.hpp"

namespace lcform::planners {

/// An analytic curve: a function of time, never of the leader's pose.
inline GeneratorSpecs analytic_specs() {
  GeneratorSpecs s;
  s.uses_leader_pose = false;
  return s;
}

/// A straight line from the leader's start position at constant speed.
class LineReference final : public ReferenceGenerator {
 public:
  struct Options {
    double speed = 0.2;    // [m/s]
    double heading = 0.0;  // [rad]; written `heading_deg` in degrees
    bool relative = true;  // true: heading is added to the leader's start heading; false: world frame
  };
  static const ParamTable<Options>& param_table();
  explicit LineReference(Options options) : options_(options) {}

  GeneratorSpecs specs() const override { return analytic_specs(); }
  SetupResult setup(const PlanningProblem& problem) override;
  Reference reference(double t, const Pose& leader) override;
  void advance(double /*t*/, double /*dt*/) override {}
  void clear() override { start_ = {}; }

 private:
  Options options_;
  Pose start_;  // start position, with the line's heading
};

/// A circle through the leader's start position, tangent to its start heading.
class CircleReference final : public ReferenceGenerator {
 public:
  struct Options {
    double speed = 0.2;      // [m/s]
    double radius = 1.0;     // [m]
    bool clockwise = false;  // true: centre on the start's right, omega_r = -speed/radius
  };
  static const ParamTable<Options>& param_table();
  explicit CircleReference(Options options) : options_(options) {}

  GeneratorSpecs specs() const override { return analytic_specs(); }
  SetupResult setup(const PlanningProblem& problem) override;
  Reference reference(double t, const Pose& leader) override;
  void advance(double /*t*/, double /*dt*/) override {}
  void clear() override { start_ = {}; }

 private:
  Options options_;
  Pose start_;
};

/// A Gerono figure eight starting at the leader's start pose, along its heading.
class FigureEightReference final : public ReferenceGenerator {
 public:
  struct Options {
    double half_width = 1.0;   // a: x extent +-a in the curve's frame [m]
    double half_height = 0.5;  // b: y extent +-b in the curve's frame [m]
    double period = 60.0;      // time of one full eight [s]
  };
  static const ParamTable<Options>& param_table();
  explicit FigureEightReference(Options options) : options_(options) {}

  GeneratorSpecs specs() const override { return analytic_specs(); }
  SetupResult setup(const PlanningProblem& problem) override;
  Reference reference(double t, const Pose& leader) override;
  void advance(double /*t*/, double /*dt*/) override {}
  void clear() override { start_ = {}; }

 private:
  Options options_;
  Pose start_;
};

/// From the leader's start position through a list of points at constant
/// speed, corners rounded by arcs of turn_radius (|omega_r| <= speed / turn_radius).
class WaypointsReference final : public ReferenceGenerator {
 public:
  struct Options {
    std::vector<Vec2> points{{1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};  // [m]
    double speed = 0.2;                                            // [m/s]
    double turn_radius = 0.2;                                      // corner arc radius [m]
    bool relative = true;  // true: points in the leader's start frame (x ahead, y left); false: world
  };
  static const ParamTable<Options>& param_table();
  explicit WaypointsReference(Options options) : options_(std::move(options)) {}

  GeneratorSpecs specs() const override;
  SetupResult setup(const PlanningProblem& problem) override;
  Reference reference(double t, const Pose& leader) override;
  void advance(double /*t*/, double /*dt*/) override {}
  void clear() override { path_ = {}; }

  /// The path built by setup (for tests).
  const RoundedPath& path() const { return path_; }

 private:
  Options options_;
  RoundedPath path_;
};

}  // namespace lcform::planners
