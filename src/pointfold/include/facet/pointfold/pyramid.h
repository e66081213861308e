#pragma once
// Pyramids over base triangles: the angle map of Eq. 7.3 and its inverse, the perspective-
// three-point (P3P) problem of Section 7.4.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "facet/core/mesh.h"

namespace facet::pointfold {

/// A base triangle T with corners v0, v1, v2 (counter-clockwise about `normal`).
struct BaseTriangle {
  std::array<Vec3, 3> v;
  Vec3 normal;  ///< unit face normal, (v1 - v0) x (v2 - v0) normalized
  static BaseTriangle from_corners(const Vec3& a, const Vec3& b, const Vec3& c);
  /// The same triangle with its corners cycled by `shift` (0, 1, 2): v'_i = v_{(i+shift) mod 3}.
  BaseTriangle rotated(int shift) const;
};

/// An apex angle triplet alpha in A^3 = [0, pi]^3 (radians): alpha_i is the angle between the
/// crease vectors u_i = v_i - a and u_{i+1} (Eq. 7.3). It identifies a trihedron (a die).
using AngleTriplet = std::array<double, 3>;

/// Eq. 7.3: the apex angles of the pyramid with apex `a` over `t`.
AngleTriplet apex_angles(const BaseTriangle& t, const Vec3& a);

/// Jacobian d alpha / d a of Eq. 7.3 (rows: alpha_i, columns: apex coordinates). With
/// u0 = v_i - a, u1 = v_{i+1} - a and unit vectors e0, e1: d alpha_i / d u0 =
/// -(e1 - cos alpha_i e0) / (|u0| sin alpha_i), symmetrically for u1, and d/da = -(d/du0 + d/du1).
Eigen::Matrix3d apex_angles_jacobian(const BaseTriangle& t, const Vec3& a);

/// Section 7.4: every apex `a` above `t` (normal side) whose apex angles equal `alpha`, from the
/// real roots of Grunert's P3P quartic [FB81], each polished by Newton steps on the three
/// law-of-cosines equations. Solutions that do not reproduce `alpha` to `angle_tolerance`
/// (radians) are dropped; the rest are returned without duplicates. Validity is the caller's
/// business (valid(T, a)).
std::vector<Vec3> reconstruct_apexes(const BaseTriangle& t, const AngleTriplet& alpha,
                                     double angle_tolerance = 1e-9);

/// Real roots of c[4] x^4 + c[3] x^3 + c[2] x^2 + c[1] x + c[0] (any leading coefficient,
/// degenerating gracefully to lower degrees), each refined by Newton's method.
std::vector<double> real_roots_quartic(const std::array<double, 5>& c);

}  // namespace facet::pointfold
