#pragma once
// What a space frame (Chapter 5) needs to be built, from its coordinates alone: the
// fabrication conditions of the layers, nodes and struts (issue #18, items 2 and 4), and the
// cutting list of the struts for ball nodes of a given diameter.
#include <array>
#include <string>
#include <vector>

#include "facet/core/fabrication.h"
#include "facet/core/mesh.h"

namespace facet::spaceframe {

/// Physical sizes of the parts (input units). 0: not given (centre distances are cut lengths).
struct CuttingOptions {
  double node_diameter = 0;    ///< ball nodes of this diameter at every node
  double strut_diameter = 0;   ///< round struts of this diameter (< node_diameter)
  double length_tolerance = 0; ///< cut lengths rounded to multiples of this for the classes (0: exact)
};

/// One strut of the cutting list. The node allowance of a round strut of diameter d meeting a
/// ball of diameter D is sqrt((D/2)^2 - (d/2)^2): where the strut's rim touches the ball.
struct CutStrut {
  int primal_node = 0, dual_node = 0;  ///< ids as in nodes.csv (dual: primal count + node id)
  double centre_distance = 0;
  double cut_length = 0;               ///< centre distance minus both node allowances
  /// Angle (degrees) between the strut axis and the layer normal at each end: at the primal
  /// node the area-weighted vertex normal of the primal layer, at the dual node the mean of
  /// the unit normals of the dual faces through it (the angle of the hole in the node).
  double angle_primal = 0, angle_dual = 0;
  int length_class = 0;                ///< index into CuttingList::classes
  /// Where merged dual nodes made two struts one (same primal node, bitwise equal dual node):
  /// the id of the first of them, which alone is cut and counted; -1 for a strut of its own.
  int same_as = -1;
};

struct CuttingList {
  double allowance = 0;  ///< per node end
  std::vector<CutStrut> struts;
  /// Cut lengths after rounding to length_tolerance, increasing, with their counts (struts of
  /// their own only).
  std::vector<std::pair<double, long>> classes;
  long distinct = 0;  ///< struts to cut: those with same_as == -1
};

/// `primal`: the primal layer; `dual_points` the dual nodes; `dual_faces` the dual faces (node
/// ids); `struts` (primal vertex, dual node). Throws InputError if strut_diameter >= node_diameter > 0.
CuttingList cutting_list(const PolyMesh& primal, const std::vector<Vec3>& dual_points,
                         const std::vector<std::vector<int>>& dual_faces,
                         const std::vector<std::array<int, 2>>& struts, const CuttingOptions& options);

/// Thresholds of the node and strut conditions (input units / fractions).
struct FabricationLimits {
  /// Two dual nodes joined by a dual edge and not merged (not bitwise equal) must be at least
  /// this far apart: max(the merge threshold, the node diameter).
  double min_node_distance = 0;
  /// No strut shorter than this fraction of the mean strut length.
  double min_strut_fraction = 0.1;
  double planarity_tolerance = 1e-9;
};

/// The fabrication conditions of a space frame, recomputed from its coordinates with code that
/// the algorithm does not use (core's planarity measure, planar::simple_polygon() for simple
/// faces and planar::intersecting_face_pairs() for face pairs of the welded dual layer,
/// verify_layer_clearance() for the layers and struts): "planar_dual_faces" (face),
/// "simple_dual_faces" (face), "no_dual_self_intersections" (face_pair), "layers_apart" (dual
/// face / primal triangle pairs), "struts_clear" (strut), "distinct_nodes" (node_pair, dual node
/// ids as in nodes.csv), "strut_length" (strut, ids as in struts.csv). `struts`: (primal vertex,
/// dual point).
FabricationReport verify_space_frame(const PolyMesh& primal, const PolygonSoup& dual,
                                     const std::vector<std::array<int, 2>>& struts,
                                     const FabricationLimits& limits);

}  // namespace facet::spaceframe
