#pragma once
// The inter-layer fabrication conditions of a space frame (Chapter 5), `layers_apart` and
// `struts_clear`, from the coordinates alone and with code of their own: nothing here is shared
// with check_layer_intersections(), the test the separation rounds of build_space_frame() use,
// so the fabrication report does not ask the algorithm's own test whether the algorithm worked.
//
// One primitive decides everything: whether a segment meets a planar polygon (a closed region
// of its plane, non-convex allowed). Two polygons meet exactly when an edge of one meets the
// other (the boundary of their intersection lies on the boundary of one of them), so a dual face
// and a primal triangle are tested edge by edge both ways, and a strut is one segment.
#include <array>
#include <vector>

#include "facet/core/mesh.h"

namespace facet::spaceframe {

/// The pairs that meet (touching counts), each once, sorted.
struct LayerClearance {
  std::vector<std::array<int, 2>> face_triangle;   ///< (dual face, primal triangle)
  std::vector<std::array<int, 2>> strut_triangle;  ///< (strut, primal triangle it does not end on)
  std::vector<std::array<int, 2>> strut_face;      ///< (strut, dual face it does not end on)
};

/// `triangles`: corner ids into `primal_points`; `dual_faces`: corner ids into `dual_points`;
/// `struts`: (primal point, dual point). A strut ends on a dual face when its dual point has the
/// coordinates of one of the face's corners (merged nodes are bitwise equal), and on a primal
/// triangle when its primal point is a corner of it. A polygon is taken in the plane of its
/// Newell normal through its corner mean, thickened by its largest corner distance from that
/// plane plus 1e-12 of its extent (the dual faces are planar to rounding, not exactly): what
/// comes that close counts as touching. A face with no area (fewer than 3 distinct corners) is
/// not tested here; the simple_dual_faces condition names it. `all_pairs`: test every pair
/// instead of those whose bounding boxes overlap (the same answer, for the tests; O(n^2)).
LayerClearance verify_layer_clearance(const std::vector<Vec3>& primal_points,
                                      const std::vector<std::array<int, 3>>& triangles,
                                      const std::vector<Vec3>& dual_points,
                                      const std::vector<std::vector<int>>& dual_faces,
                                      const std::vector<std::array<int, 2>>& struts,
                                      bool all_pairs = false);

}  // namespace facet::spaceframe
