// Counts and topology of every built-in shape, checked with compute_mesh_stats and by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "facet/core/errors.h"
#include "facet/core/generators.h"
#include "facet/core/metrics.h"
#include "facet/core/stats.h"

using namespace facet;

namespace {
void expect_topology(const PolyMesh& m, long chi, std::size_t loops, long genus) {
  const MeshStats s = compute_mesh_stats(m);
  EXPECT_EQ(s.components, 1u);
  EXPECT_EQ(s.euler_characteristic, chi);
  EXPECT_EQ(s.boundary_loops, loops);
  EXPECT_EQ(s.genus, genus);
  EXPECT_TRUE(s.manifold);
  EXPECT_EQ(s.degenerate_faces, 0u);
  EXPECT_EQ(s.duplicated_vertices, 0u);
}
}  // namespace

TEST(Generators, Icosphere) {
  for (int s = 0; s <= 3; ++s) {
    const PolyMesh m = generate::icosphere(s);
    EXPECT_EQ(m.n_vertices(), 10u * (1u << (2 * s)) + 2);
    EXPECT_EQ(m.n_faces(), 20u * (1u << (2 * s)));
    expect_topology(m, 2, 0, 0);
    for (auto v : m.vertices()) EXPECT_NEAR(m.point(v).norm(), 1.0, 1e-12);
  }
}

TEST(Generators, TorusTrianglesAndQuads) {
  const PolyMesh t = generate::torus(20, 10);
  EXPECT_EQ(t.n_faces(), 400u);
  expect_topology(t, 0, 0, 1);
  const PolyMesh q = generate::torus(20, 10, 1.0, 0.4, true);
  EXPECT_EQ(q.n_faces(), 200u);
  EXPECT_EQ(compute_mesh_stats(q).face_degrees.at(4), 200u);
  expect_topology(q, 0, 0, 1);
}

TEST(Generators, DoubleTorusHasTheRequestedGenus) {
  expect_topology(generate::double_torus(2), -2, 0, 2);
  expect_topology(generate::double_torus(2, 1), 0, 0, 1);
  expect_topology(generate::double_torus(1, 3), -4, 0, 3);
  const MeshStats s = compute_mesh_stats(generate::double_torus(3));
  EXPECT_EQ(s.face_degrees.size(), 1u);
  EXPECT_TRUE(s.face_degrees.count(3));
}

TEST(Generators, HemisphereIsARegularDisk) {
  const PolyMesh m = generate::hemisphere(6);
  EXPECT_EQ(m.n_faces(), 6u * 36);
  expect_topology(m, 1, 1, 0);
  for (auto v : m.vertices()) {
    EXPECT_NEAR(m.point(v).norm(), 1.0, 1e-12);
    EXPECT_GE(m.point(v)[2], -1e-12);
    if (m.is_boundary(v)) EXPECT_NEAR(m.point(v)[2], 0.0, 1e-12);
    else EXPECT_EQ(m.valence(v), 6u);  // regular interior, except the pole's 6 too
  }
}

TEST(Generators, HyparCylinderShellQuadGrid) {
  const PolyMesh hq = generate::hypar(8, 0.4, true);
  EXPECT_EQ(hq.n_faces(), 64u);
  expect_topology(hq, 1, 1, 0);
  EXPECT_GT(planarity(hq).quads.max, 1e-3);  // hypar quads are twisted
  expect_topology(generate::hypar(8), 1, 1, 0);

  const PolyMesh c = generate::cylinder(12, 4);
  EXPECT_EQ(c.n_faces(), 48u);
  expect_topology(c, 0, 2, 0);
  EXPECT_LT(planarity(c).quads.max, 1e-12);  // cylinder quads are planar

  const PolyMesh s = generate::shell_roof();
  EXPECT_GT(s.n_faces(), 300u);
  EXPECT_LT(s.n_faces(), 700u);
  expect_topology(s, 1, 1, 0);
  // Fairly regular: edge lengths within a factor 4 of each other.
  const MeshStats ss = compute_mesh_stats(s);
  EXPECT_LT(ss.max_edge_length / ss.min_edge_length, 4.0);

  const PolyMesh g = generate::twisted_quad_grid(10);
  EXPECT_EQ(g.n_faces(), 100u);
  expect_topology(g, 1, 1, 0);
  EXPECT_GT(planarity(g).quads.max, 1e-3);  // input for planarization: not planar
}

TEST(Generators, AreDeterministic) {
  const PolyMesh a = generate::double_torus(2), b = generate::double_torus(2);
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  for (auto v : a.vertices()) EXPECT_EQ(a.point(v), b.point(b.vertex_handle(v.idx())));
}

TEST(Generators, DecocubeIsANearUniformClosedGenus13SurfaceOnItsImplicitForm) {
  const PolyMesh a = generate::decocube(3);
  EXPECT_EQ(a.n_faces(), 968u);
  expect_topology(a, -24, 0, 13);
  // Every vertex on the implicit surface f = 0 (projected by Newton steps after remeshing).
  for (auto v : a.vertices()) {
    const auto p = a.point(v);
    const double x2 = p[0] * p[0], y2 = p[1] * p[1], z2 = p[2] * p[2], aa = 0.95 * 0.95;
    auto ring = [&](double u2, double v2, double w2) {
      return (u2 + v2 - aa) * (u2 + v2 - aa) + (w2 - 1) * (w2 - 1);
    };
    EXPECT_NEAR(ring(x2, y2, z2) * ring(y2, z2, x2) * ring(z2, x2, y2) - 0.01, 0.0, 1e-12);
  }
  // Near-uniform like the dissertation's (K-set tilable) input: edges within [0.4, 1.6] of the
  // mean (the Delaunay mesh of the same surface spans [0.17, 1.9]), no angle below 10 degrees.
  double mean = 0;
  for (auto e : a.edges()) mean += a.calc_edge_length(e);
  mean /= static_cast<double>(a.n_edges());
  for (auto e : a.edges()) {
    EXPECT_GT(a.calc_edge_length(e), 0.4 * mean);
    EXPECT_LT(a.calc_edge_length(e), 1.6 * mean);
  }
  for (auto f : a.faces()) {
    std::vector<Vec3> c;
    for (auto v : a.fv_range(f)) c.push_back(to_eigen(a.point(v)));
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = (c[(k + 1) % 3] - c[k]).normalized(), w = (c[(k + 2) % 3] - c[k]).normalized();
      EXPECT_GT(std::acos(std::clamp(u.dot(w), -1.0, 1.0)), 10.0 * M_PI / 180.0);
    }
  }
  // (Reproducibility is checked across processes in tests/core/cli_test.cpp: CGAL's mesher
  // orders its refinement by handle addresses, so two calls in one process may differ.)
  EXPECT_THROW(generate::decocube(2), InputError);
}
