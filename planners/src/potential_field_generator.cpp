// Khatib's potential field as a leader reference: options, the gradient, the
// motion of the reference point and the local-minimum test (see the header).
#include "lcform/planners/potential_field_generator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "lcform/core/fixed_buffer.hpp"
#include "lcform/core/moving_world.hpp"
#include "lcform/core/occupancy_map.hpp"

namespace lcform::planners {

const ParamTable<PotentialFieldGenerator::Options>& PotentialFieldGenerator::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.tunable("speed", &Options::speed, "m/s", "reference speed along the normalised negative gradient",
           Range::positive());
    t.tunable("k_att", &Options::k_att, "", "attractive gain (U_att = k_att d^2 / 2 within conic_distance)",
           Range::positive());
    t.tunable("conic_distance", &Options::conic_distance, "m",
           "attraction is quadratic within this distance of the target and conic beyond", Range::positive());
    t.tunable("k_rep", &Options::k_rep, "m^4", "repulsive gain (U_rep = k_rep (1/rho - 1/rho0)^2 / 2)",
           Range::non_negative());
    t.tunable("rho0", &Options::rho0, "m",
           "influence distance: obstacles farther than this from the formation disc do not repel",
           Range::positive());
    t.real("rho_min", &Options::rho_min, "m", "floor of the distance rho, keeps the repulsion finite",
           Range::positive());
    t.real("fd_step", &Options::fd_step, "m", "central finite-difference step of the distance gradient",
           Range{0.0, 0.1, true, false});
    t.real("stuck_window", &Options::stuck_window, "s", "window of the local-minimum progress test",
           Range::positive());
    t.real("stuck_progress", &Options::stuck_progress, "m",
           "stuck when the reference moves less than this (net) over stuck_window", Range::non_negative());
    t.real("min_gradient", &Options::min_gradient, "m",
           "stuck when |grad U| falls below this away from the target", Range::non_negative());
    t.tunable("max_turn_rate", &Options::max_turn_rate, "rad/s", "largest turn rate of the reference",
           Range::positive());
    return t;
  }();
  return table;
}

PotentialFieldGenerator::PotentialFieldGenerator(Options options) : options_(options) {}

GeneratorSpecs PotentialFieldGenerator::specs() const {
  GeneratorSpecs s;
  s.uses_leader_pose = false;  // the reference never looks at the leader's measured pose
  s.reactive = true;
  s.needs_target = true;
  s.observes_moving = true;  // moving obstacles and other teams' robots repel where they are (see the header)
  return s;
}

SetupResult PotentialFieldGenerator::setup(const PlanningProblem& problem) {
  clear();
  SetupResult result;
  auto fail = [&result](std::string why) {
    result.ok = false;
    result.message = std::move(why);
    return result;
  };
  if (problem.world == nullptr) return fail("potential_field: no world given");
  if (!problem.world->target) return fail("potential_field: the world has no target");
  if (!(problem.dt > 0.0)) return fail("potential_field: the control period must be > 0");
  // A map's boxes repel through its distance field instead, as one obstacle.
  obstacles_.assign(problem.world->obstacles.begin(),
                    problem.world->obstacles.begin() +
                        static_cast<std::ptrdiff_t>(problem.world->map ? problem.world->map_first_obstacle
                                                                       : problem.world->obstacles.size()));
  start_point_.clear();
  for (const Obstacle& o : obstacles_) start_point_.push_back(obstacle_reference_point(o));
  offset_.assign(obstacles_.size(), Vec2{});
  moved_.assign(obstacles_.size(), 0);
  others_.clear();
  others_.reserve(problem.max_moving);
  map_ = problem.world->map;
  map_obstacle_ = map_ != nullptr ? static_cast<int>(problem.world->map_first_obstacle) : -1;
  formation_radius_ = problem.formation_radius;
  target_ = *problem.world->target;
  point_ = {problem.leader_start.x, problem.leader_start.y};
  heading_ = problem.leader_start.theta;
  dt_ = problem.dt;
  window_steps_ = std::max(1L, static_cast<long>(std::llround(options_.stuck_window / dt_)));
  history_.assign(static_cast<std::size_t>(window_steps_ + 1), point_);
  ready_ = true;
  arrived_ = norm(target_ - point_) == 0.0;
  update_reference(dt_);
  return result;
}

Reference PotentialFieldGenerator::reference(double /*t*/, const Pose& /*leader*/) {
  return current_;
}

Vec2 PotentialFieldGenerator::gradient(Vec2 p, int* dominant) const {
  // Attraction: quadratic within d*, conic beyond (constant magnitude k_att d*).
  const Vec2 to_p = p - target_;
  const double d = norm(to_p);
  Vec2 g = d <= options_.conic_distance ? options_.k_att * to_p
                                        : (options_.k_att * options_.conic_distance / d) * to_p;
  int best = -1;
  double best_magnitude = 0.0;
  const double h = options_.fd_step;
  // One repulsive term per obstacle (index `index`, distance function `distance`).
  auto repel = [&](int index, const auto& distance) {
    const double surface = distance(p) - formation_radius_;
    if (surface >= options_.rho0) return;
    const double rho = std::max(surface, options_.rho_min);
    // d rho / dp by central differences of the surface distance.
    const Vec2 grad_rho{(distance(Vec2{p.x + h, p.y}) - distance(Vec2{p.x - h, p.y})) / (2.0 * h),
                        (distance(Vec2{p.x, p.y + h}) - distance(Vec2{p.x, p.y - h})) / (2.0 * h)};
    // dU_rep / dp = -k_rep (1/rho - 1/rho0) / rho^2 * d rho / dp.
    const double factor = -options_.k_rep * (1.0 / rho - 1.0 / options_.rho0) / (rho * rho);
    const Vec2 rep = factor * grad_rho;
    g = g + rep;
    const double magnitude = norm(rep);
    if (best < 0 || magnitude > best_magnitude) {
      best = index;
      best_magnitude = magnitude;
    }
  };
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    const Obstacle& o = obstacles_[i];
    if (moved_[i]) {
      const Vec2 offset = offset_[i];
      repel(static_cast<int>(i), [&o, offset](Vec2 q) { return surface_distance(o, q - offset); });
    } else {
      repel(static_cast<int>(i), [&o](Vec2 q) { return surface_distance(o, q); });
    }
  }
  // Other teams' robots: discs, named as no obstacle (Reference::obstacle keeps the obstacles' dominant one).
  const int dominant_obstacle = best;
  const double dominant_magnitude = best_magnitude;
  for (const Circle& c : others_) repel(-1, [&c](Vec2 q) { return norm(q - c.center) - c.radius; });
  best = dominant_obstacle;
  best_magnitude = dominant_magnitude;
  if (map_ != nullptr) repel(map_obstacle_, [this](Vec2 q) { return map_->distance(q); });
  if (dominant != nullptr) *dominant = best;
  return g;
}

Vec2 PotentialFieldGenerator::descent_direction(Vec2 p, double* gradient_norm, int* dominant) const {
  const Vec2 g = gradient(p, dominant);
  const double n = norm(g);
  if (gradient_norm != nullptr) *gradient_norm = n;
  if (!(n > 0.0)) return {std::cos(heading_), std::sin(heading_)};
  return (-1.0 / n) * g;
}

void PotentialFieldGenerator::advance(double /*t*/, double dt) {
  if (!ready_ || arrived_ || stuck_ || !(dt > 0.0)) return;
  const double step = v_ * dt;  // path length of this step [m]
  if (norm(target_ - point_) <= options_.speed * dt) {
    point_ = target_;
    arrived_ = true;
  } else {
    const double mean_heading = heading_ + 0.5 * omega_ * dt;
    point_ = point_ + step * Vec2{std::cos(mean_heading), std::sin(mean_heading)};
    heading_ = wrap_angle(heading_ + omega_ * dt);
  }
  ++steps_;
  history_[static_cast<std::size_t>(steps_ % (window_steps_ + 1))] = point_;
  if (!arrived_ && steps_ >= window_steps_) {
    const Vec2 before = history_[static_cast<std::size_t>((steps_ - window_steps_) % (window_steps_ + 1))];
    if (norm(point_ - before) < options_.stuck_progress) stuck_ = true;
  }
  update_reference(dt);
}

void PotentialFieldGenerator::observe(double /*t*/, std::span<const MovingObstacle> moving) {
  if (!ready_) return;
  others_.clear();  // keeps its capacity
  for (const MovingObstacle& m : moving) {
    if (m.obstacle >= 0 && static_cast<std::size_t>(m.obstacle) < obstacles_.size()) {
      const auto i = static_cast<std::size_t>(m.obstacle);
      offset_[i] = m.position - start_point_[i];
      moved_[i] = 1;
    } else if (m.robot >= 0 && has_reserved_room(others_)) {  // reserved for max_moving in setup: always
      others_.push_back(Circle{m.position, m.radius});
    }
  }
  update_reference(dt_);  // the next step's turn and speed from the world as it is now
}

void PotentialFieldGenerator::clear() {
  obstacles_.clear();
  start_point_.clear();
  offset_.clear();
  moved_.clear();
  others_.clear();
  map_.reset();
  map_obstacle_ = -1;
  formation_radius_ = 0.0;
  target_ = {};
  point_ = {};
  heading_ = 0.0;
  history_.clear();
  steps_ = 0;
  window_steps_ = 1;
  arrived_ = false;
  stuck_ = false;
  ready_ = false;
  dt_ = 0.01;
  omega_ = 0.0;
  v_ = 0.0;
  current_ = Reference{};
}

void PotentialFieldGenerator::update_reference(double dt) {
  Reference r;
  if (!ready_) {
    current_ = r;
    return;
  }
  omega_ = 0.0;
  v_ = 0.0;
  if (arrived_ || stuck_) {
    r.mode = arrived_ ? ReferenceMode::arrived : ReferenceMode::stuck;
    r.pose = {point_.x, point_.y, heading_};
    current_ = r;
    return;
  }
  double gradient_norm = 0.0;
  int dominant = -1;
  const Vec2 along = descent_direction(point_, &gradient_norm, &dominant);
  if (gradient_norm < options_.min_gradient) {
    stuck_ = true;  // an exact equilibrium away from the target
    r.mode = ReferenceMode::stuck;
    r.pose = {point_.x, point_.y, heading_};
    current_ = r;
    return;
  }
  // The turn and speed of the next step (see the header).
  const double delta = wrap_angle(std::atan2(along.y, along.x) - heading_);
  omega_ = std::clamp(delta / dt, -options_.max_turn_rate, options_.max_turn_rate);
  v_ = options_.speed * std::max(0.0, std::cos(delta));
  r.omega = omega_;
  r.v = v_;
  r.pose = {point_.x, point_.y, heading_};
  r.mode = dominant < 0 ? ReferenceMode::to_target : ReferenceMode::trajectory;
  r.obstacle = dominant;
  current_ = r;
}

}  // namespace lcform::planners
