#pragma once
// Exact intersection test of two convex planar panels of the growing (Section 10.2, "Handling
// Filling Intersections"). Coordinates are exact Zome coordinates (golden field), so every
// predicate is decided without tolerance.
#include <array>

#include "facet/zome/field.h"

namespace facet::zome_panel::detail {

/// A placed panel: corner node ids (equal ids <=> equal positions) and exact corners.
struct PanelGeom {
  int sides = 0;
  std::array<int, 4> ids{};
  std::array<zome::ZVec, 4> z{};
  std::array<std::array<double, 3>, 4> d{};  ///< z as doubles (filter only)
  std::array<double, 3> lo{}, hi{};          ///< bounding box of d
};
PanelGeom make_geom(int sides, const std::array<int, 4>& ids, const std::array<zome::ZVec, 4>& z);

/// True if the closed panels meet anywhere except in shared nodes and shared edges.
/// Panels sharing a node are decided at that node by the angle spans (Figure 10.6: coplanar,
/// the sectors' interiors overlap; otherwise, the intersection axis of the planes lies in both
/// spans), which is exact for convex panels; others by the separating-axis test on exact
/// golden numbers (after a floating-point filter that only ever answers "separated" with a
/// margin far above rounding).
bool panels_intersect(const PanelGeom& p, const PanelGeom& q);

/// Ball clearance (the strut-ball condition of `facet zome check`): some corner of one panel
/// lies closer than `radius` (b0 units) to an edge of the other (or of itself) that does not
/// end in it. Conservative: decided in doubles with a margin of 1e-9 b0 on the safe side, so a
/// panel pair passing it also passes the exact test. `q` == nullptr tests p alone.
bool ball_clash(const PanelGeom& p, const PanelGeom* q, double radius);

}  // namespace facet::zome_panel::detail
