// P3P reconstruction (Section 7.4) against random poses, and the angle map of Eq. 7.3.
#include <gtest/gtest.h>

#include <random>

#include "facet/pointfold/pyramid.h"

using namespace facet;
using namespace facet::pointfold;

TEST(AngleMap, RegularPyramid) {
  // The apex (2/3)(1,1,1), mirror of the origin in the base plane x + y + z = 1, sees the
  // corners of this equilateral triangle at right angles (the corner of a cube).
  const BaseTriangle t = BaseTriangle::from_corners({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  const Vec3 apex = Vec3(1, 1, 1) * (2.0 / 3.0);
  EXPECT_NEAR(t.normal.dot(apex - t.v[0]), 1 / std::sqrt(3.0), 1e-15);
  for (double alpha : apex_angles(t, apex)) EXPECT_NEAR(alpha, M_PI / 2, 1e-15);
  const auto rotated = apex_angles(t.rotated(1), apex);
  for (double alpha : rotated) EXPECT_NEAR(alpha, M_PI / 2, 1e-15);
}

TEST(AngleMap, CyclicOrderingPermutesTheTriplet) {
  const BaseTriangle t = BaseTriangle::from_corners({0, 0, 0}, {1.3, 0.1, 0}, {0.4, 0.9, 0.1});
  const Vec3 apex = (t.v[0] + t.v[1] + t.v[2]) / 3 + 0.2 * t.normal;
  const auto a0 = apex_angles(t, apex), a1 = apex_angles(t.rotated(1), apex), a2 = apex_angles(t.rotated(2), apex);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(a1[i], a0[(i + 1) % 3]);
    EXPECT_DOUBLE_EQ(a2[i], a0[(i + 2) % 3]);
  }
}

TEST(AngleMap, JacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    const BaseTriangle t = BaseTriangle::from_corners(Vec3(0, 0, 0), Vec3(1 + 0.3 * u(rng), 0.2 * u(rng), 0),
                                                      Vec3(0.4 + 0.3 * u(rng), 0.9 + 0.3 * u(rng), 0));
    const Vec3 a = (t.v[0] + t.v[1] + t.v[2]) / 3 + Vec3(0.2 * u(rng), 0.2 * u(rng), 0.15 + 0.4 * (u(rng) + 1));
    const Eigen::Matrix3d jac = apex_angles_jacobian(t, a);
    const double h = 1e-6;
    for (int d = 0; d < 3; ++d) {
      Vec3 e = Vec3::Zero();
      e[d] = h;
      const auto p = apex_angles(t, a + e), m = apex_angles(t, a - e);
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(jac(r, d), (p[r] - m[r]) / (2 * h), 1e-6 * (1 + std::abs(jac(r, d))));
    }
  }
}

TEST(Quartic, KnownRoots) {
  // (x - 1)(x - 2)(x + 3)(x - 0.5) = x^4 - 0.5x^3 - 7x^2 + 9.5x - 3
  auto roots = real_roots_quartic({-3, 9.5, -7, -0.5, 1});
  std::sort(roots.begin(), roots.end());
  ASSERT_EQ(roots.size(), 4u);
  EXPECT_NEAR(roots[0], -3, 1e-14);
  EXPECT_NEAR(roots[1], 0.5, 1e-14);
  EXPECT_NEAR(roots[2], 1, 1e-14);
  EXPECT_NEAR(roots[3], 2, 1e-14);
  EXPECT_EQ(real_roots_quartic({1, 0, 1, 0, 0}).size(), 0u);  // x^2 + 1: no real root
  ASSERT_EQ(real_roots_quartic({-2, 1, 0, 0, 0}).size(), 1u);   // degenerate: linear
}

TEST(P3P, RecoversRandomPosesTo1e9) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  int tested = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const BaseTriangle t = BaseTriangle::from_corners({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)},
                                                      {u(rng), u(rng), u(rng)});
    const double size = std::max({(t.v[0] - t.v[1]).norm(), (t.v[1] - t.v[2]).norm(), (t.v[2] - t.v[0]).norm()});
    const double area = 0.5 * (t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]).norm();
    if (area < 0.05 * size * size) continue;  // skip slivers
    // Apex above the triangle, over a point near it, at 5%..60% of its size.
    const Vec3 centre = (t.v[0] + t.v[1] + t.v[2]) / 3;
    const Vec3 apex = centre + 0.3 * size * Vec3(u(rng), u(rng), u(rng)) +
                      (0.05 + 0.55 * (u(rng) + 1) / 2) * size * t.normal;
    if (t.normal.dot(apex - t.v[0]) <= 0.02 * size) continue;
    const auto alpha = apex_angles(t, apex);
    const auto solutions = reconstruct_apexes(t, alpha);
    ASSERT_FALSE(solutions.empty()) << "trial " << trial;
    double best = 1e300;
    for (const Vec3& s : solutions) {
      best = std::min(best, (s - apex).norm());
      // Every returned solution reproduces the angles and lies above the base.
      const auto back = apex_angles(t, s);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], alpha[k], 1e-9);
      EXPECT_GE(t.normal.dot(s - t.v[0]), 0.0);
    }
    EXPECT_LT(best, 1e-9 * size) << "trial " << trial;
    ++tested;
  }
  EXPECT_GT(tested, 500);
}
