#pragma once
// Parachutes (Section 7.2): the angular validity volumes AVV = alpha(VV) in A^3, discretized by
// a hierarchy of sub-prisms (1-to-4 splits of the VV's triangle, indexed row by row as in
// Figure 7.6) whose images are enclosed conservatively, and the prism-cell overlap test.
#include <array>
#include <cmath>
#include <cstdint>

#include "facet/pointfold/pyramid.h"
#include "facet/pointfold/validity.h"

namespace facet::pointfold {

/// Barycentric corners of sub-triangle `index` (0 .. 4^level - 1) at `level` of the 1-to-4
/// refinement of the unit triangle. Row-by-row enumeration: row r (0 = the apex row at corner 0)
/// holds triangles r^2 .. r^2 + 2r; even positions point "up" (like the parent), odd "down".
std::array<Vec3, 3> subtriangle_barycentric(int level, std::uint32_t index);
/// The four children of sub-triangle `index` at `level` (indices at level + 1).
std::array<std::uint32_t, 4> subtriangle_children(int level, std::uint32_t index);

/// A VV in parametric form: the clipped prism is the convex hull of its bottom cross-section
/// (at height h - eps) and its top cross-section (at h + eps, or lower where the clipping
/// planes close the prism); point(lambda, t) = (1-t) bottom(lambda) + t top(lambda).
struct PrismVolume {
  std::array<Vec3, 3> bottom, top;
  bool empty = true;
  Vec3 point(const Vec3& lambda, double t) const;
  Vec3 centroid() const;
};

/// The parametric prism of a VV (its cross-sections by the two offset planes and the three
/// side planes). Empty if even the bottom cross-section is inverted.
PrismVolume prism_volume(const ValidityVolume& vv);

/// A sub-prism's image in A^3, enclosed conservatively: the image lies in conv(corners) dilated
/// by `margin` in the max-norm, where corners are the first-order (Jacobian) images of the six
/// sub-prism corners about its centre and `margin` bounds the second-order remainder, taken as
/// twice the largest remainder over 30 samples of the sub-prism plus 1e-12 (Section 7.2 shifts
/// its tangent planes to the maximum of several samples in the same spirit).
struct AnglePrism {
  std::array<Vec3, 6> corners;
  double margin = 0;
  Vec3 lo, hi;  ///< bounding box of the dilated hull
  /// Separating-axis candidates of the hull itself (normals of the 20 corner triples) with the
  /// hull's projection interval on each, precomputed once per prism.
  std::array<Vec3, 20> normals;
  std::array<double, 20> pmin, pmax;
};

/// Bounding box [lo, hi] of conv(corners) dilated by `margin` (max-norm).
void dilated_bounds(const std::array<Vec3, 6>& corners, double margin, Vec3& lo, Vec3& hi);

/// The enclosure with hull `corners` dilated by `margin`: fills the bounding box and the hull's
/// separating-axis candidates (what angle_prism() does after computing corners and margin).
AnglePrism enclosure_from_corners(const std::array<Vec3, 6>& corners, double margin);

/// atan2(y, x) for y >= 0 (an angle in [0, pi] from its scaled sine and cosine), by a rational
/// approximation (Cephes atan) within a few ulp of std::atan2 and about 3x faster; the
/// enclosures use it (their margin absorbs the difference, see angle_prism).
inline double angle_from_sin_cos(double y, double x) {
  // Cephes atan (rational approximation on |t| <= 0.66 after reduction), folded to [0, pi]:
  // t = min/max of |x| and y in [0, 1]; t > 0.66 reduced by atan t = pi/4 + atan((t-1)/(t+1)).
  const double ax = std::abs(x);
  const bool swap = y > ax;
  const double num = swap ? ax : y, den = swap ? y : ax;
  if (den == 0) return 0.0;  // degenerate (both zero)
  double t = num / den, offset = 0;
  if (t > 0.66) {
    offset = M_PI_4;
    t = (t - 1) / (t + 1);
  }
  const double z = t * t;
  const double p = (((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
                    1.228866684490136173410e2) * z - 6.485021904942025371773e1;
  const double q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
                    4.853903996359136964868e2) * z + 1.945506571482613964425e2;
  double a = offset + (t + t * z * p / q);
  if (swap) a = M_PI_2 - a;
  if (x < 0) a = M_PI - a;
  return a;
}

/// Enclosure of alpha_ordering(sub-prism) for sub-triangle (level, index) of `prism`.
AnglePrism angle_prism(const PrismVolume& prism, const BaseTriangle& ordered_base, int level,
                       std::uint32_t index);
/// Only its hull corners and margin (what octant_mask() needs; no separating axes).
void angle_prism_hull(const PrismVolume& prism, const BaseTriangle& ordered_base, int level, std::uint32_t index,
                      std::array<Vec3, 6>& corners, double& margin);

/// Whether the dilated hull of `p` meets the axis-aligned box [lo, hi], by the separating axis
/// theorem for two convex polytopes (box normals, normals of every corner triple, and cross
/// products of every corner pair with the box axes: a superset of the exact axis set).
bool overlaps(const AnglePrism& p, const Vec3& lo, const Vec3& hi);

/// The same test against the eight octants of a cell at once: child c (bit 0: x, bit 1: y,
/// bit 2: z set for the upper half) is the box [lo[c], hi[c]], all of one size. Returns the
/// bit mask of the children the dilated hull meets. Each axis' projection of the hull is
/// computed once for all eight boxes, and the box axes (the first test) only need the halves.
std::uint8_t overlaps_octants(const AnglePrism& p, const std::array<Vec3, 8>& lo, const std::array<Vec3, 8>& hi);

/// The same mask from the hull corners and margin alone (no precomputed axes): octants holding
/// a corner, or whose centre lies in a tetrahedron of the corners, are accepted without a
/// separating axis; the separating axes of the rest are built only when needed.
std::uint8_t octant_mask(const std::array<Vec3, 6>& corners, double margin, const std::array<Vec3, 8>& lo,
                         const std::array<Vec3, 8>& hi);

/// octant_mask() for a frustum: corners 0-2 and 3-5 are triangles with parallel corresponding
/// edges (3-4 parallel to 0-1, ...), as every sub-prism enclosure is (the VV's cross-sections by
/// the offset planes are homothetic, and the Jacobian map is affine). Its exact separating axes
/// are 4 face normals and 6 edge directions x 3 box axes: 22 instead of 65.
std::uint8_t octant_mask_frustum(const std::array<Vec3, 6>& corners, double margin, const std::array<Vec3, 8>& lo,
                                 const std::array<Vec3, 8>& hi);

}  // namespace facet::pointfold
