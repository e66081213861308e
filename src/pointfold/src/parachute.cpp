#include "facet/pointfold/parachute.h"

#include <Eigen/Dense>
#include <cmath>

namespace facet::pointfold {

namespace {
/// Lattice point (row i, column j), 0 <= j <= i <= n, of the n-subdivided unit triangle.
Vec3 lattice(int i, int j, int n) {
  return {1.0 - double(i) / n, double(i - j) / n, double(j) / n};
}
}  // namespace

std::array<Vec3, 3> subtriangle_barycentric(int level, std::uint32_t index) {
  const int n = 1 << level;
  const int r = static_cast<int>(std::sqrt(static_cast<double>(index)));
  int row = r;
  while (static_cast<std::uint32_t>(row * row) > index) --row;
  while (static_cast<std::uint32_t>((row + 1) * (row + 1)) <= index) ++row;
  const int k = static_cast<int>(index) - row * row;
  if (k % 2 == 0) {
    const int j = k / 2;
    return {lattice(row, j, n), lattice(row + 1, j, n), lattice(row + 1, j + 1, n)};
  }
  const int j = (k - 1) / 2;
  return {lattice(row, j, n), lattice(row + 1, j + 1, n), lattice(row, j + 1, n)};
}

std::array<std::uint32_t, 4> subtriangle_children(int level, std::uint32_t index) {
  (void)level;
  int row = static_cast<int>(std::sqrt(static_cast<double>(index)));
  while (static_cast<std::uint32_t>(row * row) > index) --row;
  while (static_cast<std::uint32_t>((row + 1) * (row + 1)) <= index) ++row;
  const std::uint32_t k = index - static_cast<std::uint32_t>(row * row);
  const std::uint32_t r0 = 2 * row, r1 = 2 * row + 1;
  const std::uint32_t base0 = r0 * r0, base1 = r1 * r1;
  if (k % 2 == 0) {
    const std::uint32_t j = k / 2;
    return {base0 + 4 * j, base1 + 4 * j, base1 + 4 * j + 1, base1 + 4 * j + 2};
  }
  const std::uint32_t j = (k - 1) / 2;
  return {base0 + 4 * j + 1, base0 + 4 * j + 2, base0 + 4 * j + 3, base1 + 4 * j + 3};
}

Vec3 PrismVolume::point(const Vec3& lambda, double t) const {
  const Vec3 b = lambda[0] * bottom[0] + lambda[1] * bottom[1] + lambda[2] * bottom[2];
  const Vec3 u = lambda[0] * top[0] + lambda[1] * top[1] + lambda[2] * top[2];
  return (1 - t) * b + t * u;
}

Vec3 PrismVolume::centroid() const { return point(Vec3::Constant(1.0 / 3), 0.5); }

namespace {

double signed_area(const std::array<Vec3, 3>& c, const Vec3& n) {
  return 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).dot(n);
}

}  // namespace

PrismVolume prism_volume(const ValidityVolume& vv) {
  PrismVolume p;
  const double z0 = vv.height - vv.tolerance, z1 = vv.height + vv.tolerance;
  const double base_area = signed_area(vv.base.v, vv.base.normal);
  const double tiny = 1e-12 * std::abs(base_area);
  p.bottom = cross_section(vv, z0);
  if (!(signed_area(p.bottom, vv.base.normal) > tiny)) return p;  // empty
  double top = z1;
  if (!(signed_area(cross_section(vv, z1), vv.base.normal) > tiny)) {
    // The side planes close the prism below h + eps: cut it where the section vanishes.
    double lo = z0, hi = z1;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (signed_area(cross_section(vv, mid), vv.base.normal) > tiny ? lo : hi) = mid;
    }
    top = lo;
  }
  p.top = cross_section(vv, top);
  p.empty = false;
  return p;
}

namespace {

/// apex_angles() with angle_from_sin_cos() instead of std::atan2 (the enclosures' hot spot).
Vec3 fast_apex_angles(const BaseTriangle& t, const Vec3& a) {
  const Vec3 u[3] = {t.v[0] - a, t.v[1] - a, t.v[2] - a};
  Vec3 alpha;
  for (int i = 0; i < 3; ++i) {
    const Vec3& u0 = u[i];
    const Vec3& u1 = u[(i + 1) % 3];
    alpha[i] = angle_from_sin_cos(u0.cross(u1).norm(), u0.dot(u1));
  }
  return alpha;
}

}  // namespace

void angle_prism_hull(const PrismVolume& prism, const BaseTriangle& base, int level, std::uint32_t index,
                      std::array<Vec3, 6>& image, double& margin) {
  const auto lambda = subtriangle_barycentric(level, index);
  std::array<Vec3, 6> corners;
  for (int k = 0; k < 3; ++k) {
    corners[k] = prism.point(lambda[k], 0.0);
    corners[k + 3] = prism.point(lambda[k], 1.0);
  }
  Vec3 centre = Vec3::Zero();
  for (const auto& c : corners) centre += c / 6.0;
  const Vec3 alpha_centre = fast_apex_angles(base, centre);
  const Eigen::Matrix3d jac = apex_angles_jacobian(base, centre);
  for (int k = 0; k < 6; ++k) image[k] = alpha_centre + jac * (corners[k] - centre);
  // Remainder bound from samples: 3 heights x 10 barycentric points (corners, edge thirds, centre).
  double remainder = 0;
  for (int ti = 0; ti <= 2; ++ti) {
    const double t = ti / 2.0;
    for (int i = 0; i <= 3; ++i)
      for (int j = 0; j <= 3 - i; ++j) {
        const Vec3 l(i / 3.0, j / 3.0, (3 - i - j) / 3.0);
        const Vec3 bary = l[0] * lambda[0] + l[1] * lambda[1] + l[2] * lambda[2];
        const Vec3 p = prism.point(bary, t);
        const Vec3 linear = alpha_centre + jac * (p - centre);
        remainder = std::max(remainder, (fast_apex_angles(base, p) - linear).cwiseAbs().maxCoeff());
      }
  }
  margin = 2 * remainder + 1e-12;
}

AnglePrism angle_prism(const PrismVolume& prism, const BaseTriangle& base, int level, std::uint32_t index) {
  std::array<Vec3, 6> image;
  double margin = 0;
  angle_prism_hull(prism, base, level, index, image, margin);
  return enclosure_from_corners(image, margin);
}

namespace {

/// e x unit_d (d = 0, 1, 2), written out: the SAT axes of a hull edge against the box axes.
Vec3 cross_unit(const Vec3& e, int d) {
  if (d == 0) return Vec3(0, e.z(), -e.y());
  if (d == 1) return Vec3(-e.z(), 0, e.x());
  return Vec3(e.y(), -e.x(), 0);
}

/// The interval of the corners projected on `axis`.
void project(const std::array<Vec3, 6>& corners, const Vec3& axis, double& pmin, double& pmax) {
  pmin = std::numeric_limits<double>::infinity(), pmax = -pmin;
  for (const auto& q : corners) {
    const double s = axis.dot(q);
    pmin = std::min(pmin, s);
    pmax = std::max(pmax, s);
  }
}

}  // namespace

void dilated_bounds(const std::array<Vec3, 6>& corners, double margin, Vec3& lo, Vec3& hi) {
  lo = hi = corners[0];
  for (const auto& c : corners) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  lo -= Vec3::Constant(margin);
  hi += Vec3::Constant(margin);
}

AnglePrism enclosure_from_corners(const std::array<Vec3, 6>& corners, double margin) {
  AnglePrism out;
  out.corners = corners;
  out.margin = margin;
  dilated_bounds(corners, margin, out.lo, out.hi);
  int t = 0;
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b)
      for (int c = b + 1; c < 6; ++c, ++t) {
        out.normals[t] = (out.corners[b] - out.corners[a]).cross(out.corners[c] - out.corners[a]);
        project(out.corners, out.normals[t], out.pmin[t], out.pmax[t]);
      }
  return out;
}

bool overlaps(const AnglePrism& p, const Vec3& lo_in, const Vec3& hi_in) {
  // Box axes first (cheap and most often separating): the dilated bounding box test.
  for (int d = 0; d < 3; ++d) {
    if (p.hi[d] < lo_in[d] || p.lo[d] > hi_in[d]) return false;
  }
  // The hull dilated by `margin` (max-norm) meets the box iff the hull meets the box dilated
  // by `margin`; SAT over hull face normals and hull-edge x box-axis directions.
  const Vec3 lo = lo_in - Vec3::Constant(p.margin), hi = hi_in + Vec3::Constant(p.margin);
  const Vec3 centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  for (int t = 0; t < 20; ++t) {
    const Vec3& n = p.normals[t];
    const double c = n.dot(centre), r = half.dot(n.cwiseAbs());
    const double slack = 1e-12 * (std::abs(c) + r + std::abs(p.pmin[t]) + std::abs(p.pmax[t]));
    if (p.pmin[t] > c + r + slack || p.pmax[t] < c - r - slack) return false;
  }
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b) {
      const Vec3 e = p.corners[b] - p.corners[a];
      for (int d = 0; d < 3; ++d) {
        const Vec3 axis = cross_unit(e, d);
        double pmin, pmax;
        project(p.corners, axis, pmin, pmax);
        const double c = axis.dot(centre), r = half.dot(axis.cwiseAbs());
        const double slack = 1e-12 * (std::abs(c) + r + std::abs(pmin) + std::abs(pmax));
        if (pmin > c + r + slack || pmax < c - r - slack) return false;
      }
    }
  return true;
}

std::uint8_t overlaps_octants(const AnglePrism& p, const std::array<Vec3, 8>& lo_in, const std::array<Vec3, 8>& hi_in) {
  return octant_mask(p.corners, p.margin, lo_in, hi_in);
}

namespace {

/// Signed volume (x6) of the tetrahedron (a, b, c, d).
double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) { return (b - a).cross(c - a).dot(d - a); }

std::uint8_t octant_mask_impl(const std::array<Vec3, 6>& corners, double margin, const std::array<Vec3, 8>& lo_in,
                              const std::array<Vec3, 8>& hi_in, bool frustum) {
  Vec3 plo, phi;
  dilated_bounds(corners, margin, plo, phi);
  std::uint8_t mask = 0;
  for (int c = 0; c < 8; ++c) {
    bool in = true;
    for (int d = 0; d < 3 && in; ++d) in = !(phi[d] < lo_in[c][d] || plo[d] > hi_in[c][d]);
    if (in) mask |= static_cast<std::uint8_t>(1u << c);
  }
  if (!mask) return 0;
  // Exact accepts first (they decide most octants without any separating axis): an octant
  // holding a hull corner (box dilated by the margin), or whose centre lies in one of three
  // tetrahedra of the corners (inside the hull), meets the dilated hull.
  std::uint8_t sure = 0;
  for (int c = 0; c < 8; ++c) {
    if (!(mask & (1u << c))) continue;
    for (int k = 0; k < 6; ++k) {
      bool in = true;
      for (int d = 0; d < 3 && in; ++d) in = corners[k][d] >= lo_in[c][d] - margin && corners[k][d] <= hi_in[c][d] + margin;
      if (in) {
        sure |= static_cast<std::uint8_t>(1u << c);
        break;
      }
    }
  }
  if (sure == mask) return mask;
  static constexpr int kTetra[3][4] = {{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 5}};
  for (const auto& t : kTetra) {
    const Vec3 &a = corners[t[0]], &b = corners[t[1]], &cc = corners[t[2]], &d = corners[t[3]];
    const double volume = orient(a, b, cc, d);
    if (volume == 0) continue;
    for (int c = 0; c < 8; ++c) {
      if (!(mask & ~sure & (1u << c))) continue;
      const Vec3 q = 0.5 * (lo_in[c] + hi_in[c]);
      // q inside iff each sub-volume, q replacing one vertex, has the sign of the whole.
      const double s[4] = {orient(q, b, cc, d), orient(a, q, cc, d), orient(a, b, q, d), orient(a, b, cc, q)};
      bool inside = true;
      for (double v : s) inside &= volume > 0 ? v >= 0 : v <= 0;
      if (inside) sure |= static_cast<std::uint8_t>(1u << c);
    }
  }
  std::uint8_t open = mask & ~sure;
  if (!open) return mask;
  // Separating axis theorem on the undecided octants: the same axes as overlaps() (normals
  // of every corner triple, hull edges x box axes), each hull projection computed once.
  std::array<Vec3, 8> centre;
  for (int c = 0; c < 8; ++c) centre[c] = 0.5 * (lo_in[c] + hi_in[c]);
  const Vec3 half = 0.5 * (hi_in[0] - lo_in[0]) + Vec3::Constant(margin);
  auto test_axis = [&](const Vec3& n) {
    double pmin, pmax;
    project(corners, n, pmin, pmax);
    const double r = half.dot(n.cwiseAbs());
    for (int c = 0; c < 8; ++c) {
      if (!(open & (1u << c))) continue;
      const double cc = n.dot(centre[c]);
      const double slack = 1e-12 * (std::abs(cc) + r + std::abs(pmin) + std::abs(pmax));
      if (pmin > cc + r + slack || pmax < cc - r - slack) open &= static_cast<std::uint8_t>(~(1u << c));
    }
  };
  if (frustum) {
    // The exact axis set of a frustum (parallel end triangles): its 4 face directions and its
    // 6 edge directions x the box axes.
    const std::array<Vec3, 6> e = {corners[1] - corners[0], corners[2] - corners[1], corners[0] - corners[2],
                                   corners[3] - corners[0], corners[4] - corners[1], corners[5] - corners[2]};
    test_axis(e[0].cross(e[1]));
    for (int k = 0; k < 3 && open; ++k) test_axis(e[k].cross(e[k + 3]));
    for (int k = 0; k < 6 && open; ++k)
      for (int d = 0; d < 3 && open; ++d) test_axis(cross_unit(e[k], d));
    return sure | open;
  }
  for (int a = 0; a < 6 && open; ++a)
    for (int b = a + 1; b < 6 && open; ++b)
      for (int c = b + 1; c < 6 && open; ++c) test_axis((corners[b] - corners[a]).cross(corners[c] - corners[a]));
  for (int a = 0; a < 6 && open; ++a)
    for (int b = a + 1; b < 6 && open; ++b) {
      const Vec3 e = corners[b] - corners[a];
      for (int d = 0; d < 3 && open; ++d) test_axis(cross_unit(e, d));
    }
  return sure | open;
}

}  // namespace

std::uint8_t octant_mask(const std::array<Vec3, 6>& corners, double margin, const std::array<Vec3, 8>& lo,
                         const std::array<Vec3, 8>& hi) {
  return octant_mask_impl(corners, margin, lo, hi, false);
}

std::uint8_t octant_mask_frustum(const std::array<Vec3, 6>& corners, double margin, const std::array<Vec3, 8>& lo,
                                 const std::array<Vec3, 8>& hi) {
  return octant_mask_impl(corners, margin, lo, hi, true);
}

}  // namespace facet::pointfold
