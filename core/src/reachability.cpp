// The free space grid of reachability.hpp: rasterise each obstacle over its
// inflated bounding box, then label the free cells' 8-connected parts with
// one breadth-first pass.
#include "lcform/core/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace lcform {

FreeSpaceGrid::FreeSpaceGrid(const World& world, std::span<const Vec2> points, double radius, double cell,
                             std::int64_t max_cells) {
  if (!(cell > 0.0) || !std::isfinite(cell)) throw std::invalid_argument("FreeSpaceGrid: the cell must be > 0");
  Vec2 low{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 high{-low.x, -low.y};
  auto hold = [&](Vec2 c, double r) {
    low = {std::min(low.x, c.x - r), std::min(low.y, c.y - r)};
    high = {std::max(high.x, c.x + r), std::max(high.y, c.y + r)};
  };
  for (const Vec2& p : points) hold(p, 0.0);
  std::vector<Circle> bounds;
  bounds.reserve(world.obstacles.size());
  for (const Obstacle& o : world.obstacles) {
    bounds.push_back(bounding_circle(o));
    hold(bounds.back().center, bounds.back().radius + std::max(radius, 0.0));
  }
  if (!std::isfinite(low.x)) low = high = {0.0, 0.0};
  // Enlarge the cell until the grid fits (two free cells of margin each side).
  for (;;) {
    const double w = (high.x - low.x) / cell + 4.0, h = (high.y - low.y) / cell + 4.0;
    if (std::ceil(w) * std::ceil(h) <= static_cast<double>(max_cells)) break;
    cell *= 1.25;
  }
  cell_ = cell;
  origin_ = {low.x - 2.0 * cell, low.y - 2.0 * cell};
  nx_ = static_cast<int>(std::ceil((high.x - low.x) / cell)) + 4;
  ny_ = static_cast<int>(std::ceil((high.y - low.y) / cell)) + 4;
  std::vector<char> blocked(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), 0);
  // A centre is blocked when its signed distance is <= r - h / sqrt 2 (complete; see the header).
  const double threshold = radius - cell / std::sqrt(2.0);
  for (std::size_t k = 0; k < world.obstacles.size(); ++k) {
    const Circle& b = bounds[k];
    const double reach = b.radius + std::max(threshold, 0.0);
    const int x0 = std::max(0, static_cast<int>(std::floor((b.center.x - reach - origin_.x) / cell)));
    const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((b.center.x + reach - origin_.x) / cell)));
    const int y0 = std::max(0, static_cast<int>(std::floor((b.center.y - reach - origin_.y) / cell)));
    const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((b.center.y + reach - origin_.y) / cell)));
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        char& cell_blocked = blocked[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + ix];
        if (!cell_blocked && surface_distance(world.obstacles[k], centre(ix, iy)) <= threshold) cell_blocked = 1;
      }
    }
  }
  labels_.assign(blocked.size(), -1);
  std::vector<int> queue;
  queue.reserve(blocked.size());
  for (std::size_t start = 0; start < blocked.size(); ++start) {
    if (blocked[start] || labels_[start] >= 0) continue;
    const int label = components_++;
    labels_[start] = label;
    queue.clear();
    queue.push_back(static_cast<int>(start));
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int c = queue[head];
      const int cx = c % nx_, cy = c / nx_;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx, y = cy + dy;
          if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= nx_ || y >= ny_) continue;
          const std::size_t n = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx_) + x;
          if (blocked[n] || labels_[n] >= 0) continue;
          labels_[n] = label;
          queue.push_back(static_cast<int>(n));
        }
      }
    }
  }
}

int FreeSpaceGrid::index_of(Vec2 p) const {
  const double fx = std::floor((p.x - origin_.x) / cell_), fy = std::floor((p.y - origin_.y) / cell_);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) return -1;
  return static_cast<int>(fy) * nx_ + static_cast<int>(fx);
}

int FreeSpaceGrid::component(Vec2 p) const {
  const int i = index_of(p);
  return i < 0 ? -1 : labels_[static_cast<std::size_t>(i)];
}

bool FreeSpaceGrid::connected(Vec2 a, Vec2 b) const {
  const int ca = component(a);
  return ca >= 0 && ca == component(b);
}

DiscPathProblem disc_path_problem(const World& world, Vec2 start, Vec2 goal, double radius, double cell) {
  for (const Obstacle& o : world.obstacles)
    if (surface_distance(o, start) <= radius) return DiscPathProblem::start_blocked;
  for (const Obstacle& o : world.obstacles)
    if (surface_distance(o, goal) <= radius) return DiscPathProblem::goal_blocked;
  const Vec2 points[] = {start, goal};
  const FreeSpaceGrid grid(world, points, radius, cell);
  return grid.connected(start, goal) ? DiscPathProblem::none : DiscPathProblem::no_path;
}

}  // namespace lcform
