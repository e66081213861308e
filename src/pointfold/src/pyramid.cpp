#include "facet/pointfold/pyramid.h"

#include <unsupported/Eigen/Polynomials>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace facet::pointfold {

BaseTriangle BaseTriangle::from_corners(const Vec3& a, const Vec3& b, const Vec3& c) {
  BaseTriangle t;
  t.v = {a, b, c};
  t.normal = (b - a).cross(c - a).normalized();
  return t;
}

BaseTriangle BaseTriangle::rotated(int shift) const {
  BaseTriangle t;
  for (int i = 0; i < 3; ++i) t.v[i] = v[(i + shift) % 3];
  t.normal = normal;
  return t;
}

AngleTriplet apex_angles(const BaseTriangle& t, const Vec3& a) {
  AngleTriplet alpha;
  for (int i = 0; i < 3; ++i) {
    const Vec3 u0 = t.v[i] - a, u1 = t.v[(i + 1) % 3] - a;
    // atan2 of |cross| and dot is accurate for small and for obtuse angles alike.
    alpha[i] = std::atan2(u0.cross(u1).norm(), u0.dot(u1));
  }
  return alpha;
}

Eigen::Matrix3d apex_angles_jacobian(const BaseTriangle& t, const Vec3& a) {
  Eigen::Matrix3d jac;
  for (int r = 0; r < 3; ++r) {
    const Vec3 u0 = t.v[r] - a, u1 = t.v[(r + 1) % 3] - a;
    const double l0 = u0.norm(), l1 = u1.norm();
    const Vec3 e0 = u0 / l0, e1 = u1 / l1;
    const double c = e0.dot(e1), s = std::max(e0.cross(e1).norm(), 1e-300);
    const Vec3 d0 = -(e1 - c * e0) / (l0 * s), d1 = -(e0 - c * e1) / (l1 * s);
    jac.row(r) = -(d0 + d1).transpose();
  }
  return jac;
}

std::vector<double> real_roots_quartic(const std::array<double, 5>& c) {
  double scale = 0;
  for (double x : c) scale = std::max(scale, std::abs(x));
  if (scale == 0) return {};
  int degree = 4;
  while (degree > 0 && std::abs(c[degree]) <= 1e-14 * scale) --degree;
  if (degree == 0) return {};
  std::array<double, 5> coefficients{};
  for (int k = 0; k <= degree; ++k) coefficients[k] = c[k] / scale;
  std::vector<double> roots;
  roots.reserve(degree);
  // Keep near-real roots: double roots come out as pairs with a small imaginary part.
  auto keep = [&](const auto& solver) {
    for (int k = 0; k < solver.roots().size(); ++k) {
      const auto z = solver.roots()[k];
      if (std::abs(z.imag()) <= 1e-6 * std::max(1.0, std::abs(z.real()))) roots.push_back(z.real());
    }
  };
  if (degree == 1) {
    roots.push_back(-coefficients[0] / coefficients[1]);
  } else if (degree == 4) {
    // The usual case (Grunert's quartic): the fixed-size solver needs no heap allocation.
    const Eigen::Matrix<double, 5, 1> poly(coefficients.data());
    keep(Eigen::PolynomialSolver<double, 4>(poly));
  } else {
    Eigen::VectorXd poly(degree + 1);
    for (int k = 0; k <= degree; ++k) poly[k] = coefficients[k];
    keep(Eigen::PolynomialSolver<double, Eigen::Dynamic>(poly));
  }
  auto eval = [&](double x, double& derivative) {
    double p = 0, dp = 0;
    for (int k = degree; k >= 0; --k) {
      dp = dp * x + p;
      p = p * x + coefficients[k];
    }
    derivative = dp;
    return p;
  };
  for (double& x : roots) {
    for (int it = 0; it < 8; ++it) {
      double d;
      const double p = eval(x, d);
      if (d == 0) break;
      const double step = p / d;
      x -= step;
      if (std::abs(step) <= 1e-16 * std::max(1.0, std::abs(x))) break;
    }
  }
  return roots;
}

namespace {

/// Apex above the base from its distances s to the corners (trilateration), or nothing.
bool apex_from_distances(const BaseTriangle& t, const Vec3& s, Vec3& apex) {
  const Vec3 e0 = t.v[1] - t.v[0];
  const double d = e0.norm();
  const Vec3 ex = e0 / d;
  const Vec3 w = t.v[2] - t.v[0];
  const double i = ex.dot(w);
  const Vec3 ey = (w - i * ex).normalized();
  const double j = ey.dot(w);
  const double x = (s[0] * s[0] - s[1] * s[1] + d * d) / (2 * d);
  const double y = (s[0] * s[0] - s[2] * s[2] + i * i + j * j) / (2 * j) - i * x / j;
  double z2 = s[0] * s[0] - x * x - y * y;
  const double size = std::max({d, w.norm(), s.maxCoeff()});
  if (z2 < -1e-9 * size * size) return false;
  const double z = std::sqrt(std::max(0.0, z2));
  apex = t.v[0] + x * ex + y * ey + z * ex.cross(ey);
  return true;
}

/// Newton steps on the law-of-cosines system F_k(s) = s_i^2 + s_j^2 - 2 s_i s_j cos(alpha_k) - d_k^2.
void polish_distances(Vec3& s, const std::array<double, 3>& cosines, const std::array<double, 3>& d2) {
  for (int it = 0; it < 10; ++it) {
    Vec3 f;
    Eigen::Matrix3d jac = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const int i = k, j = (k + 1) % 3;
      f[k] = s[i] * s[i] + s[j] * s[j] - 2 * s[i] * s[j] * cosines[k] - d2[k];
      jac(k, i) = 2 * s[i] - 2 * s[j] * cosines[k];
      jac(k, j) = 2 * s[j] - 2 * s[i] * cosines[k];
    }
    const Vec3 step = jac.fullPivLu().solve(f);
    if (!step.allFinite()) return;
    s -= step;
    if (step.norm() <= 1e-15 * s.norm()) return;
  }
}

}  // namespace

std::vector<Vec3> reconstruct_apexes(const BaseTriangle& t, const AngleTriplet& alpha, double angle_tolerance) {
  // Grunert's formulation (notation of Haralick et al. 1994): s1 = u s0, s2 = v s0, with
  // a = |v1 - v2|, b = |v0 - v2|, c = |v0 - v1| and the ray angles
  // cos_a = angle(u1, u2) = alpha_1, cos_b = angle(u0, u2) = alpha_2, cos_g = angle(u0, u1) = alpha_0.
  const double a2 = (t.v[1] - t.v[2]).squaredNorm();
  const double b2 = (t.v[0] - t.v[2]).squaredNorm();
  const double c2 = (t.v[0] - t.v[1]).squaredNorm();
  const double ca = std::cos(alpha[1]), cb = std::cos(alpha[2]), cg = std::cos(alpha[0]);
  const double p = (a2 - c2) / b2, q = (a2 + c2) / b2;
  std::array<double, 5> coef;
  coef[4] = (p - 1) * (p - 1) - 4 * c2 / b2 * ca * ca;
  coef[3] = 4 * (p * (1 - p) * cb - (1 - q) * ca * cg + 2 * c2 / b2 * ca * ca * cb);
  coef[2] = 2 * (p * p - 1 + 2 * p * p * cb * cb + 2 * (b2 - c2) / b2 * ca * ca - 4 * q * ca * cb * cg +
                 2 * (b2 - a2) / b2 * cg * cg);
  coef[1] = 4 * (-p * (1 + p) * cb + 2 * a2 / b2 * cg * cg * cb - (1 - q) * ca * cg);
  coef[0] = (1 + p) * (1 + p) - 4 * a2 / b2 * cg * cg;

  const std::array<double, 3> cosines{std::cos(alpha[0]), std::cos(alpha[1]), std::cos(alpha[2])};
  const std::array<double, 3> d2{c2, a2, b2};  // |v0-v1|^2, |v1-v2|^2, |v2-v0|^2
  std::vector<Vec3> apexes;
  for (double v : real_roots_quartic(coef)) {
    if (v <= 0) continue;
    const double denominator = 2 * (cg - v * ca);
    if (std::abs(denominator) < 1e-14) continue;
    const double u = ((p - 1) * v * v - 2 * p * cb * v + 1 + p) / denominator;
    if (u <= 0) continue;
    const double s0sq = b2 / (1 + v * v - 2 * v * cb);
    if (!(s0sq > 0)) continue;
    const double s0 = std::sqrt(s0sq);
    Vec3 s(s0, u * s0, v * s0);
    polish_distances(s, cosines, d2);
    if (!(s.minCoeff() > 0)) continue;
    Vec3 apex;
    if (!apex_from_distances(t, s, apex)) continue;
    const AngleTriplet check = apex_angles(t, apex);
    bool ok = true;
    for (int k = 0; k < 3; ++k) ok &= std::abs(check[k] - alpha[k]) <= angle_tolerance;
    if (!ok) continue;
    const double size = std::sqrt(std::max({a2, b2, c2}));
    const bool duplicate = std::any_of(apexes.begin(), apexes.end(),
                                       [&](const Vec3& other) { return (other - apex).norm() <= 1e-9 * size; });
    if (!duplicate) apexes.push_back(apex);
  }
  return apexes;
}

}  // namespace facet::pointfold
