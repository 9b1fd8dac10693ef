// The cluster limit cycle's merge rule and enclosing circles (the rule and
// the construction are stated in cluster_cycles.hpp).
#include "lcform/planners/cluster_cycles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace lcform::planners {

namespace {

// Round-off slack of the "inside" tests of Welzl's algorithm, relative to the scale.
constexpr double kSlack = 1e-12;

Circle circle_of_two(Vec2 a, Vec2 b) { return {0.5 * (a + b), 0.5 * norm(a - b)}; }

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
  return {centre, std::max({norm(a - centre), norm(b - centre), norm(c - centre)})};
}

bool inside(const Circle& c, Vec2 p, double slack) { return norm(p - c.center) <= c.radius + slack; }

bool circles_overlap(const Circle& a, const Circle& b) { return norm(a.center - b.center) < a.radius + b.radius; }

bool admissible(const Circle& e, const ClusterRule& rule) {
  if (rule.max_radius > 0.0 && e.radius > rule.max_radius) return false;
  return norm(rule.start - e.center) > e.radius && norm(rule.target - e.center) >= e.radius;
}

struct Work {
  std::vector<int> obstacles;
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
  for (const Circle& c : circles) r = std::max(r, norm(c.center - e.center) + c.radius);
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
      body = std::max(body, norm(c.center - e.center) + c.radius);
  return {e.center, body, e.radius, obstacles.front()};
}

bool cycles_overlap(const Work& a, const Work& b) {
  if (!circles_overlap(a.bound, b.bound)) return false;
  for (const CycleCircle& x : a.cycles)
    for (const CycleCircle& y : b.cycles)
      if (norm(x.center - y.center) < x.r_v + y.r_v) return true;
  return false;
}

Circle bound_of(const std::vector<CycleCircle>& cycles) {
  std::vector<Circle> circles;
  for (const CycleCircle& c : cycles) circles.push_back({c.center, c.r_v});
  return enclosing_circle(circles);
}

}  // namespace

std::vector<CycleGroup> cluster_cycles(const std::vector<std::vector<CycleCircle>>& per_obstacle,
                                       const std::vector<bool>& concave, const std::vector<Vec2>& centres,
                                       const ClusterRule& rule) {
  std::vector<Work> groups(per_obstacle.size());
  for (std::size_t i = 0; i < per_obstacle.size(); ++i) {
    Work& g = groups[i];
    g.obstacles = {static_cast<int>(i)};
    g.cycles = per_obstacle[i];
    g.bound = bound_of(g.cycles);
  }
  // The closure of a set of groups: while a group outside it has a cycle that
  // overlaps its enclosing circle, take that group in. Empty if the circle
  // becomes inadmissible on the way (then nothing merges).
  auto closure = [&](std::vector<std::size_t> members, Circle* e) -> std::vector<std::size_t> {
    for (;;) {
      std::vector<int> obstacles;
      for (std::size_t m : members) obstacles.insert(obstacles.end(), groups[m].obstacles.begin(), groups[m].obstacles.end());
      *e = enclosing_circle(avoidance_circles(obstacles, per_obstacle));
      if (!admissible(*e, rule)) return {};
      bool added = false;
      for (std::size_t c = 0; c < groups.size(); ++c) {
        if (!groups[c].alive || std::find(members.begin(), members.end(), c) != members.end()) continue;
        if (!circles_overlap(groups[c].bound, *e)) continue;
        for (const CycleCircle& x : groups[c].cycles) {
          if (norm(x.center - e->center) < x.r_v + e->radius) {
            members.push_back(c);
            added = true;
            break;
          }
        }
      }
      if (!added) return members;
    }
  };
  // Merges the groups `members` into the first (the lowest index).
  auto merge = [&](std::vector<std::size_t> members, const Circle& e) {
    std::sort(members.begin(), members.end());
    Work& g = groups[members.front()];
    for (std::size_t k = 1; k < members.size(); ++k) {
      Work& h = groups[members[k]];
      g.obstacles.insert(g.obstacles.end(), h.obstacles.begin(), h.obstacles.end());
      h.alive = false;
    }
    std::sort(g.obstacles.begin(), g.obstacles.end());
    g.merged = true;
    g.cycles = {merged_cycle(e, g.obstacles, per_obstacle)};
    g.bound = e;
  };
  // Until nothing merges (each merge removes a group or merges a concave
  // polygon's discs, so this ends): a concave polygon alone, then overlapping pairs.
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t a = 0; a < groups.size(); ++a) {
      if (!groups[a].alive) continue;
      Circle e;
      if (!groups[a].merged && groups[a].obstacles.size() == 1 && concave[static_cast<std::size_t>(groups[a].obstacles[0])]) {
        const std::vector<std::size_t> members = closure({a}, &e);
        if (!members.empty()) {
          merge(members, e);
          changed = true;
        }
      }
      for (std::size_t b = a + 1; b < groups.size() && groups[a].alive; ++b) {
        if (!groups[b].alive || !cycles_overlap(groups[a], groups[b])) continue;
        const std::vector<std::size_t> members = closure({a, b}, &e);
        if (members.empty()) continue;
        merge(members, e);
        changed = true;
      }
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
