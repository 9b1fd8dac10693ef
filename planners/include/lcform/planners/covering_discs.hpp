// Covering a box or polygon with a few discs, so that the limit-cycle
// field (a field about a disc centre; seed eq. 12-17) can go round non-circular obstacles.
//
// A concave polygon is first cut into convex pieces (polygon.hpp:
// ear clipping, then Hertel-Mehlhorn) and each piece is covered by the rule
// below, with at most max_discs per piece; so no disc bridges a notch.
//
// Rule: the shape's long axis is the direction of one of its edges, the edge
// whose direction gives the smallest extent across (the minimum width of a
// convex polygon is attained with an edge flush, so this is the minimum-width
// direction; for a box it is its long side). Along that axis the shape of
// length L and width W is cut into n = clamp(ceil(L / (aspect W)), 1, max_discs)
// equal slices; each slice gets the disc about the centre of its bounding
// rectangle (in the axis frame) through its farthest vertex. Every slice is
// convex and inside its disc, and the slices make up the shape, so the union
// of the discs covers the shape. For a box the slices are rectangles of
// L/n x W and the discs have radius sqrt((L / 2n)^2 + (W / 2)^2): a long thin
// wall becomes a chain of discs of about W / sqrt(2) instead of one circle of
// about L / 2. If fewer slices (from 1 up) give discs at most 1 % larger than the
// rule's, the fewest such are taken (a regular hexagon stays one circle).
// A circle is covered by itself.
//
// Free space given up = area(union of discs) - area(shape). For a box it is
// exact: 2 n cap(r, W/2) + 2 cap(r, L/2n), cap(r, d) = r^2 acos(d/r) - d sqrt(r^2 - d^2)
// (outside the box's long sides each disc reaches only over its own slice, so
// the caps do not overlap). For any shape it is estimated on a grid.
// Example: a 3 x 0.2 m wall gives 15 discs of r = 0.1414 m, 0.183 m^2 given up
// (0.6 m^2 wall; one bounding circle: 6.5 m^2) and its faces move out by at most
// r - W/2 = 0.041 m (so a passage between two such walls narrows by 0.083 m);
// aspect 0.5 gives 30 discs and 0.012 m.
// Units: metres, square metres.
#pragma once

#include <vector>

#include "lcform/core/world.hpp"

namespace lcform::planners {

struct CoveringRule {
  double aspect = 1.0;  // slice length / width: 1 gives near-square slices (discs of about W / sqrt 2)
  int max_discs = 16;   // at most this many discs per obstacle
};

/// Discs whose union covers the obstacle (see the rule above); the circle
/// itself for a Circle; for a polygon, the discs of its convex pieces in turn.
std::vector<Circle> covering_discs(const Obstacle& obstacle, const CoveringRule& rule = {});

/// Area of the shape [m^2] (exact).
double shape_area(const Obstacle& obstacle);

/// Exact area given up by covering_discs for a box [m^2]: union of its discs
/// minus the box (formula above). 0 for a circle; for a polygon use the estimate.
double box_covering_excess_area(const Box& box, const CoveringRule& rule = {});

/// Estimate of area(union of discs) - area(shape) [m^2] by the midpoint rule on
/// a square grid of `cell` [m] over the discs' bounding box; the error is
/// about (perimeter of the union + perimeter of the shape) * cell / 2.
double covering_excess_area(const Obstacle& obstacle, const std::vector<Circle>& discs, double cell);

/// Narrowest gap between two obstacles [m] (surface to surface; <= 0 if they
/// touch), exactly, and between their coverings. A scenario family must keep
/// cover_gap large enough for the formation wherever shape_gap is: otherwise
/// the covering alone closes a passage the shapes leave open.
struct GapComparison {
  double shape_gap = 0.0;
  double cover_gap = 0.0;
};
GapComparison compare_gaps(const Obstacle& a, const Obstacle& b, const CoveringRule& rule = {});

}  // namespace lcform::planners
