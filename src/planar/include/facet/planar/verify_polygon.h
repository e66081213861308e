#pragma once
// Independent simple-polygon and face-pair tests for the fabrication checks of planar duals
// (issue #18, item 1; Section 3.4 names non-self-intersecting duals an open problem): they share
// no code with the triangulation and pair test of core (triangulate_planar_polygon,
// find_self_intersections) that the solver's repair uses, so a defect there cannot hide itself.
#include <array>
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

/// The pairs of faces (a < b, sorted, unique) that intersect beyond what they share: faces are
/// cycles of indices into `points` (faces with fewer than 3 corners are left out). Each face is
/// cut into triangles by its own ear clipping (exact orientation predicates in the projection of
/// simple_polygon; only strictly convex ears whose closed triangle holds no other corner, so every
/// corner stays a triangle corner); a face that is not simple_polygon() is cut as a fan from its
/// first corner. Candidate triangle pairs of different faces by CGAL's box_intersection_d, each
/// decided with CGAL's exact predicates (EPICK) by the corner indices the two triangles share:
/// none: the closed triangles meet (do_intersect); one: the edge opposite the shared corner of
/// either triangle meets the other triangle; two (a shared edge): both triangles in one plane and
/// on the same side of that edge; three: always. So faces that share corners or edges and meet
/// only there are not counted, and a face that touches another in a corner it does not have is.
/// Shares no code with core's triangulate_planar_polygon / find_self_intersections.
std::vector<std::array<int, 2>> intersecting_face_pairs(const std::vector<Vec3>& points,
                                                        const std::vector<std::vector<int>>& faces);

}  // namespace facet::planar
