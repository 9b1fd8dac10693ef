// The limit-cycle reference generator: options, setup checks, mode rules and
// the integration of the reference point (equations.md section 5; rules in the header).
#include "lcform/planners/limit_cycle_generator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace lcform::planners {

const ParamTable<LimitCycleGenerator::Options>& LimitCycleGenerator::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.real("speed", &Options::speed, "m/s", "reference speed along the normalised field", Range::positive());
    t.real("r_v", &Options::r_v, "m",
           "limit-cycle radius for every obstacle; 0: automatic, formation_radius + r_o + delta",
           Range::non_negative());
    t.real("delta", &Options::delta, "m", "safety distance added to the automatic r_v",
           Range::non_negative());
    t.real("sensing_range", &Options::sensing_range, "m",
           "obstacles whose surface is farther than this from the reference are ignored; 0: unlimited",
           Range::non_negative());
    t.degrees("release_angle_deg", &Options::release_angle,
              "leave the cycle once the field direction is this close to the target direction",
              Range{0.0, 90.0, true, false});
    t.real("cover_aspect", &Options::cover_aspect, "",
           "boxes and polygons: covering-disc slice length over width (1: near-square slices)",
           Range::positive());
    t.integer("cover_max_discs", &Options::cover_max_discs,
              "boxes and polygons: at most this many covering discs per obstacle", Range::closed(1, 256));
    return t;
  }();
  return table;
}

LimitCycleGenerator::LimitCycleGenerator(Options options) : options_(options) {}

GeneratorSpecs LimitCycleGenerator::specs() const {
  GeneratorSpecs s;
  s.reactive = true;
  s.needs_target = true;
  s.can_fail = true;  // setup refuses a target inside an r_v circle
  return s;
}

SetupResult LimitCycleGenerator::setup(const PlanningProblem& problem) {
  clear();
  SetupResult result;
  auto fail = [&result](std::string why) {
    result.ok = false;
    result.message = std::move(why);
    return result;
  };
  if (problem.world == nullptr) return fail("limit_cycle: no world given");
  if (!problem.world->target) return fail("limit_cycle: the world has no target");
  if (!(options_.speed > 0.0) || !std::isfinite(options_.speed))
    return fail("limit_cycle: speed must be > 0");

  const World& world = *problem.world;
  target_ = *world.target;
  obstacles_ = world.obstacles;
  circles_.clear();
  obstacle_centres_.clear();
  const CoveringRule rule{options_.cover_aspect, options_.cover_max_discs};
  std::ostringstream covers;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    obstacle_centres_.push_back(bounding_circle(obstacles_[i]).center);
    const std::vector<Circle> discs = covering_discs(obstacles_[i], rule);
    if (discs.empty()) return fail("limit_cycle: obstacle '" + obstacles_[i].name + "' has no covering disc");
    double largest = 0.0;
    for (const Circle& c : discs) {
      const double r_v =
          options_.r_v > 0.0 ? options_.r_v : problem.formation_radius + c.radius + options_.delta;
      if (!(r_v > 0.0)) {
        return fail("limit_cycle: obstacle '" + obstacles_[i].name +
                    "' has r_v = 0 (zero radius, formation_radius and delta)");
      }
      // A target inside a cycle is never reached: the reference would orbit forever.
      if (norm(target_ - c.center) < r_v) {
        std::ostringstream why;
        why << "limit_cycle: the target lies inside the r_v = " << r_v << " m circle of obstacle '"
            << obstacles_[i].name << "'; the reference would orbit it forever";
        return fail(why.str());
      }
      circles_.push_back({c.center, c.radius, r_v, static_cast<int>(i)});
      largest = std::max(largest, r_v);
    }
    result.avoidance_radius.push_back(largest);
    if (discs.size() > 1) {
      covers << (covers.tellp() > 0 ? "; " : "") << "'" << obstacles_[i].name << "' as " << discs.size()
             << " discs";
    }
  }
  if (covers.tellp() > 0) result.message = "limit_cycle: covering " + covers.str();
  released_.assign(circles_.size(), 0);  // one flag per covering disc

  point_ = {problem.leader_start.x, problem.leader_start.y};
  heading_ = problem.leader_start.theta;
  ready_ = true;
  arrived_ = norm(target_ - point_) == 0.0;
  if (!arrived_) update_mode();
  update_reference();
  return result;
}

Reference LimitCycleGenerator::reference(double /*t*/, const Pose& /*leader*/) {
  return current_;
}

void LimitCycleGenerator::advance(double /*t*/, double dt) {
  if (!ready_ || arrived_ || !(dt > 0.0)) return;
  const double step = options_.speed * dt;  // path length of this step [m]
  const Vec2 to_target = target_ - point_;
  const double distance = norm(to_target);
  if (active_ < 0 || distance <= step) {
    // Exact straight step; the last one is clamped to end at the target.
    if (distance <= step) {
      point_ = target_;
      arrived_ = true;
    } else {
      point_ = point_ + (step / distance) * to_target;
    }
  } else {
    const AvoidanceCircle& c = circles_[static_cast<std::size_t>(active_)];
    point_ = rk4_unit_field_step(point_, c.center, direction_, c.r_v, step, radial_hint(active_));
  }
  if (!arrived_) update_mode();
  update_reference();
}

void LimitCycleGenerator::clear() {
  obstacles_.clear();
  obstacle_centres_.clear();
  circles_.clear();
  released_.clear();
  target_ = {};
  point_ = {};
  heading_ = 0.0;
  active_ = -1;
  direction_ = kClockwise;
  last_misalignment_ = 0.0;
  have_last_misalignment_ = false;
  arrived_ = false;
  ready_ = false;
  current_ = Reference{};
}

double LimitCycleGenerator::cycle_radius(int obstacle) const {
  double largest = 0.0;
  for (const AvoidanceCircle& c : circles_)
    if (c.obstacle == obstacle) largest = std::max(largest, c.r_v);
  return largest;
}

bool LimitCycleGenerator::in_sensing_range(int i) const {
  // What a sensor sees: the obstacle's true surface, not its covering disc.
  if (options_.sensing_range <= 0.0) return true;
  const int owner = circles_[static_cast<std::size_t>(i)].obstacle;
  return surface_distance(obstacles_[static_cast<std::size_t>(owner)], point_) <= options_.sensing_range;
}

bool LimitCycleGenerator::disturbs(int i) const {
  const AvoidanceCircle& c = circles_[static_cast<std::size_t>(i)];
  return !released_[static_cast<std::size_t>(i)] && in_sensing_range(i) &&
         segment_enters_circle(point_, target_, c.center, c.r_v);
}

double LimitCycleGenerator::surface_distance_to(int i) const {
  // Surface of the covering disc (for a circle obstacle its true surface).
  const AvoidanceCircle& c = circles_[static_cast<std::size_t>(i)];
  return norm(point_ - c.center) - c.radius;
}

int LimitCycleGenerator::nearest_disturbing() const {
  int best = -1;
  double best_distance = 0.0;
  for (int i = 0; i < static_cast<int>(circles_.size()); ++i) {
    if (!disturbs(i)) continue;
    const double d = surface_distance_to(i);
    if (best < 0 || d < best_distance) {  // equal distances: the lower index wins
      best = i;
      best_distance = d;
    }
  }
  return best;
}

bool LimitCycleGenerator::release_due(int i) {
  const AvoidanceCircle& c = circles_[static_cast<std::size_t>(i)];
  const Vec2 along = unit_field_direction(point_, c.center, direction_, c.r_v, radial_hint(i));
  const double m = misalignment_to_target(point_, target_, along);
  const bool crossed = have_last_misalignment_ && std::abs(last_misalignment_) < 0.5 * kPi &&
                       std::abs(m) < 0.5 * kPi && ((last_misalignment_ < 0.0) != (m < 0.0));
  last_misalignment_ = m;
  have_last_misalignment_ = true;
  if (!on_target_side(point_, target_, c.center)) return false;
  if (std::abs(m) < options_.release_angle || crossed) return true;
  // Inside the r_v circle (a start there): release as soon as the straight
  // path to the target moves away from Q from here on, (G - P).(P - Q) >= 0;
  // it then leaves the circle without coming closer than P already is.
  const Vec2 from_center = point_ - c.center;
  return dot(from_center, from_center) < c.r_v * c.r_v && dot(target_ - point_, from_center) >= 0.0;
}

Vec2 LimitCycleGenerator::radial_hint(int i) const {
  // Used only at the obstacle centre, where the field vanishes: leave along the
  // tangent of the chosen rotation at the radial direction Q -> target.
  return target_ - circles_[static_cast<std::size_t>(i)].center;
}

void LimitCycleGenerator::activate(int i) {
  const int owner = circles_[static_cast<std::size_t>(i)].obstacle;
  // Along the discs of one obstacle the direction stays frozen; a new obstacle
  // gets the rule about its own centre.
  const bool same_obstacle = active_ >= 0 && circles_[static_cast<std::size_t>(active_)].obstacle == owner;
  active_ = i;
  if (!same_obstacle)
    direction_ = rotation_direction(point_, target_, obstacle_centres_[static_cast<std::size_t>(owner)]);
  have_last_misalignment_ = false;
}

void LimitCycleGenerator::update_mode() {
  // Forget a release once P is back on the far side of that obstacle.
  for (std::size_t i = 0; i < circles_.size(); ++i) {
    if (released_[i] && !on_target_side(point_, target_, circles_[i].center)) released_[i] = 0;
  }
  // Activation and switching first, then the release test, so that an
  // obstacle activated here (e.g. at a start inside its circle, already on the
  // target's side) can be released in the same step. A disturbing obstacle
  // left after a release is picked up at the next step.
  const int nearest = nearest_disturbing();
  if (nearest >= 0) {
    if (active_ < 0) {
      activate(nearest);
    } else if (nearest != active_ && surface_distance_to(nearest) < surface_distance_to(active_)) {
      activate(nearest);
    }
  }
  if (active_ >= 0 && release_due(active_)) {
    released_[static_cast<std::size_t>(active_)] = 1;
    active_ = -1;
  }
}

void LimitCycleGenerator::update_reference() {
  Reference r;
  r.obstacle = -1;
  if (!ready_) {
    current_ = r;
    return;
  }
  if (arrived_) {
    r.mode = ReferenceMode::arrived;
    r.v = 0.0;
    r.omega = 0.0;
  } else if (active_ >= 0) {
    const AvoidanceCircle& c = circles_[static_cast<std::size_t>(active_)];
    const Vec2 along = unit_field_direction(point_, c.center, direction_, c.r_v, radial_hint(active_));
    heading_ = std::atan2(along.y, along.x);
    r.mode = ReferenceMode::limit_cycle;
    r.obstacle = c.obstacle;
    r.v = options_.speed;
    // omega_r = v_r kappa, analytic (seed eq. 17 without a finite difference).
    r.omega = options_.speed *
              limit_cycle_curvature(point_.x - c.center.x, point_.y - c.center.y, direction_, c.r_v);
  } else {
    const Vec2 to_target = target_ - point_;
    heading_ = std::atan2(to_target.y, to_target.x);
    r.mode = ReferenceMode::to_target;
    r.v = options_.speed;
    r.omega = 0.0;
  }
  r.pose = {point_.x, point_.y, heading_};
  current_ = r;
}

}  // namespace lcform::planners
