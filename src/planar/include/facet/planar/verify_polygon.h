#pragma once
// Independent simple-polygon test for the fabrication checks of planar duals (issue #18, item 1;
// Section 3.4 names non-self-intersecting duals an open problem): it shares no code with the
// triangulation (core's triangulate_planar_polygon) that the solver's repair and the
// self-intersection pair test use, so a defect there cannot hide itself.
#include <vector>

#include "facet/core/mesh.h"

namespace facet::planar {

/// True iff the polygon `cycle` (indices into `points`, at least 3) is simple in its plane. The
/// corners are projected along the coordinate axis closest to the normal of their least-squares
/// plane (exact: a coordinate is dropped), and with CGAL's exact predicates on the projected
/// coordinates (Exact_predicates_inexact_constructions_kernel): no two corners coincide, no two
/// non-adjacent edges meet (do_intersect on Segment_2), and no two adjacent edges overlap
/// beyond their common corner (fold-back: collinear with an acute angle). Fewer than 3 corners:
/// false. Planarity is not tested here (a separate condition). Cost O(k^2) for k corners.
bool simple_polygon(const std::vector<Vec3>& points, const std::vector<int>& cycle);

}  // namespace facet::planar
