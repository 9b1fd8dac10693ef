// The vortex field generator (vortex_field.hpp): options, the field, the
// motion of the reference point and the progress test.
#include "vortex_field.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "lcform/core/world.hpp"

namespace external {

using lcform::Range;
using lcform::Vec2;

const lcform::ParamTable<VortexFieldGenerator::Options>& VortexFieldGenerator::param_table() {
  static const lcform::ParamTable<Options> table = [] {
    lcform::ParamTable<Options> t;
    t.real("speed", &Options::speed, "m/s", "reference speed along the field", Range::positive())
        .real("k_vortex", &Options::k_vortex, "", "weight of the field round an obstacle at contact (> 1 keeps off it)",
              Range{1.0, 100.0, true, true})
        .real("rho0", &Options::rho0, "m", "clearance beyond which an obstacle does not act", Range::positive())
        .real("max_turn_rate", &Options::max_turn_rate, "rad/s", "largest turn rate of the reference",
              Range::positive())
        .real("stuck_window", &Options::stuck_window, "s", "window of the progress test", Range::positive())
        .real("stuck_progress", &Options::stuck_progress, "m",
              "stuck when the reference moves less than this (net) over stuck_window", Range::non_negative());
    return t;
  }();
  return table;
}

lcform::GeneratorSpecs VortexFieldGenerator::specs() const {
  lcform::GeneratorSpecs s;
  s.reactive = true;
  s.needs_target = true;
  s.uses_leader_pose = false;  // P moves on its own: the tuner may treat the reference as fixed
  return s;
}

lcform::SetupResult VortexFieldGenerator::setup(const lcform::PlanningProblem& problem) {
  clear();
  lcform::SetupResult result;
  if (problem.world == nullptr || !problem.world->target || !(problem.dt > 0.0)) {
    result.ok = false;
    result.message = "vortex_field: needs a world with a target and a control period > 0";
    return result;
  }
  obstacles_ = problem.world->obstacles;  // setup may allocate; the steps do not
  sense_.assign(obstacles_.size(), 0);
  formation_radius_ = problem.formation_radius;
  target_ = *problem.world->target;
  point_ = {problem.leader_start.x, problem.leader_start.y};
  heading_ = problem.leader_start.theta;
  window_steps_ = std::max(1L, static_cast<long>(std::llround(options_.stuck_window / problem.dt)));
  history_.assign(static_cast<std::size_t>(window_steps_ + 1), point_);
  ready_ = true;
  arrived_ = lcform::norm(target_ - point_) == 0.0;
  choose_senses(point_);
  update_reference(problem.dt);
  return result;
}

lcform::Reference VortexFieldGenerator::reference(double /*t*/, const lcform::Pose& /*leader*/) { return current_; }

namespace {
/// Outward unit normal of `o` at p, by central differences of the surface distance [-].
Vec2 outward_normal(const lcform::Obstacle& o, Vec2 p) {
  const double h = 1e-5;  // [m]
  const Vec2 g{lcform::surface_distance(o, Vec2{p.x + h, p.y}) - lcform::surface_distance(o, Vec2{p.x - h, p.y}),
               lcform::surface_distance(o, Vec2{p.x, p.y + h}) - lcform::surface_distance(o, Vec2{p.x, p.y - h})};
  const double n = lcform::norm(g);
  return n > 0.0 ? (1.0 / n) * g : Vec2{1.0, 0.0};
}
}  // namespace

void VortexFieldGenerator::choose_senses(Vec2 p) {
  const Vec2 to_target = target_ - p;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const double rho = lcform::surface_distance(obstacles_[i], p) - formation_radius_;
    if (rho >= options_.rho0) {
      sense_[i] = 0;  // outside the influence: choose again on the next entry
    } else if (sense_[i] == 0) {
      const Vec2 n = outward_normal(obstacles_[i], p);
      const Vec2 t{-n.y, n.x};  // n turned by +90 deg
      sense_[i] = t.x * to_target.x + t.y * to_target.y >= 0.0 ? 1 : -1;
    }
  }
}

Vec2 VortexFieldGenerator::direction(Vec2 p, int* dominant) const {
  const Vec2 to_target = target_ - p;
  const double distance = lcform::norm(to_target);
  Vec2 u = distance > 0.0 ? (1.0 / distance) * to_target : Vec2{};
  int best = -1;
  double best_weight = 0.0;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const double rho = lcform::surface_distance(obstacles_[i], p) - formation_radius_;
    if (rho >= options_.rho0) continue;
    const double w = options_.k_vortex * std::max(0.0, 1.0 - rho / options_.rho0);
    const Vec2 n = outward_normal(obstacles_[i], p);
    const double s = sense_[i] < 0 ? -1.0 : 1.0;
    u = u + w * Vec2{n.x - s * n.y, n.y + s * n.x};  // w (s t + n), t = (-n_y, n_x)
    if (w > best_weight) {
      best = static_cast<int>(i);
      best_weight = w;
    }
  }
  if (dominant != nullptr) *dominant = best;
  const double n = lcform::norm(u);
  return n > 0.0 ? (1.0 / n) * u : Vec2{std::cos(heading_), std::sin(heading_)};
}

void VortexFieldGenerator::advance(double /*t*/, double dt) {
  if (!ready_ || arrived_ || stuck_ || !(dt > 0.0)) return;
  if (lcform::norm(target_ - point_) <= options_.speed * dt) {
    point_ = target_;
    arrived_ = true;
  } else {
    const double mean_heading = heading_ + 0.5 * omega_ * dt;
    point_ = point_ + (v_ * dt) * Vec2{std::cos(mean_heading), std::sin(mean_heading)};
    heading_ = lcform::wrap_angle(heading_ + omega_ * dt);
  }
  ++steps_;
  history_[static_cast<std::size_t>(steps_ % (window_steps_ + 1))] = point_;
  if (!arrived_ && steps_ >= window_steps_) {
    const Vec2 before = history_[static_cast<std::size_t>((steps_ - window_steps_) % (window_steps_ + 1))];
    if (lcform::norm(point_ - before) < options_.stuck_progress) stuck_ = true;
  }
  choose_senses(point_);
  update_reference(dt);
}

void VortexFieldGenerator::clear() {
  obstacles_.clear();
  sense_.clear();
  formation_radius_ = 0.0;
  target_ = point_ = {};
  heading_ = 0.0;
  history_.clear();
  steps_ = 0;
  window_steps_ = 1;
  v_ = omega_ = 0.0;
  ready_ = arrived_ = stuck_ = false;
  current_ = lcform::Reference{};
}

void VortexFieldGenerator::update_reference(double dt) {
  lcform::Reference r;
  v_ = omega_ = 0.0;
  if (!ready_) {
    current_ = r;
    return;
  }
  r.pose = {point_.x, point_.y, heading_};
  if (arrived_ || stuck_) {
    r.mode = arrived_ ? lcform::ReferenceMode::arrived : lcform::ReferenceMode::stuck;
    current_ = r;
    return;
  }
  int dominant = -1;
  const Vec2 u = direction(point_, &dominant);
  const double delta = lcform::wrap_angle(std::atan2(u.y, u.x) - heading_);
  omega_ = std::clamp(delta / dt, -options_.max_turn_rate, options_.max_turn_rate);
  v_ = options_.speed * std::max(0.0, std::cos(delta));
  r.v = v_;
  r.omega = omega_;
  r.mode = dominant < 0 ? lcform::ReferenceMode::to_target : lcform::ReferenceMode::trajectory;
  r.obstacle = dominant;
  current_ = r;
}

}  // namespace external
