// Simple polygons (convex or concave): the check a scenario's `type: polygon`
// must pass, and the convex decomposition that FCL (core/collision) and the
// limit cycle's covering discs (planners/covering_discs) work on.
//
// A polygon is accepted when it is simple: at least 3 vertices, no two
// consecutive vertices equal, a nonzero area, and no two edges meeting except
// consecutive edges at their shared vertex (a vertex touching another edge,
// two edges crossing, or an edge folding back on the previous one are all
// refused, with the edges named). It is then stored counter-clockwise.
//
// Convex decomposition (Hertel and Mehlhorn 1983, as in O'Rourke,
// "Computational Geometry in C", section 2): the polygon, with vertices on a
// straight line between their neighbours dropped, is triangulated by ear
// clipping (an ear: a convex vertex whose triangle with its neighbours holds
// no other reflex vertex), then every diagonal of the triangulation whose
// removal leaves both of its end points convex is removed, merging the two
// pieces it separates. The pieces are convex, counter-clockwise, disjoint
// but for shared diagonals, and make up the polygon exactly; there are at
// most four times as many as the fewest convex pieces possible (and at most
// 2 r + 1 for r reflex vertices). A convex polygon is its own single piece.
// Units: metres.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "lcform/core/types.hpp"

namespace lcform {

/// The most vertices a scenario polygon may have (the simplicity check is
/// quadratic and ear clipping up to cubic in the count).
inline constexpr std::size_t kMaxPolygonVertices = 1024;

/// Empty if `v` is a simple polygon (and then it is put in counter-clockwise
/// order), else why not, naming the vertices or edges (edge k runs from vertex
/// k to vertex k + 1, as given).
std::string simple_polygon_problem(std::vector<Vec2>& v);

/// Twice the signed area (positive counter-clockwise) [m^2].
double twice_signed_area(const std::vector<Vec2>& v);

/// Every interior angle of the counter-clockwise polygon is at most 180 degrees.
bool is_convex(const std::vector<Vec2>& ccw);

/// Convex pieces of a simple counter-clockwise polygon (Hertel-Mehlhorn, above).
std::vector<std::vector<Vec2>> convex_decomposition(const std::vector<Vec2>& ccw);

/// Point-in-polygon by the crossing number (any simple polygon; a point on
/// the boundary may go either way).
bool point_in_polygon(const std::vector<Vec2>& v, Vec2 p);

}  // namespace lcform
