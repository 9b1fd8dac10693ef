// The free space grid of reachability.hpp: rasterise each obstacle over its
// inflated bounding box, then label the free cells' 8-connected parts with
// one breadth-first pass.
#include "lcform/core/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace lcform {

namespace {

/// An axis-aligned box that holds the obstacle [m]: tighter than its bounding
/// circle for a long box or polygon.
void obstacle_box(const Obstacle& o, Vec2* low, Vec2* high) {
  std::vector<Vec2> points;
  if (const auto* c = std::get_if<Circle>(&o.shape)) {
    *low = {c->center.x - c->radius, c->center.y - c->radius};
    *high = {c->center.x + c->radius, c->center.y + c->radius};
    return;
  }
  if (const auto* b = std::get_if<Box>(&o.shape)) points = box_corners(*b);
  else points = std::get<ConvexPolygon>(o.shape).vertices;
  *low = *high = points.front();
  for (const Vec2& p : points) {
    *low = {std::min(low->x, p.x), std::min(low->y, p.y)};
    *high = {std::max(high->x, p.x), std::max(high->y, p.y)};
  }
}

}  // namespace

FreeSpaceGrid::FreeSpaceGrid(const World& world, std::span<const Vec2> points, double radius, double cell,
                             std::int64_t max_cells) {
  if (!(cell > 0.0) || !std::isfinite(cell)) throw std::invalid_argument("FreeSpaceGrid: the cell must be > 0");
  Vec2 low{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 high{-low.x, -low.y};
  auto hold = [&](Vec2 a, Vec2 b) {
    low = {std::min(low.x, a.x), std::min(low.y, a.y)};
    high = {std::max(high.x, b.x), std::max(high.y, b.y)};
  };
  for (const Vec2& p : points) hold(p, p);
  std::vector<std::pair<Vec2, Vec2>> boxes;
  boxes.reserve(world.obstacles.size());
  const double inflate = std::max(radius, 0.0);
  for (const Obstacle& o : world.obstacles) {
    Vec2 a, b;
    obstacle_box(o, &a, &b);
    boxes.emplace_back(a, b);
    hold({a.x - inflate, a.y - inflate}, {b.x + inflate, b.y + inflate});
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
  blocked_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_), 0);
  // A centre is blocked when its signed distance is <= r - h / sqrt 2 (complete; see the header).
  // Only centres within that of the obstacle's box can be.
  const double threshold = radius - cell / std::sqrt(2.0);
  const double reach = std::max(threshold, 0.0);
  for (std::size_t k = 0; k < world.obstacles.size(); ++k) {
    const auto& [a, b] = boxes[k];
    const int x0 = std::max(0, static_cast<int>(std::floor((a.x - reach - origin_.x) / cell)));
    const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((b.x + reach - origin_.x) / cell)));
    const int y0 = std::max(0, static_cast<int>(std::floor((a.y - reach - origin_.y) / cell)));
    const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((b.y + reach - origin_.y) / cell)));
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        char& cell_blocked = blocked_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + ix];
        if (!cell_blocked && surface_distance(world.obstacles[k], centre(ix, iy)) <= threshold) cell_blocked = 1;
      }
    }
  }
}

namespace {

/// Breadth-first over free 8-neighbours from `start`, writing `label` into
/// `labels`; stops early when `goal` (>= 0) is reached. True if it was.
bool flood(const std::vector<char>& blocked, std::vector<int>& labels, int nx, int ny, int start, int label, int goal,
           std::vector<int>& queue) {
  labels[static_cast<std::size_t>(start)] = label;
  queue.clear();
  queue.push_back(start);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int c = queue[head];
    if (c == goal) return true;
    const int cx = c % nx, cy = c / nx;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if ((dx == 0 && dy == 0) || x < 0 || y < 0 || x >= nx || y >= ny) continue;
        const std::size_t n = static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + x;
        if (blocked[n] || labels[n] >= 0) continue;
        labels[n] = label;
        queue.push_back(static_cast<int>(n));
      }
    }
  }
  return false;
}

}  // namespace

void FreeSpaceGrid::label_all() const {
  if (!labels_.empty()) return;
  labels_.assign(blocked_.size(), -1);
  std::vector<int> queue;
  queue.reserve(blocked_.size());
  components_ = 0;
  for (std::size_t start = 0; start < blocked_.size(); ++start) {
    if (blocked_[start] || labels_[start] >= 0) continue;
    flood(blocked_, labels_, nx_, ny_, static_cast<int>(start), components_++, -1, queue);
  }
}

int FreeSpaceGrid::index_of(Vec2 p) const {
  const double fx = std::floor((p.x - origin_.x) / cell_), fy = std::floor((p.y - origin_.y) / cell_);
  if (!(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) return -1;
  return static_cast<int>(fy) * nx_ + static_cast<int>(fx);
}

bool FreeSpaceGrid::free(Vec2 p) const {
  const int i = index_of(p);
  return i >= 0 && !blocked_[static_cast<std::size_t>(i)];
}

int FreeSpaceGrid::component(Vec2 p) const {
  const int i = index_of(p);
  if (i < 0 || blocked_[static_cast<std::size_t>(i)]) return -1;
  label_all();
  return labels_[static_cast<std::size_t>(i)];
}

int FreeSpaceGrid::components() const {
  label_all();
  return components_;
}

int FreeSpaceGrid::label(int ix, int iy) const {
  label_all();
  return labels_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx_) + ix];
}

bool FreeSpaceGrid::connected(Vec2 a, Vec2 b) const {
  const int ia = index_of(a), ib = index_of(b);
  if (ia < 0 || ib < 0 || blocked_[static_cast<std::size_t>(ia)] || blocked_[static_cast<std::size_t>(ib)]) return false;
  if (!labels_.empty()) return labels_[static_cast<std::size_t>(ia)] == labels_[static_cast<std::size_t>(ib)];
  std::vector<int> labels(blocked_.size(), -1);
  std::vector<int> queue;
  queue.reserve(blocked_.size() / 4);
  return flood(blocked_, labels, nx_, ny_, ia, 0, ib, queue);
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
