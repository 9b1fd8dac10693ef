// The cluster limit cycle (beyond the paper; docs/cluster_limit_cycle.md):
// which obstacles the limit-cycle generator goes round as one, and the one
// enclosing cycle of each such cluster.
//
// The paper's method sees one obstacle at a time. Where avoidance circles
// overlap (a U of three walls, a clump of discs) its direction rules disagree
// from one member to the next and the reference switches into the gap
// between them. Here those obstacles become one cluster with one cycle and
// one frozen direction.
//
// Merge rule. Every obstacle starts as its own group. A group's cycles are
// its members' avoidance circles (covering disc k: centre Q_k, radius
// r_v_k) while it is one convex obstacle, else its one enclosing circle E
// (centre C, radius R) of all its members' avoidance circles. Two groups are
// merged when a cycle of one overlaps a cycle of the other
// (|Q_a - Q_b| < r_a + r_b), together with every group that a cycle of which
// overlaps the merged E, repeated as E grows (the closure: no cycle outside
// a cluster may reach into its E, or the reference, going round E, would
// meet it and switch to a disagreeing direction as the paper's does). The
// merge happens only if the closure's E is admissible at every stage: it
// holds neither the leader's start nor the target (|S - C| > R, |G - C| >= R:
// the reference must be able to start outside it and leave it) and
// R <= max_radius (0: no bound); else nothing merges and those groups keep
// their own cycles (the paper's behaviour among them). A concave polygon
// (several convex pieces) is likewise merged alone, with its closure, when
// that is admissible; else it keeps its chain of covering discs (one
// direction for all of them, as in the paper's variant). Merging repeats
// until nothing merges: a worklist of the groups, first in index order, in
// which a group tries its overlapping neighbours in index order and is tried
// again when it grows; so the result depends on the world alone. A cluster has
// at most kMaxClusterDiscs covering discs (a closure that would take more
// does not form), and a uniform grid finds the neighbours, so that crowded
// maps set up in time; a work budget (kClusterWorkPerObstacle) bounds it
// on maps of noise.
//
// Enclosing circle of a set of circles (Q_k, rho_k): centre C = the minimum
// enclosing circle of the centres Q_k (Welzl 1991, exact, with a fixed
// pseudo-random order), radius R = max_k |C - Q_k| + rho_k, so that it
// covers every member circle by construction. It is the minimum enclosing
// circle of the circles when all rho_k are equal (the covering discs of
// walls of one thickness; every avoidance circle when r_v is given) and
// exceeds it by at most max rho - min rho otherwise.
// Units: metres.
#pragma once

#include <cstdint>
#include <vector>

#include "lcform/core/types.hpp"
#include "lcform/core/world.hpp"

namespace lcform::planners {

/// One avoidance circle: a covering disc (centre, radius) and its cycle radius.
struct CycleCircle {
  Vec2 center;          // Q_k [m]
  double radius = 0.0;  // r_k of the covering disc [m]
  double r_v = 0.0;     // cycle radius [m]
  int obstacle = -1;    // index into World::obstacles
};

/// A cluster has at most this many covering discs (members'); a closure that
/// would take more does not form. Bounds the set-up's work on crowded maps.
inline constexpr int kMaxClusterDiscs = 256;
/// The set-up's work budget, in circles and candidate groups visited: this
/// many per obstacle, plus 10^6, in all. Once spent, nothing more merges (the
/// clusters found so far stay), so that a map of noise sets up in bounded
/// time; the shipped maps, the families and the tests use a small part of it.
inline constexpr std::int64_t kClusterWorkPerObstacle = 2000;

struct ClusterRule {
  Vec2 start;               // the leader's (reference's) start [m]
  Vec2 target;              // [m]
  double max_radius = 0.0;  // largest enclosing cycle [m]; 0: no bound
};

struct CycleGroup {
  std::vector<int> obstacles;        // members, ascending
  bool merged = false;               // true: one enclosing cycle (cycles has one entry)
  Vec2 centre;                       // for the direction rule: C if merged, else the obstacle's bounding-circle centre
  std::vector<CycleCircle> cycles;   // merged: {C, body radius, R, lowest member}; else the members' circles
};

/// Enclosing circle of circles by the construction above (empty input: radius 0 at the origin).
Circle enclosing_circle(const std::vector<Circle>& circles);

/// Minimum enclosing circle of points (Welzl; exact up to round-off).
Circle minimum_enclosing_circle(const std::vector<Vec2>& points);

/// Groups by the merge rule. `per_obstacle[i]`: the avoidance circles of
/// obstacle i; `concave[i]`: obstacle i is a polygon of several convex pieces;
/// `centres[i]`: its bounding-circle centre (the paper's direction rule).
std::vector<CycleGroup> cluster_cycles(const std::vector<std::vector<CycleCircle>>& per_obstacle,
                                       const std::vector<bool>& concave, const std::vector<Vec2>& centres,
                                       const ClusterRule& rule);

}  // namespace lcform::planners
