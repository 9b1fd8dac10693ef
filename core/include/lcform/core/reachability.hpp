// Where a disc can go among a world's obstacles: the free space of a disc of
// radius r (a formation's disc, inflated by a clearance) on a square grid,
// its connected parts, and whether a collision-free path joins two points.
// Used by lcform compare to refuse impossible worlds whatever the method
// (a world is judged by geometry only, never by a planner), and meant for
// any family that draws reachable start/target pairs (a map family).
//
// The grid is COMPLETE: it never says "no path" when one exists. A cell is
// free when the exact signed distance from its centre to every obstacle
// exceeds r - h / sqrt(2) (h the cell side): every point of a true
// collision-free path (distance > r) lies in a cell whose centre is within
// h / sqrt(2) of it, so that cell is free (signed distances are 1-Lipschitz),
// and the cells a continuous path crosses are 8-neighbours in a row. The
// other way round it is optimistic by at most that margin: a passage at
// least 2 (r - h / sqrt(2)) wide may count as open. The bounds hold every
// obstacle's bounding circle inflated by r plus two cells, so the outer ring
// of cells is free and connected and a path that goes round everything is
// found too. Obstacles are rasterised one by one over their own inflated
// bounding boxes, so the cost grows with the area they cover, not with the
// number of obstacles times the cells; connected() searches from one point
// until it meets the other, and the labels of every part are computed only
// when component() or label() first asks for them.
// Units: metres.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "lcform/core/types.hpp"
#include "lcform/core/world.hpp"

namespace lcform {

class FreeSpaceGrid {
 public:
  /// The free space of a disc of `radius` [m] among `world`'s obstacles, on
  /// cells of side `cell` [m] (> 0) over bounds that hold `points` (e.g. the
  /// start and the target) and every obstacle inflated by `radius`. When that
  /// would take more than `max_cells` cells, the cell is enlarged to fit.
  FreeSpaceGrid(const World& world, std::span<const Vec2> points, double radius, double cell,
                std::int64_t max_cells = std::int64_t{1} << 22);

  /// The free cell holding p (false outside the grid or on a blocked cell).
  bool free(Vec2 p) const;
  /// The connected part (8-neighbours) of the free cell holding p; -1 if none.
  int component(Vec2 p) const;
  /// Whether a and b lie in one connected part of the free space.
  bool connected(Vec2 a, Vec2 b) const;

  double cell() const { return cell_; }
  Vec2 origin() const { return origin_; }  // lower-left corner of cell (0, 0) [m]
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  /// How many connected parts the free space has.
  int components() const;
  /// Centre of cell (ix, iy) [m].
  Vec2 centre(int ix, int iy) const { return {origin_.x + (ix + 0.5) * cell_, origin_.y + (iy + 0.5) * cell_}; }
  /// The part of cell (ix, iy), -1 for a blocked cell.
  int label(int ix, int iy) const;

 private:
  int index_of(Vec2 p) const;  // -1 outside
  void label_all() const;
  double cell_ = 0.0;
  Vec2 origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<char> blocked_;         // per cell, row-major from the lower-left
  mutable std::vector<int> labels_;   // per cell; empty until first asked for
  mutable int components_ = 0;
};

/// Why a disc cannot go from start to goal (none: it can).
enum class DiscPathProblem : std::uint8_t { none, start_blocked, goal_blocked, no_path };

/// Whether a disc of `radius` [m] can go from `start` to `goal` without
/// touching an obstacle: start and goal are checked exactly (every signed
/// distance > radius), the way between them on a FreeSpaceGrid of `cell` [m].
DiscPathProblem disc_path_problem(const World& world, Vec2 start, Vec2 goal, double radius, double cell);

}  // namespace lcform
