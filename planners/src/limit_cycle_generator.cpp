// The limit-cycle reference generator: options, setup checks, mode rules and
// the integration of the reference point (docs/equations.md section 5; rules in the header).
#include "lcform/planners/limit_cycle_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "lcform/core/fixed_buffer.hpp"
#include "lcform/core/moving_world.hpp"
#include "lcform/core/polygon.hpp"
#include "lcform/planners/cluster_cycles.hpp"

namespace lcform::planners {

const ParamTable<LimitCycleGenerator::Options>& LimitCycleGenerator::param_table() {
  static const ParamTable<Options> table = [] {
    ParamTable<Options> t;
    t.tunable("speed", &Options::speed, "m/s", "reference speed along the normalised field", Range::positive());
    t.tunable("r_v", &Options::r_v, "m",
           "limit-cycle radius for every obstacle; 0: automatic, formation_radius + r_o + delta",
           Range::non_negative());
    t.tunable("delta", &Options::delta, "m", "safety distance added to the automatic r_v",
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
              "boxes and polygons: at most this many covering discs per obstacle (per convex piece of a concave polygon)",
              Range::closed(1, 256));
    t.flag("cluster", &Options::cluster,
           "beyond the paper: obstacles whose avoidance circles overlap, and concave polygons, go round as one "
           "enclosing cycle with one direction");
    t.real("cluster_max_radius", &Options::cluster_max_radius, "m",
           "cluster: no enclosing cycle larger than this; 0: no bound", Range::non_negative());
    t.flag("moving_obstacles", &Options::moving_obstacles,
           "beyond the paper: each moving obstacle's (and other team's robot's) cycle in its own frame, where it is "
           "sensed, the reference moving with the field plus its sensed velocity (docs/equations.md section 15)");
    return t;
  }();
  return table;
}

LimitCycleGenerator::LimitCycleGenerator(Options options) : options_(options) {}

namespace {
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
}  // namespace

void LimitCycleGenerator::check_start(const Options& /*options*/, const StartCheckContext& context,
                                      std::vector<StrategyProblem>* problems) {
  if (context.world == nullptr || context.problem == nullptr || context.setup == nullptr) return;
  const std::vector<Obstacle>& obstacles = context.world->obstacles;
  const std::vector<double>& avoidance = context.setup->avoidance_radius;
  const double r_r = context.problem->formation_radius;
  for (std::size_t i = 0; i < avoidance.size() && i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    const Circle c = bounding_circle(o);
    const double depth = -surface_distance(o, c.center);  // the circle's radius for a disc; half the short side of a box
    const double r_v = avoidance[i];
    if (!(r_v > depth)) {
      problems->push_back({"",
                           "r_v = " + num(r_v) + " m is not larger than obstacle '" + o.name + "'s radius " + num(depth) +
                               " m: its cycle lies inside the obstacle (give r_v > " + num(depth) +
                               " m, or r_v: 0 for r_r + r_o + delta)"});
    } else if (r_v - c.radius < r_r) {
      problems->push_back({"",
                           "r_v = " + num(r_v) + " m leaves " + num(r_v - c.radius) + " m between the cycle and obstacle '" +
                               o.name + "' (radius " + num(c.radius) + " m), less than the formation's radius r_r = " +
                               num(r_r) + " m: followers may touch it",
                           true});
    }
  }
}

std::string_view LimitCycleGenerator::mode_name(ReferenceMode mode) const {
  return mode == ReferenceMode::avoiding ? std::string_view("limit_cycle") : to_string(mode);
}

GeneratorSpecs LimitCycleGenerator::specs() const {
  GeneratorSpecs s;
  s.uses_leader_pose = false;  // the reference never looks at the leader's measured pose
  s.reactive = true;
  s.needs_target = true;
  s.can_fail = true;  // setup refuses a target inside an r_v circle
  s.observes_moving = options_.moving_obstacles;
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
  group_centres_.clear();
  group_members_.clear();
  obstacle_cycle_radius_.assign(obstacles_.size(), 0.0);
  formation_radius_ = problem.formation_radius;
  // moving_obstacles: which obstacles move (their cycles follow them, so a
  // target inside one at t = 0 is not refused: the obstacle moves on).
  obstacle_slot_.assign(obstacles_.size(), -1);
  int moving_count = 0;
  if (options_.moving_obstacles)
    for (std::size_t i = 0; i < obstacles_.size(); ++i)
      if (obstacles_[i].motion) obstacle_slot_[i] = moving_count++;
  const CoveringRule rule{options_.cover_aspect, options_.cover_max_discs};
  std::vector<std::vector<CycleCircle>> per_obstacle(obstacles_.size());
  std::vector<Vec2> centres;
  std::vector<bool> concave(obstacles_.size(), false);
  std::ostringstream covers;
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    centres.push_back(bounding_circle(obstacles_[i]).center);
    const std::vector<Circle> discs = covering_discs(obstacles_[i], rule);
    if (discs.empty()) return fail("limit_cycle: obstacle '" + obstacles_[i].name + "' has no covering disc");
    if (const auto* p = std::get_if<Polygon>(&obstacles_[i].shape)) concave[i] = !is_convex(p->vertices);
    for (const Circle& c : discs) {
      const double r_v =
          options_.r_v > 0.0 ? options_.r_v : problem.formation_radius + c.radius + options_.delta;
      if (!(r_v > 0.0)) {
        return fail("limit_cycle: obstacle '" + obstacles_[i].name +
                    "' has r_v = 0 (zero radius, formation_radius and delta)");
      }
      // A target inside a cycle is never reached: the reference would orbit forever.
      if (obstacle_slot_[i] < 0 && norm(target_ - c.center) < r_v) {
        std::ostringstream why;
        why << "limit_cycle: the target lies inside the r_v = " << r_v << " m circle of obstacle '"
            << obstacles_[i].name << "'; the reference would orbit it forever";
        return fail(why.str());
      }
      per_obstacle[i].push_back({c.center, c.radius, r_v, static_cast<int>(i)});
      obstacle_cycle_radius_[i] = std::max(obstacle_cycle_radius_[i], r_v);
    }
    if (discs.size() > 1) {
      covers << (covers.tellp() > 0 ? "; " : "") << "'" << obstacles_[i].name << "' as " << discs.size()
             << " discs";
    }
  }
  // Groups: one per obstacle (the paper), or the clusters of the merge rule.
  std::vector<CycleGroup> groups;
  if (options_.cluster) {
    const ClusterRule cluster_rule{{problem.leader_start.x, problem.leader_start.y}, target_,
                                   options_.cluster_max_radius};
    groups = cluster_cycles(per_obstacle, concave, centres, cluster_rule);
    if (moving_count > 0) {
      // A cluster's cycle stands still: one that would take in a moving
      // obstacle is not formed, and its members keep their own cycles.
      std::vector<CycleGroup> kept;
      for (CycleGroup& g : groups) {
        bool moves = false;
        for (int i : g.obstacles) moves = moves || obstacle_slot_[static_cast<std::size_t>(i)] >= 0;
        if (!g.merged || !moves) {
          kept.push_back(std::move(g));
          continue;
        }
        for (int i : g.obstacles)
          kept.push_back({{i}, false, centres[static_cast<std::size_t>(i)], per_obstacle[static_cast<std::size_t>(i)]});
      }
      groups = std::move(kept);
    }
  } else {
    for (std::size_t i = 0; i < obstacles_.size(); ++i)
      groups.push_back({{static_cast<int>(i)}, false, centres[i], per_obstacle[i]});
  }
  std::ostringstream clusters;
  for (const CycleGroup& g : groups) {
    const int index = static_cast<int>(group_centres_.size());
    group_centres_.push_back(g.centre);
    group_members_.push_back(g.obstacles);
    for (const CycleCircle& c : g.cycles) {
      const int slot = g.merged ? -1 : obstacle_slot_[static_cast<std::size_t>(c.obstacle)];
      if (slot >= 0) moving_circles_.push_back(static_cast<int>(circles_.size()));
      circles_.push_back({c.center, c.radius, c.r_v, c.obstacle, index, slot, -1, c.center});
      result.avoidance_circles.push_back({c.center, c.radius, c.r_v, c.obstacle});
    }
    if (g.merged) {
      for (int i : g.obstacles) obstacle_cycle_radius_[static_cast<std::size_t>(i)] = g.cycles.front().r_v;
      clusters << (clusters.tellp() > 0 ? "; " : "") << g.obstacles.size() << " obstacle"
               << (g.obstacles.size() > 1 ? "s" : "") << " from '" << obstacles_[static_cast<std::size_t>(g.obstacles.front())].name
               << "' as one cycle of R = " << g.cycles.front().r_v << " m";
    }
  }
  result.avoidance_radius = obstacle_cycle_radius_;
  if (covers.tellp() > 0) result.message = "limit_cycle: covering " + covers.str();
  if (clusters.tellp() > 0)
    result.message += (result.message.empty() ? "limit_cycle: " : "; ") + std::string("clusters: ") + clusters.str();
  // moving_obstacles: room for every other team's robot (one disc and at most one group each).
  robot_capacity_ = 0;
  motions_.clear();
  if (options_.moving_obstacles) {
    const std::size_t moving = static_cast<std::size_t>(moving_count);
    robot_capacity_ = problem.max_moving > moving ? problem.max_moving - moving : 0;
    motions_.assign(moving, Motion{});
    motions_.reserve(moving + robot_capacity_);
    circles_.reserve(circles_.size() + robot_capacity_);
    moving_circles_.reserve(moving_circles_.size() + robot_capacity_);
    robot_circles_.reserve(robot_capacity_);
    team_groups_.reserve(robot_capacity_);
    group_centres_.reserve(group_centres_.size() + robot_capacity_);
    group_members_.reserve(group_members_.size() + robot_capacity_);
    expects_observe_ = problem.max_moving > 0;
  }
  released_.assign(circles_.size(), 0);  // one flag per covering disc
  released_.reserve(circles_.size() + robot_capacity_);
  released_list_.clear();
  released_list_.reserve(circles_.size() + robot_capacity_);
  build_grid();

  point_ = {problem.leader_start.x, problem.leader_start.y};
  heading_ = problem.leader_start.theta;
  ready_ = true;
  arrived_ = norm(target_ - point_) == 0.0;
  // With moving things to observe, the first update waits for observe(0), which sees where they are.
  if (!arrived_ && !expects_observe_) update_mode();
  update_reference();
  return result;
}

void LimitCycleGenerator::observe(double /*t*/, std::span<const MovingObstacle> moving) {
  if (!ready_ || !options_.moving_obstacles) return;
  for (Motion& m : motions_) m.present = false;
  std::size_t next_robot = 0;  // robots come in ascending index, a subset of those first seen
  for (const MovingObstacle& m : moving) {
    if (m.obstacle >= 0) {
      if (static_cast<std::size_t>(m.obstacle) >= obstacles_.size()) continue;
      const int slot = obstacle_slot_[static_cast<std::size_t>(m.obstacle)];
      if (slot < 0) continue;
      Motion& motion = motions_[static_cast<std::size_t>(slot)];
      motion.offset = m.position - obstacle_reference_point(obstacles_[static_cast<std::size_t>(m.obstacle)]);
      motion.velocity = m.velocity;
      motion.present = true;
    } else if (m.robot >= 0) {
      while (next_robot < robot_circles_.size() &&
             circles_[static_cast<std::size_t>(robot_circles_[next_robot])].robot < m.robot)
        ++next_robot;
      int circle = -1;
      if (next_robot < robot_circles_.size() &&
          circles_[static_cast<std::size_t>(robot_circles_[next_robot])].robot == m.robot) {
        circle = robot_circles_[next_robot++];
      } else if (next_robot == robot_circles_.size()) {
        circle = add_robot_circle(m);  // first seen (within the capacity reserved in setup)
        if (circle >= 0) ++next_robot;
      }
      if (circle < 0) continue;
      Motion& motion = motions_[static_cast<std::size_t>(circles_[static_cast<std::size_t>(circle)].slot)];
      motion.offset = m.position;
      motion.velocity = m.velocity;
      motion.present = true;
    }
  }
  // Every moving disc where it is sensed now; a robot's disc about its sensed centre.
  for (int i : moving_circles_) {
    AvoidanceCircle& c = circles_[static_cast<std::size_t>(i)];
    const Motion& motion = motions_[static_cast<std::size_t>(c.slot)];
    c.center = c.robot >= 0 ? motion.offset : c.declared_center + motion.offset;
  }
  if (active_ >= 0 && !motions_.empty()) {
    const AvoidanceCircle& c = circles_[static_cast<std::size_t>(active_)];
    if (c.slot >= 0 && !motions_[static_cast<std::size_t>(c.slot)].present) active_ = -1;  // it left
  }
  if (!arrived_) update_mode();
  update_reference();
}

int LimitCycleGenerator::add_robot_circle(const MovingObstacle& m) {
  if (robot_circles_.size() >= robot_capacity_) return -1;
  // The robots of one team share one group (one frozen direction), as the discs of one obstacle.
  int group = -1;
  for (const auto& [team, g] : team_groups_)
    if (team == m.team) group = g;
  if (group < 0) {
    group = static_cast<int>(group_centres_.size());
    push_reserved(group_centres_, m.position);  // not used: a robot's rule centre is its own
    has_reserved_room(group_members_);
    group_members_.emplace_back();         // no obstacle of the world
    has_reserved_room(team_groups_);
    team_groups_.emplace_back(m.team, group);
  }
  const double r_v = options_.r_v > 0.0 ? options_.r_v : formation_radius_ + m.radius + options_.delta;
  // One of each per robot disc, within the robot_capacity_ more that setup reserved (the guard above).
  const int slot = static_cast<int>(motions_.size());
  push_reserved(motions_, Motion{m.position, m.velocity, true});
  const int index = static_cast<int>(circles_.size());
  push_reserved(circles_, AvoidanceCircle{m.position, m.radius, r_v, -1, group, slot, m.robot, m.position});
  push_reserved(released_, char{0});
  push_reserved(moving_circles_, index);
  push_reserved(robot_circles_, index);
  return index;
}

Vec2 LimitCycleGenerator::velocity_of(int i) const {
  const int slot = circles_[static_cast<std::size_t>(i)].slot;
  return slot < 0 ? Vec2{} : motions_[static_cast<std::size_t>(slot)].velocity;
}

Vec2 LimitCycleGenerator::target_for(int i) const {
  const Vec2 w = velocity_of(i);
  if (w.x == 0.0 && w.y == 0.0) return target_;  // the paper's rules, bit for bit
  return target_in_obstacle_frame(point_, target_, w, options_.speed);
}

Vec2 LimitCycleGenerator::rule_centre(int i) const {
  const AvoidanceCircle& c = circles_[static_cast<std::size_t>(i)];
  if (c.robot >= 0) return c.center;
  const Vec2 centre = group_centres_[static_cast<std::size_t>(c.group)];
  if (c.slot < 0) return centre;
  return centre + motions_[static_cast<std::size_t>(c.slot)].offset;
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
    // moving_obstacles: the RK4 step is the one in the obstacle's frame; the
    // frame itself moves by w dt over the step (docs/equations.md 15.2).
    const Vec2 w = velocity_of(active_);
    if (w.x != 0.0 || w.y != 0.0) point_ = point_ + dt * w;
  }
  if (expects_observe_) return;  // observe() of the next step updates the mode with the world as sensed then
  if (!arrived_) update_mode();
  update_reference();
}

bool LimitCycleGenerator::hand_over(double /*t*/, const Pose& from) {
  if (!ready_) return false;
  point_ = Vec2{from.x, from.y};
  // The release rule compares misalignments of one point along its cycle: the
  // old leader's last one says nothing about the new point.
  have_last_misalignment_ = false;
  // The new leader may stand at the target already; else the field decides from its position on.
  arrived_ = norm(target_ - point_) <= 0.0;
  if (!arrived_) update_mode();
  update_reference();
  return true;
}

void LimitCycleGenerator::clear() {
  obstacles_.clear();
  group_centres_.clear();
  group_members_.clear();
  obstacle_cycle_radius_.clear();
  circles_.clear();
  released_.clear();
  released_list_.clear();
  grid_ = DiscGrid{};
  max_r_v_ = 0.0;
  max_disc_radius_ = 0.0;
  seen_.clear();
  search_ = 0;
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
  motions_.clear();
  obstacle_slot_.clear();
  moving_circles_.clear();
  robot_circles_.clear();
  team_groups_.clear();
  robot_capacity_ = 0;
  formation_radius_ = 0.0;
  expects_observe_ = false;
}

double LimitCycleGenerator::cycle_radius(int obstacle) const {
  if (obstacle < 0 || obstacle >= static_cast<int>(obstacle_cycle_radius_.size())) return 0.0;
  return obstacle_cycle_radius_[static_cast<std::size_t>(obstacle)];
}

bool LimitCycleGenerator::in_sensing_range(int i) const {
  // What a sensor sees: the obstacles' true surfaces (a cluster's nearest member), not the covering discs.
  if (options_.sensing_range <= 0.0) return true;
  const AvoidanceCircle& c = circles_[static_cast<std::size_t>(i)];
  if (c.robot >= 0) return norm(point_ - c.center) - c.radius <= options_.sensing_range;
  if (c.slot >= 0)  // a moving obstacle: its surface where it is sensed
    return surface_distance(obstacles_[static_cast<std::size_t>(c.obstacle)],
                            point_ - motions_[static_cast<std::size_t>(c.slot)].offset) <= options_.sensing_range;
  for (int owner : group_members_[static_cast<std::size_t>(circles_[static_cast<std::size_t>(i)].group)])
    if (surface_distance(obstacles_[static_cast<std::size_t>(owner)], point_) <= options_.sensing_range) return true;
  return false;
}

bool LimitCycleGenerator::disturbs(int i) const {
  const AvoidanceCircle& c = circles_[static_cast<std::size_t>(i)];
  if (c.slot >= 0 && !motions_[static_cast<std::size_t>(c.slot)].present) return false;
  return !released_[static_cast<std::size_t>(i)] && in_sensing_range(i) &&
         segment_enters_circle(point_, target_for(i), c.center, c.r_v);
}

double LimitCycleGenerator::surface_distance_to(int i) const {
  // Surface of the covering disc (for a circle obstacle its true surface).
  const AvoidanceCircle& c = circles_[static_cast<std::size_t>(i)];
  return norm(point_ - c.center) - c.radius;
}

void LimitCycleGenerator::build_grid() {
  grid_ = DiscGrid{};
  max_r_v_ = 0.0;
  max_disc_radius_ = 0.0;
  // Only the discs that stand still go into the grid (with moving_obstacles
  // the moving ones are scanned plainly; without it every disc stands still).
  std::size_t still = 0;
  Vec2 lo, hi;
  for (const AvoidanceCircle& c : circles_) {
    if (c.slot >= 0) continue;
    if (still++ == 0) lo = hi = c.center;
    max_r_v_ = std::max(max_r_v_, c.r_v);
    max_disc_radius_ = std::max(max_disc_radius_, c.radius);
    lo = {std::min(lo.x, c.center.x), std::min(lo.y, c.center.y)};
    hi = {std::max(hi.x, c.center.x), std::max(hi.y, c.center.y)};
  }
  if (still == 0 || still < options_.grid_min_discs) return;
  // Cells about one disc each on average, and never smaller than a cycle:
  // a sample point then looks at no more than 4 x 4 cells.
  const double n = static_cast<double>(still);
  const double area = std::max((hi.x - lo.x) * (hi.y - lo.y), 1e-12);
  DiscGrid& g = grid_;
  g.cell = std::max({max_r_v_, std::sqrt(area / n), 1e-6});
  g.origin = lo;
  g.nx = static_cast<int>((hi.x - lo.x) / g.cell) + 1;
  g.ny = static_cast<int>((hi.y - lo.y) / g.cell) + 1;
  auto cell_of = [&g](Vec2 p) {
    const int ix = std::clamp(static_cast<int>((p.x - g.origin.x) / g.cell), 0, g.nx - 1);
    const int iy = std::clamp(static_cast<int>((p.y - g.origin.y) / g.cell), 0, g.ny - 1);
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(ix);
  };
  // Counting sort of the discs into their cells (compressed rows).
  g.first.assign(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny) + 1, 0);
  for (const AvoidanceCircle& c : circles_)
    if (c.slot < 0) ++g.first[cell_of(c.center) + 1];
  for (std::size_t k = 1; k < g.first.size(); ++k) g.first[k] += g.first[k - 1];
  g.items.assign(still, -1);
  std::vector<int> fill(g.first.begin(), g.first.end() - 1);
  for (int i = 0; i < static_cast<int>(circles_.size()); ++i) {
    const AvoidanceCircle& c = circles_[static_cast<std::size_t>(i)];
    if (c.slot < 0) g.items[static_cast<std::size_t>(fill[cell_of(c.center)]++)] = i;
  }
  seen_.assign(circles_.size(), 0);
  search_ = 0;
}

int LimitCycleGenerator::nearest_disturbing_in_grid() const {
  const DiscGrid& g = grid_;
  if (++search_ == 0) {  // the stamps wrapped round: forget them all
    std::fill(seen_.begin(), seen_.end(), 0u);
    search_ = 1;
  }
  const Vec2 to_target = target_ - point_;
  const double length = norm(to_target);
  const Vec2 u = length > 0.0 ? (1.0 / length) * to_target : Vec2{1.0, 0.0};
  // A disturbing disc's centre lies within r_v of the segment; with its
  // projection t along the segment it is within r_v + cell / 2 of the sample
  // nearest to t, so the box of half-side `reach` about that sample holds it.
  const double reach = max_r_v_ + 0.5 * g.cell + 1e-9 * (1.0 + max_r_v_);
  const auto samples = static_cast<std::int64_t>(std::ceil(length / g.cell));
  int best = -1;
  double best_distance = 0.0;
  for (std::int64_t k = 0; k <= samples; ++k) {
    const double along = std::min(static_cast<double>(k) * g.cell, length);
    // Discs not seen yet project at t >= (k - 1/2) cell: |P - Q| >= t, so their
    // surface distance is at least that minus the largest radius.
    if (best >= 0 && (static_cast<double>(k) - 0.5) * g.cell - max_disc_radius_ > best_distance + 1e-9) break;
    const Vec2 s = point_ + along * u;
    const int x0 = std::max(0, static_cast<int>(std::floor((s.x - reach - g.origin.x) / g.cell)));
    const int x1 = std::min(g.nx - 1, static_cast<int>(std::floor((s.x + reach - g.origin.x) / g.cell)));
    const int y0 = std::max(0, static_cast<int>(std::floor((s.y - reach - g.origin.y) / g.cell)));
    const int y1 = std::min(g.ny - 1, static_cast<int>(std::floor((s.y + reach - g.origin.y) / g.cell)));
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        const std::size_t c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(ix);
        for (int k2 = g.first[c]; k2 < g.first[c + 1]; ++k2) {
          const int i = g.items[static_cast<std::size_t>(k2)];
          LCFORM_ASSERT_FITS(i, seen_);  // a disc of the grid: sized with it (build_grid)
          std::uint32_t& stamp = seen_[static_cast<std::size_t>(i)];
          if (stamp == search_) continue;
          stamp = search_;
          if (!disturbs(i)) continue;
          const double d = surface_distance_to(i);
          if (best < 0 || d < best_distance || (d == best_distance && i < best)) {  // ties: the lower index
            best = i;
            best_distance = d;
          }
        }
      }
    }
  }
  return best;
}

int LimitCycleGenerator::nearest_disturbing() const {
  int best = -1;
  double best_distance = 0.0;
  auto consider = [&](int i) {
    if (!disturbs(i)) return;
    const double d = surface_distance_to(i);
    if (best < 0 || d < best_distance || (d == best_distance && i < best)) {  // equal distances: the lower index
      best = i;
      best_distance = d;
    }
  };
  if (grid_.cell > 0.0) {
    // The grid holds the discs that stand still; the moving ones are scanned.
    best = nearest_disturbing_in_grid();
    if (best >= 0) best_distance = surface_distance_to(best);
    for (int i : moving_circles_) consider(i);
    return best;
  }
  for (int i = 0; i < static_cast<int>(circles_.size()); ++i) consider(i);
  return best;
}

bool LimitCycleGenerator::release_due(int i) {
  const AvoidanceCircle& c = circles_[static_cast<std::size_t>(i)];
  const Vec2 along = unit_field_direction(point_, c.center, direction_, c.r_v, radial_hint(i));
  const Vec2 target = target_for(i);  // in the obstacle's frame (the target itself for a disc that stands still)
  const double m = misalignment_to_target(point_, target, along);
  const bool crossed = have_last_misalignment_ && std::abs(last_misalignment_) < 0.5 * kPi &&
                       std::abs(m) < 0.5 * kPi && ((last_misalignment_ < 0.0) != (m < 0.0));
  last_misalignment_ = m;
  have_last_misalignment_ = true;
  if (!on_target_side(point_, target, c.center)) return false;
  if (std::abs(m) < options_.release_angle || crossed) return true;
  // Inside the r_v circle (a start there): release as soon as the straight
  // path to the target moves away from Q from here on, (G - P).(P - Q) >= 0;
  // it then leaves the circle without coming closer than P already is.
  const Vec2 from_center = point_ - c.center;
  return dot(from_center, from_center) < c.r_v * c.r_v && dot(target - point_, from_center) >= 0.0;
}

Vec2 LimitCycleGenerator::radial_hint(int i) const {
  // Used only at the obstacle centre, where the field vanishes: leave along the
  // tangent of the chosen rotation at the radial direction Q -> target.
  return target_ - circles_[static_cast<std::size_t>(i)].center;
}

void LimitCycleGenerator::activate(int i) {
  const int group = circles_[static_cast<std::size_t>(i)].group;
  // Along the discs of one obstacle (one group) the direction stays frozen; a
  // new one gets the rule about its own centre.
  const bool same_group = active_ >= 0 && circles_[static_cast<std::size_t>(active_)].group == group;
  active_ = i;
  if (!same_group) direction_ = rotation_direction(point_, target_for(i), rule_centre(i));
  have_last_misalignment_ = false;
}

void LimitCycleGenerator::update_mode() {
  // Forget a release once P is back on the far side of that obstacle.
  for (std::size_t k = 0; k < released_list_.size();) {
    const auto i = static_cast<std::size_t>(released_list_[k]);
    if (on_target_side(point_, target_for(static_cast<int>(i)), circles_[i].center)) {
      ++k;
      continue;
    }
    released_[i] = 0;
    released_list_[k] = released_list_.back();
    released_list_.pop_back();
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
    push_reserved(released_list_, active_);  // each disc at most once: within the capacity reserved in setup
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
    r.mode = ReferenceMode::avoiding;
    r.obstacle = c.obstacle;
    const double kappa = limit_cycle_curvature(point_.x - c.center.x, point_.y - c.center.y, direction_, c.r_v);
    const Vec2 w = velocity_of(active_);
    if (w.x == 0.0 && w.y == 0.0) {
      heading_ = std::atan2(along.y, along.x);
      r.v = options_.speed;
      // omega_r = v_r kappa, analytic (seed eq. 17 without a finite difference).
      r.omega = options_.speed * kappa;
    } else {
      // The cycle in the moving obstacle's frame: p' = speed f_hat + w (docs/equations.md 15.2).
      const FieldVec<double> f{along.x, along.y}, wf{w.x, w.y};
      const FieldVec<double> p = moving_cycle_velocity(f, options_.speed, wf);
      const double speed = std::hypot(p.x, p.y);
      if (speed > 0.0) heading_ = std::atan2(p.y, p.x);  // standing still: the last heading
      r.v = speed;
      r.omega = moving_cycle_turn_rate(f, options_.speed, kappa, wf);
    }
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
