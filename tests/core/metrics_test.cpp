// Metrics against hand-computed values.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/core/generators.h"
#include "facet/core/metrics.h"
#include "facet/core/surface.h"

using namespace facet;

TEST(Metrics, PlanarQuadIsZero) {
  EXPECT_NEAR(quad_planarity({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}), 0.0, 1e-16);
  // Planar but tilted and non-square.
  const Vec3 n = Vec3(1, 2, 3).normalized();
  const Vec3 u = n.cross(Vec3(0, 0, 1)).normalized(), v = n.cross(u);
  EXPECT_NEAR(quad_planarity(0 * u, 2 * u, 2 * u + 1.5 * v, 0.3 * u + v), 0.0, 1e-15);
}

TEST(Metrics, TwistedQuadHasItsKnownDelta) {
  // Corner (1,1) lifted by h: diagonals (0,0,0)-(1,1,h) and (1,0,0)-(0,1,0).
  // Their distance is h / sqrt(2h^2 + 4); the mean diagonal is (sqrt(2 + h^2) + sqrt(2)) / 2.
  for (double h : {1.0, 0.1, 1e-4}) {
    const double expected = (h / std::sqrt(2 * h * h + 4)) / ((std::sqrt(2 + h * h) + std::sqrt(2.0)) / 2);
    EXPECT_NEAR(quad_planarity({0, 0, 0}, {1, 0, 0}, {1, 1, h}, {0, 1, 0}), expected, 1e-15);
  }
  EXPECT_NEAR(quad_planarity({0, 0, 0}, {1, 0, 0}, {1, 1, 1}, {0, 1, 0}), 0.2595130, 1e-7);
}

TEST(Metrics, PolygonPlanarity) {
  EXPECT_EQ(polygon_planarity({{0, 0, 0}, {1, 0, 0}, {0, 1, 5}}), 0.0);
  // Regular planar pentagon.
  std::vector<Vec3> pentagon;
  for (int k = 0; k < 5; ++k) pentagon.push_back({std::cos(2 * M_PI * k / 5), std::sin(2 * M_PI * k / 5), 2.0});
  EXPECT_NEAR(polygon_planarity(pentagon), 0.0, 1e-15);
  // Unit square with corners at heights +e, -e, +e, -e: the least-squares plane is z = 0
  // (by symmetry), every corner is e away, every edge has length sqrt(1 + 4e^2).
  const double e = 0.05;
  EXPECT_NEAR(polygon_planarity({{0, 0, e}, {1, 0, -e}, {1, 1, e}, {0, 1, -e}}), e / std::sqrt(1 + 4 * e * e), 1e-15);
}

TEST(Metrics, MeshPlanaritySummaries) {
  const PolyMesh grid = generate::twisted_quad_grid(6);
  const auto per_face = face_quad_planarity(grid);
  double max = 0, sum = 0;
  for (auto f : grid.faces()) {
    const auto c = face_corners(grid, f);
    const double d = quad_planarity(c[0], c[1], c[2], c[3]);
    EXPECT_EQ(per_face[f.idx()], d);
    max = std::max(max, d);
    sum += d;
  }
  const PlanarityReport r = planarity(grid);
  EXPECT_EQ(r.quads.count, 36u);
  EXPECT_DOUBLE_EQ(r.quads.max, max);
  EXPECT_NEAR(r.quads.mean, sum / 36, 1e-15);
  EXPECT_EQ(planarity(generate::icosphere(1)).quads.count, 0u);
}

TEST(Metrics, SurfaceDistanceOfTranslatedPlane) {
  // A flat grid and the same grid lifted by dz: every point is exactly dz from the other.
  PolyMesh a = generate::hypar(6, 0.0, true);
  PolyMesh b = a;
  const double dz = 0.01;
  for (auto v : a.vertices()) a.point(v)[2] += dz;
  const SurfaceDistance d = surface_distance(a, b, {2000, 7});
  const double diagonal = std::sqrt(8.0);  // [-1,1]^2 x {0}
  EXPECT_NEAR(d.reference_diagonal, diagonal, 1e-12);
  EXPECT_NEAR(d.hausdorff, dz / diagonal, 1e-12);
  EXPECT_NEAR(d.rms, dz / diagonal, 1e-12);
  EXPECT_NEAR(d.hausdorff_b_to_a, dz / diagonal, 1e-12);
  EXPECT_EQ(d.samples_a, 2000u + a.n_vertices());
  EXPECT_EQ(surface_distance(b, b).hausdorff, 0.0);
}

TEST(Metrics, SurfaceDistanceIsDeterministicForASeed) {
  const PolyMesh a = generate::icosphere(2), b = generate::icosphere(3);
  const auto d1 = surface_distance(a, b, {5000, 3}), d2 = surface_distance(a, b, {5000, 3});
  EXPECT_EQ(d1.hausdorff, d2.hausdorff);
  EXPECT_EQ(d1.rms, d2.rms);
  // A chord of the coarse sphere deviates at most 1 - cos(edge angle / 2) from the unit sphere.
  EXPECT_GT(d1.hausdorff, 0.0);
  EXPECT_LT(d1.hausdorff, 0.05);
}

TEST(Metrics, VertexDisplacement) {
  const PolyMesh a = generate::icosphere(1);
  PolyMesh b = a;
  b.point(b.vertex_handle(3))[0] += 0.5;
  const Summary s = vertex_displacement(b, a);
  EXPECT_NEAR(s.max, 0.5 / bbox_diagonal(a), 1e-15);
  EXPECT_EQ(s.count, a.n_vertices());
}

TEST(SurfaceProjector, ClosestPointAndNormalsFromManyThreads) {
  const PolyMesh plane = generate::hypar(4, 0.0, true);
  const SurfaceProjector projector(plane);
  EXPECT_EQ(projector.triangles(), 32u);
  const auto hit = projector.project({0.3, -0.4, 2.0});
  EXPECT_NEAR((hit.point - Vec3(0.3, -0.4, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(hit.distance, 2.0, 1e-15);
  EXPECT_NEAR(std::abs(hit.normal.z()), 1.0, 1e-15);
  EXPECT_NEAR(std::abs(hit.face_normal.z()), 1.0, 1e-15);
  // Outside the patch: the closest point is on the boundary.
  EXPECT_NEAR((projector.project({3, 0.5, 0}).point - Vec3(1, 0.5, 0)).norm(), 0.0, 1e-15);

  const PolyMesh sphere = generate::icosphere(3);
  const SurfaceProjector on_sphere(sphere);
  std::vector<Vec3> queries;
  for (int i = 0; i < 2000; ++i) queries.push_back(Vec3(std::sin(i * 1.3), std::cos(i * 0.7), std::sin(i * 0.31)) * 2.0);
  std::vector<double> serial(queries.size()), parallel(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) serial[i] = on_sphere.project(queries[i]).distance;
#pragma omp parallel for
  for (long i = 0; i < static_cast<long>(queries.size()); ++i) parallel[i] = on_sphere.project(queries[i]).distance;
  EXPECT_EQ(serial, parallel);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto h = on_sphere.project(queries[i]);
    EXPECT_LT(std::abs(h.point.norm() - 1.0), 0.01);          // on the polyhedral sphere
    EXPECT_GT(h.normal.dot(h.point.normalized()), 0.99);       // outward, close to radial
  }
}

TEST(SurfaceProjector, HintedSearchFindsTheSameClosestPoint) {
  // A hint (the hit of another query, near or far) only bounds the search: the closest point
  // is the one of the plain search, checked against a brute-force minimum over the triangles.
  const PolyMesh mesh = generate::shell_roof(10);
  const SurfaceProjector projector(mesh);
  std::vector<std::array<Vec3, 3>> tris;
  for (auto f : mesh.faces()) {
    std::vector<Vec3> c;
    for (auto v : mesh.fv_range(f)) c.push_back(to_eigen(mesh.point(v)));
    for (std::size_t k = 1; k + 1 < c.size(); ++k) tris.push_back({c[0], c[k], c[k + 1]});
  }
  auto brute = [&](const Vec3& q) {  // squared distance to the nearest triangle, by sampling
    double best = 1e300;
    for (const auto& t : tris)
      for (int i = 0; i <= 40; ++i)
        for (int j = 0; i + j <= 40; ++j) {
          const Vec3 p = (i * t[0] + j * t[1] + (40 - i - j) * t[2]) / 40.0;
          best = std::min(best, (p - q).squaredNorm());
        }
    return best;
  };
  SurfaceProjector::Hit far = projector.project(Vec3(-5, -5, 3));
  for (int i = 0; i < 60; ++i) {
    const Vec3 q(std::sin(i * 1.7) * 1.2, std::cos(i * 0.9) * 1.2, 0.4 * std::sin(i * 0.37));
    const auto plain = projector.project(q);
    const auto near = projector.project(q + Vec3(0.01, -0.02, 0.005));
    for (const auto& hint : {near, far}) {
      const auto hinted = projector.project(q, hint);
      EXPECT_NEAR(hinted.distance, plain.distance, 1e-12);
      EXPECT_NEAR((hinted.point - plain.point).norm(), 0.0, 1e-9);
      EXPECT_GE(hinted.triangle, 0);
    }
    EXPECT_LE(plain.distance * plain.distance, brute(q) + 1e-12);
    far = plain;
  }
}
