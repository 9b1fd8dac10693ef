// The cluster limit cycle's merge rule and enclosing circles (the rule and
// the construction are stated in cluster_cycles.hpp).
#include "lcform/planners/cluster_cycles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <numeric>
#include <unordered_map>

namespace lcform::planners {

namespace {

// Round-off slack of the "inside" tests of Welzl's algorithm, relative to the scale.
constexpr double kSlack = 1e-12;

// |a - b| < r, and |a - b| itself, without hypot (its care for overflow is not
// needed at map scales, and it is most of the set-up's time on a crowded map).
bool closer_than(Vec2 a, Vec2 b, double r) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy < r * r;
}
double distance(Vec2 a, Vec2 b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

Circle circle_of_two(Vec2 a, Vec2 b) { return {0.5 * (a + b), 0.5 * distance(a, b)}; }

// The circle through three points; for (nearly) collinear ones the circle on
// the farthest pair (the one the algorithm needs then).
Circle circle_of_three(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 ab = b - a, ac = c - a;
  const double d = 2.0 * cross(ab, ac);
  const double scale = std::max({dot(ab, ab), dot(ac, ac), dot(c - b, c - b)});
  if (std::abs(d) <= 1e-14 * scale) {
    Circle best = circle_of_two(a, b);
    for (const Circle& c2 : {circle_of_two(a, c), circle_of_two(b, c)})
      if (c2.radius > best.radius) best = c2;
    return best;
  }
  const double ab2 = dot(ab, ab), ac2 = dot(ac, ac);
  const Vec2 centre{a.x + (ac.y * ab2 - ab.y * ac2) / d, a.y + (ab.x * ac2 - ac.x * ab2) / d};
  return {centre, std::max({distance(a, centre), distance(b, centre), distance(c, centre)})};
}

bool inside(const Circle& c, Vec2 p, double slack) {
  const double dx = p.x - c.center.x, dy = p.y - c.center.y, r = c.radius + slack;
  return dx * dx + dy * dy <= r * r;
}

bool circles_overlap(const Circle& a, const Circle& b) { return closer_than(a.center, b.center, a.radius + b.radius); }

bool admissible(const Circle& e, const ClusterRule& rule) {
  if (rule.max_radius > 0.0 && e.radius > rule.max_radius) return false;
  return norm(rule.start - e.center) > e.radius && norm(rule.target - e.center) >= e.radius;
}

struct Work {
  std::vector<int> obstacles;
  int discs = 0;                    // covering discs of the members
  bool merged = false;
  Circle bound;                     // encloses every cycle of the group
  std::vector<CycleCircle> cycles;
  bool alive = true;
};

}  // namespace

Circle minimum_enclosing_circle(const std::vector<Vec2>& points) {
  if (points.empty()) return {{0.0, 0.0}, 0.0};
  // A fixed pseudo-random order (splitmix64 keys): expected linear time, same result every run.
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::uint64_t> key(points.size());
  for (std::size_t i = 0; i < key.size(); ++i) {
    std::uint64_t z = 0x9e3779b97f4a7c15ULL * (i + 1);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    key[i] = z ^ (z >> 31);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
  std::vector<Vec2> p;
  double scale = 0.0;
  for (std::size_t i : order) {
    p.push_back(points[i]);
    scale = std::max({scale, std::abs(points[i].x), std::abs(points[i].y)});
  }
  const double slack = kSlack * std::max(scale, 1.0);
  Circle c{p[0], 0.0};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (inside(c, p[i], slack)) continue;
    c = {p[i], 0.0};
    for (std::size_t j = 0; j < i; ++j) {
      if (inside(c, p[j], slack)) continue;
      c = circle_of_two(p[i], p[j]);
      for (std::size_t k = 0; k < j; ++k)
        if (!inside(c, p[k], slack)) c = circle_of_three(p[i], p[j], p[k]);
    }
  }
  return c;
}

Circle enclosing_circle(const std::vector<Circle>& circles) {
  if (circles.empty()) return {{0.0, 0.0}, 0.0};
  std::vector<Vec2> centres;
  for (const Circle& c : circles) centres.push_back(c.center);
  Circle e = minimum_enclosing_circle(centres);
  double r = 0.0;
  for (const Circle& c : circles) r = std::max(r, distance(c.center, e.center) + c.radius);
  e.radius = r;
  return e;
}

namespace {

// The avoidance circles (radius r_v) of a group's members.
std::vector<Circle> avoidance_circles(const std::vector<int>& obstacles,
                                      const std::vector<std::vector<CycleCircle>>& per_obstacle) {
  std::vector<Circle> out;
  for (int i : obstacles)
    for (const CycleCircle& c : per_obstacle[static_cast<std::size_t>(i)]) out.push_back({c.center, c.r_v});
  return out;
}

// The one cycle of a merged group: centre C, body radius (covers every member's
// covering disc), cycle radius R (covers every member's avoidance circle).
CycleCircle merged_cycle(const Circle& e, const std::vector<int>& obstacles,
                         const std::vector<std::vector<CycleCircle>>& per_obstacle) {
  double body = 0.0;
  for (int i : obstacles)
    for (const CycleCircle& c : per_obstacle[static_cast<std::size_t>(i)])
      body = std::max(body, distance(c.center, e.center) + c.radius);
  return {e.center, body, e.radius, obstacles.front()};
}

bool cycles_overlap(const Work& a, const Work& b) {
  if (!circles_overlap(a.bound, b.bound)) return false;
  for (const CycleCircle& x : a.cycles)
    for (const CycleCircle& y : b.cycles)
      if (closer_than(x.center, y.center, x.r_v + y.r_v)) return true;
  return false;
}

Circle bound_of(const std::vector<CycleCircle>& cycles) {
  std::vector<Circle> circles;
  for (const CycleCircle& c : cycles) circles.push_back({c.center, c.r_v});
  return enclosing_circle(circles);
}

}  // namespace

namespace {

// A uniform grid over the groups' bounding circles: the candidates whose
// bound may overlap a query circle. A group is entered in every cell its
// bound's box touches (again when it grows; stale entries are skipped by the caller).
class GroupGrid {
 public:
  GroupGrid(double cell, std::size_t groups) : cell_(cell), stamp_(groups, 0) {}
  void insert(int group, const Circle& bound) {
    for_cells(bound, [&](std::int64_t key) { cells_[key].push_back(group); });
  }
  /// Calls f once for every group entered in a cell that the circle's box touches (in no set order).
  template <class F>
  void for_each(const Circle& c, F f) {
    if (++search_ == 0) {
      std::fill(stamp_.begin(), stamp_.end(), 0u);
      search_ = 1;
    }
    for_cells(c, [&](std::int64_t key) {
      const auto it = cells_.find(key);
      if (it == cells_.end()) return;
      for (int g : it->second) {
        if (stamp_[static_cast<std::size_t>(g)] == search_) continue;
        stamp_[static_cast<std::size_t>(g)] = search_;
        f(g);
      }
    });
  }
  /// The same groups, ascending.
  std::vector<int> sorted(const Circle& c) {
    std::vector<int> out;
    for_each(c, [&](int g) { out.push_back(g); });
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  template <class F>
  void for_cells(const Circle& c, F f) const {
    const auto lo_x = static_cast<std::int64_t>(std::floor((c.center.x - c.radius) / cell_));
    const auto hi_x = static_cast<std::int64_t>(std::floor((c.center.x + c.radius) / cell_));
    const auto lo_y = static_cast<std::int64_t>(std::floor((c.center.y - c.radius) / cell_));
    const auto hi_y = static_cast<std::int64_t>(std::floor((c.center.y + c.radius) / cell_));
    for (std::int64_t y = lo_y; y <= hi_y; ++y)
      for (std::int64_t x = lo_x; x <= hi_x; ++x) f((y << 32) ^ (x & 0xffffffffLL));
  }
  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t search_ = 0;
};

}  // namespace

std::vector<CycleGroup> cluster_cycles(const std::vector<std::vector<CycleCircle>>& per_obstacle,
                                       const std::vector<bool>& concave, const std::vector<Vec2>& centres,
                                       const ClusterRule& rule) {
  const int n = static_cast<int>(per_obstacle.size());
  std::vector<Work> groups(per_obstacle.size());
  double largest_bound = 0.0;
  for (std::size_t i = 0; i < per_obstacle.size(); ++i) {
    Work& g = groups[i];
    g.obstacles = {static_cast<int>(i)};
    g.cycles = per_obstacle[i];
    g.bound = bound_of(g.cycles);
    g.discs = static_cast<int>(g.cycles.size());
    largest_bound = std::max(largest_bound, g.bound.radius);
  }
  // Cells of about a cycle across, and not much smaller than the largest
  // cluster, so that a query of an enclosing circle touches few of them.
  GroupGrid grid(std::max({2.0 * largest_bound, 0.25 * rule.max_radius, 1e-6}), per_obstacle.size());
  // The work budget (see kClusterWorkPerObstacle): circles and candidates visited.
  std::int64_t work_left = kClusterWorkPerObstacle * static_cast<std::int64_t>(n) + 1'000'000;
  for (int i = 0; i < n; ++i) grid.insert(i, groups[static_cast<std::size_t>(i)].bound);

  // The closure of a set of groups: while groups outside it have a cycle that
  // overlaps its enclosing circle, take them all in. Empty if the circle
  // becomes inadmissible on the way, or the cluster would have more than
  // kMaxClusterDiscs covering discs (then nothing merges).
  std::vector<std::uint32_t> member_of(per_obstacle.size(), 0);  // closure id that took the group in
  std::uint32_t closure_id = 0;
  auto closure = [&](std::vector<int> members, Circle* e) -> std::vector<int> {
    ++closure_id;
    for (int m : members) member_of[static_cast<std::size_t>(m)] = closure_id;
    for (;;) {
      if (work_left < 0) return {};
      std::vector<int> obstacles;
      int discs = 0;
      for (int m : members) {
        const Work& g = groups[static_cast<std::size_t>(m)];
        obstacles.insert(obstacles.end(), g.obstacles.begin(), g.obstacles.end());
        discs += g.discs;
      }
      if (discs > kMaxClusterDiscs) return {};
      std::sort(obstacles.begin(), obstacles.end());  // E depends on the member set alone, not on the order found
      const std::vector<Circle> circles = avoidance_circles(obstacles, per_obstacle);
      work_left -= static_cast<std::int64_t>(circles.size());
      *e = enclosing_circle(circles);
      if (!admissible(*e, rule)) return {};
      bool added = false;
      grid.for_each(*e, [&](int c) {
        --work_left;
        const Work& g = groups[static_cast<std::size_t>(c)];
        if (!g.alive || member_of[static_cast<std::size_t>(c)] == closure_id || !circles_overlap(g.bound, *e)) return;
        for (const CycleCircle& x : g.cycles) {
          if (closer_than(x.center, e->center, x.r_v + e->radius)) {
            members.push_back(c);
            member_of[static_cast<std::size_t>(c)] = closure_id;
            added = true;
            return;
          }
        }
      });
      if (!added) return members;
    }
  };
  // Merges the groups `members` into the lowest-index one, which it returns.
  auto merge = [&](std::vector<int> members, const Circle& e) {
    std::sort(members.begin(), members.end());
    Work& g = groups[static_cast<std::size_t>(members.front())];
    for (std::size_t k = 1; k < members.size(); ++k) {
      Work& h = groups[static_cast<std::size_t>(members[k])];
      g.obstacles.insert(g.obstacles.end(), h.obstacles.begin(), h.obstacles.end());
      g.discs += h.discs;
      h.alive = false;
    }
    std::sort(g.obstacles.begin(), g.obstacles.end());
    g.merged = true;
    g.cycles = {merged_cycle(e, g.obstacles, per_obstacle)};
    g.bound = e;
    grid.insert(members.front(), e);
    return members.front();
  };

  // A worklist, first in index order: a group tries a concave polygon's merge
  // alone, then each overlapping neighbour in index order; a group that grew
  // is tried again (it may now reach further), one that failed is not (each
  // merge removes a group or merges a polygon's discs, so this ends).
  std::deque<int> queue;
  std::vector<char> queued(per_obstacle.size(), 1);
  for (int i = 0; i < n; ++i) queue.push_back(i);
  auto requeue = [&](int g) {
    if (!queued[static_cast<std::size_t>(g)]) {
      queued[static_cast<std::size_t>(g)] = 1;
      queue.push_back(g);
    }
  };
  while (!queue.empty()) {
    const int a = queue.front();
    queue.pop_front();
    queued[static_cast<std::size_t>(a)] = 0;
    Work& ga = groups[static_cast<std::size_t>(a)];
    if (!ga.alive) continue;
    Circle e;
    if (!ga.merged && ga.obstacles.size() == 1 && concave[static_cast<std::size_t>(ga.obstacles[0])]) {
      const std::vector<int> members = closure({a}, &e);
      if (!members.empty()) {
        requeue(merge(members, e));
        continue;
      }
    }
    if (work_left < 0) break;  // the budget is spent: the clusters found so far stay
    const std::vector<int> neighbours = grid.sorted(ga.bound);
    work_left -= static_cast<std::int64_t>(neighbours.size());
    for (int b : neighbours) {
      if (b == a || !groups[static_cast<std::size_t>(b)].alive || !cycles_overlap(ga, groups[static_cast<std::size_t>(b)]))
        continue;
      const std::vector<int> members = closure({a, b}, &e);
      if (members.empty()) continue;
      requeue(merge(members, e));
      break;
    }
  }
  std::vector<CycleGroup> out;
  for (const Work& g : groups) {
    if (!g.alive) continue;
    CycleGroup group;
    group.obstacles = g.obstacles;
    group.merged = g.merged;
    group.centre = g.merged ? g.cycles.front().center : centres[static_cast<std::size_t>(g.obstacles.front())];
    group.cycles = g.cycles;
    out.push_back(std::move(group));
  }
  return out;
}

}  // namespace lcform::planners
