#pragma once
// The exact inter-layer intersection test of a space frame (Chapter 5), from coordinates alone:
// the test of the separation rounds of build_space_frame() (and of their repair of the dual
// layer's self-intersections). The fabrication check does not use it: verify_layers.h.
#include <array>
#include <string>
#include <vector>

#include "facet/core/mesh.h"

namespace facet::spaceframe {

/// Exact-predicate (CGAL) intersection test between the layers: the dual faces (triangulated by
/// ear clipping so that the triangles cover exactly the polygon; faces that are not simple
/// polygons, e.g. bowties, fall back to a fan and are counted) against the primal triangles,
/// and each strut against the triangles of both layers it does not end on. Nothing is shared between the
/// layers, so every reported pair is a real intersection.
struct LayerIntersections {
  long face_pairs = 0;     ///< (dual face, primal triangle) pairs that intersect
  long strut_hits = 0;     ///< (strut, face of either layer) pairs that intersect
  long dual_self_pairs = 0;  ///< pairs of dual faces intersecting other than where they meet
  long non_simple_dual_faces = 0;  ///< dual faces that are not simple polygons (fan used)
  std::vector<int> non_simple;     ///< those faces (indices as in `dual.faces`), increasing
  std::vector<std::array<int, 2>> self_pairs;  ///< the intersecting dual face pairs (a < b), sorted
  std::vector<std::string> examples;  ///< a few, in words, with positions
  /// Every inter-layer pair found: (dual face index, primal triangle), (strut index, primal
  /// triangle) or (strut index, dual face index), indices as in the arguments.
  struct Pair {
    enum Kind { DualFacePrimalTriangle, StrutPrimalTriangle, StrutDualFace } kind;
    int a = 0, b = 0;
  };
  std::vector<Pair> pairs;
};
LayerIntersections check_layer_intersections(const PolyMesh& primal, const PolygonSoup& dual,
                                             const std::vector<int>& dual_face_vertex,
                                             const std::vector<std::array<int, 2>>& struts);

}  // namespace facet::spaceframe
