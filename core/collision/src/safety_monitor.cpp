// Per-frame clearances and the continuous check (see safety_monitor.hpp).
#include "lcform/collision/safety_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "lcform/core/fixed_buffer.hpp"
#include "lcform/core/moving_world.hpp"

namespace lcform::collision {

namespace {

/// The buckets the grid of n robots' cells is hashed into: the smallest
/// power of two of at least 2n (2n..4n), so a long thin or diagonal
/// formation costs no more than a compact one. The grid's storage is
/// reserved for this many in the constructor and filled to it each frame.
std::size_t grid_buckets(std::size_t n) {
  std::size_t buckets = 1;
  while (buckets < 2 * n) buckets *= 2;
  return buckets;
}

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
  for (double r : radius_) max_radius_ = std::max(max_radius_, r);
  for (std::size_t o = 0; o < scenario.world.obstacles.size(); ++o) {
    const Obstacle& obstacle = scenario.world.obstacles[o];
    if (!obstacle.motion) continue;
    moving_.push_back(static_cast<int>(o));
    moving_obstacle_.push_back(obstacle);
    moving_circle_.push_back(bounding_circle(obstacle));
  }
  moving_offset_.assign(moving_.size(), Vec2{});
  previous_moving_offset_.assign(moving_.size(), Vec2{});
  if (n >= kGridMinRobots) {
    cell_first_.reserve(grid_buckets(n) + 1);
    cell_fill_.reserve(grid_buckets(n));
    cell_items_.reserve(n);
  }
}

void SafetyMonitor::build_robot_grid(const StepFrame& frame, bool has_previous) {
  const std::size_t n = frame.robots.size();
  Vec2 lo{frame.robots[0].pose.x, frame.robots[0].pose.y}, hi = lo;
  max_motion_ = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p{frame.robots[i].pose.x, frame.robots[i].pose.y};
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    if (has_previous) max_motion_ = std::max(max_motion_, norm(p - previous_centre_[i]));
  }
  // Cells twice as wide as the robots' mean spacing at the previous frame (at
  // the first, the bounding box's area per robot), never below a footprint.
  // Cells are hashed into grid_buckets(n) buckets.
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  // A frame spread over more than 1e15 m (or not finite) is no geometry a
  // grid can hold: measure_robot scans it plainly (the simulator ends such
  // a run as diverged before the monitor sees it; divergence.hpp).
  grid_usable_ = std::isfinite(extent) && extent < 1e15;
  if (!grid_usable_) return;
  const double area = std::max((hi.x - lo.x) * (hi.y - lo.y), 1e-12);
  const double spacing = mean_spacing_ > 0.0 ? mean_spacing_ : std::sqrt(area / static_cast<double>(n));
  grid_cell_ = std::max({2.0 * spacing, 2.0 * max_radius_, extent * 1e-7, 1e-6});
  grid_origin_ = lo;
  const std::size_t buckets = grid_buckets(n);
  bucket_mask_ = buckets - 1;
  // Within the capacity reserved in the constructor (same n): no allocation.
  assert(buckets + 1 <= cell_first_.capacity() && buckets <= cell_fill_.capacity() && n <= cell_items_.capacity());
  // The spacing guessed at the first frame (the box's area per robot) is far
  // too coarse for a formation along a line: thousands of robots a cell, and
  // a search of O(N^1.5). Cells holding more than a few dozen robots are
  // split (a quarter of the side, at most six times, never below a
  // footprint); any cell size gives the same results, only the cost differs.
  const double finest = std::max({2.0 * max_radius_, extent * 1e-7, 1e-6});
  for (int split = 0;; ++split) {
    grid_nx_ = static_cast<int>(std::min((hi.x - lo.x) / grid_cell_, 1e9)) + 1;
    grid_ny_ = static_cast<int>(std::min((hi.y - lo.y) / grid_cell_, 1e9)) + 1;
    cell_first_.assign(buckets + 1, 0);
    for (const RobotFrame& rf : frame.robots) ++cell_first_[bucket_of(rf.pose) + 1];
    const int crowded = *std::max_element(cell_first_.begin(), cell_first_.end());
    if (crowded <= 32 || split == 6 || grid_cell_ <= finest) break;
    grid_cell_ = std::max(0.25 * grid_cell_, finest);
  }
  for (std::size_t c = 1; c <= buckets; ++c) cell_first_[c] += cell_first_[c - 1];
  cell_fill_.assign(cell_first_.begin(), cell_first_.end() - 1);
  cell_items_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto slot = static_cast<std::size_t>(cell_fill_[bucket_of(frame.robots[i].pose)]++);
    LCFORM_ASSERT_FITS(slot, cell_items_);
    cell_items_[slot] = static_cast<int>(i);
  }
}

std::size_t SafetyMonitor::bucket(int ix, int iy) const {
  const std::uint64_t h = static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) * 0x9E3779B97F4A7C15ull ^
                          static_cast<std::uint64_t>(static_cast<std::uint32_t>(iy)) * 0xC2B2AE3D27D4EB4Full;
  return static_cast<std::size_t>(h ^ (h >> 31)) & bucket_mask_;
}

std::size_t SafetyMonitor::bucket_of(const Pose& p) const {
  return bucket(std::clamp(static_cast<int>((p.x - grid_origin_.x) / grid_cell_), 0, grid_nx_ - 1),
                std::clamp(static_cast<int>((p.y - grid_origin_.y) / grid_cell_), 0, grid_ny_ - 1));
}

void SafetyMonitor::consider(const StepFrame& frame, std::size_t i, std::size_t j, bool has_previous,
                             RobotMeasure& m) const {
  const Vec2 p{frame.robots[i].pose.x, frame.robots[i].pose.y};
  const Pose& q = frame.robots[j].pose;
  const double reach = radius_[i] + radius_[j];
  const double c = std::hypot(p.x - q.x, p.y - q.y) - reach;
  if (c < m.clearance || (c == m.clearance && m.nearest >= 0 && static_cast<int>(j) < m.nearest)) {
    m.clearance = c;
    m.nearest = static_cast<int>(j);
  }
  if (has_previous && c > 0.0 && !m.swept) {
    const Vec2 before = previous_centre_[i] - previous_centre_[j];
    const Vec2 after = p - Vec2{q.x, q.y};
    // The closest approach is at least |after| - |after - before| = c + reach - |after - before|:
    // only a pair that moved by more than its clearance (relative to each other) can have touched.
    const Vec2 moved = after - before;
    if (dot(moved, moved) * (1.0 + 1e-9) >= c * c) m.swept = closest_approach(before, after) <= reach;
  }
}

SafetyMonitor::RobotMeasure SafetyMonitor::measure_robot(const StepFrame& frame, std::size_t i,
                                                         bool has_previous) const {
  RobotMeasure m{std::numeric_limits<double>::infinity(), -1, false};
  const std::size_t n = frame.robots.size();
  auto scan_all = [&] {
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) consider(frame, i, j, has_previous, m);
    return m;
  };
  if (n < kGridMinRobots || !grid_usable_) return scan_all();
  // Rings of cells about robot i's cell, nearest first. A robot not in rings
  // 0 .. r-1 is at least (r - 1) cells from p: its clearance is at least that minus r_i + r_max,
  // and a straight-line contact needs |p_i - p_j| <= r_i + r_j + the two
  // displacements. Stop once neither can happen farther out.
  const Vec2 p{frame.robots[i].pose.x, frame.robots[i].pose.y};
  const int cx = std::clamp(static_cast<int>((p.x - grid_origin_.x) / grid_cell_), 0, grid_nx_ - 1);
  const int cy = std::clamp(static_cast<int>((p.y - grid_origin_.y) / grid_cell_), 0, grid_ny_ - 1);
  const double own_motion = has_previous ? norm(p - previous_centre_[i]) : 0.0;
  const double swept_reach = radius_[i] + max_radius_ + own_motion + max_motion_;
  const int rings = std::max({cx, cy, grid_nx_ - 1 - cx, grid_ny_ - 1 - cy});
  // The search is bounded whatever the state: a spread-out frame (robots far
  // apart against the cell size) could need (extent / cell)^2 cells; past a
  // budget of cells a plain scan of the n robots is cheaper, and gives the
  // same result (consider() keeps the nearest, ties to the lower index).
  const std::size_t cell_budget = std::min<std::size_t>(8 * n + 64, 2048);
  std::size_t cells_visited = 0;
  for (int r = 0; r <= rings; ++r) {
    cells_visited += r == 0 ? 1 : 8 * static_cast<std::size_t>(r);
    if (cells_visited > cell_budget) return scan_all();
    const double outside = static_cast<double>(r - 1) * grid_cell_;  // every robot not yet seen is this far or farther
    const bool nearest_settled = m.nearest >= 0 && outside - radius_[i] - max_radius_ > m.clearance + 1e-9;
    const bool swept_settled = !has_previous || m.swept || outside > swept_reach + 1e-9;
    if (nearest_settled && swept_settled) break;
    for (int iy = cy - r; iy <= cy + r; ++iy) {
      if (iy < 0 || iy >= grid_ny_) continue;
      const bool edge_row = iy == cy - r || iy == cy + r;
      for (int ix = cx - r; ix <= cx + r; ix += (edge_row || r == 0) ? 1 : 2 * r) {
        if (ix < 0 || ix >= grid_nx_) continue;
        // A bucket may also hold robots of other cells: extra candidates, harmless.
        const std::size_t c = bucket(ix, iy);
        for (int k = cell_first_[c]; k < cell_first_[c + 1]; ++k) {
          const auto j = static_cast<std::size_t>(cell_items_[static_cast<std::size_t>(k)]);
          if (j != i) consider(frame, i, j, has_previous, m);
        }
      }
    }
  }
  return m;
}

void SafetyMonitor::measure_moving(std::size_t i, Vec2 p, double path, bool has_previous, SafetySample& s,
                                   bool& swept) const {
  const Vec2 p0 = previous_centre_[i];
  for (std::size_t m = 0; m < moving_.size(); ++m) {
    const auto o = static_cast<std::size_t>(moving_[m]);
    // In the obstacle's frame: the robot relative to the obstacle's displacement.
    const Vec2 q = p - moving_offset_[m];
    const double cover = norm(q - moving_circle_[m].center) - moving_circle_[m].radius - radius_[i];  // <= the clearance
    const double relative_path =
        has_previous ? path + motion_path_length(*moving_obstacle_[m].motion, previous_time_, current_time_) : 0.0;
    const bool may_be_nearest = s.obstacle < 0 || cover < s.obstacle_clearance;
    const bool may_touch_on_the_way = has_previous && !swept && !(cover > relative_path);
    if (!may_be_nearest && !may_touch_on_the_way) continue;
    const double clearance = world_.obstacle_distance(o, q, radius_[i]);
    if (s.obstacle < 0 || clearance < s.obstacle_clearance) {
      s.obstacle_clearance = clearance;
      s.obstacle = moving_[m];
    }
    if (!may_touch_on_the_way || clearance <= 0.0 || clearance > relative_path) continue;
    const Vec2 q0 = p0 - previous_moving_offset_[m];
    const double chord = norm(q - q0);
    const double bulge = 0.5 * std::sqrt(std::max(0.0, relative_path * relative_path - chord * chord));
    swept = world_.obstacle_swept_collides(o, q0, q, radius_[i] + bulge);
  }
}

bool SafetyMonitor::measure(StepFrame& frame) {
  const std::size_t n = frame.robots.size();
  const bool has_previous = previous_step_ >= 0 && frame.step > previous_step_;
  bool any = false;
  current_time_ = frame.t;
  for (std::size_t m = 0; m < moving_.size(); ++m) moving_offset_[m] = obstacle_displacement(moving_obstacle_[m], frame.t);
  if (n >= kGridMinRobots) build_robot_grid(frame, has_previous);
  for (std::size_t i = 0; i < n; ++i) {
    RobotFrame& rf = frame.robots[i];
    SafetySample& s = rf.safety;
    const Vec2 p{rf.pose.x, rf.pose.y};
    s = SafetySample{};

    // Obstacles: FCL, the static ones through the tree, the moving ones each in its own frame.
    bool swept = false;
    const double path =
        has_previous ? std::abs(previous_speed_[i]) * dt_ * static_cast<double>(frame.step - previous_step_) : 0.0;
    if (world_.num_obstacles() > moving_.size()) {
      const DistanceResult nearest = world_.disc_distance(p, radius_[i]);
      s.obstacle_clearance = nearest.distance;
      s.obstacle = nearest.obstacle;
      // Every point of the step's path lies within `path` of p (triangle
      // inequality), so a clearance above it rules out a contact on the way:
      // the swept query is needed only closer than that.
      if (has_previous && !(s.obstacle_clearance <= 0.0) && !(s.obstacle_clearance > path)) {
        const Vec2 p0 = previous_centre_[i];
        const double chord = norm(p - p0);
        const double bulge = 0.5 * std::sqrt(std::max(0.0, path * path - chord * chord));
        swept = world_.swept_disc_collides(p0, p, radius_[i] + bulge);
      }
    }
    if (!moving_.empty()) measure_moving(i, p, path, has_previous, s, swept);

    // Other robots: analytic, at the frame and along straight lines since the previous one.
    const RobotMeasure robots = measure_robot(frame, i, has_previous);
    s.robot_clearance = robots.clearance;
    s.robot = robots.nearest;
    const bool swept_robot = robots.swept;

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
  previous_time_ = frame.t;
  previous_moving_offset_ = moving_offset_;  // same size: no allocation
  if (n >= kGridMinRobots) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const SafetySample& s = frame.robots[i].safety;
      if (s.robot >= 0) sum += s.robot_clearance + radius_[i] + radius_[static_cast<std::size_t>(s.robot)];
    }
    mean_spacing_ = std::isfinite(sum) ? sum / static_cast<double>(n) : 0.0;  // centre to nearest centre [m]
  }
  return any;
}

}  // namespace lcform::collision
