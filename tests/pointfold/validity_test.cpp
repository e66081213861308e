// The exact point test valid(T, a) of Eq. 7.1 for each constraint of Sections 7.1 and 7.5.
#include <gtest/gtest.h>

#include <random>

#include "facet/core/generators.h"
#include "facet/pointfold/validity.h"

using namespace facet;
using namespace facet::pointfold;

namespace {
PolyMesh two_triangles(double fold) {
  // Two triangles sharing the edge (0,1)-(0,-1) along the y axis; `fold` > 0 lifts the outer
  // corners, making a valley (concave, pyramids on top lean towards each other).
  PolygonSoup s;
  s.points = {{0, -1, 0}, {0, 1, 0}, {-1.5, 0, fold}, {1.5, 0, fold}};
  s.faces = {{0, 1, 2}, {1, 0, 3}};
  return build_polymesh(s);
}

double mean_edge(const PolyMesh& m) {
  double mean = 0;
  for (auto e : m.edges()) mean += m.calc_edge_length(e);
  return mean / m.n_edges();
}

/// Independent of the code under test: uniform random apexes over the base triangle at heights
/// in [z - eps, z + eps] (every VV lies in that slab of the base-orthogonal prism), each tested
/// with valid() of a VV centred at z. Whether any of `n` is valid.
bool sampler_finds_apex(ValidityVolume vv, double z, int n, std::mt19937_64& rng) {
  vv.height = z;
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < n; ++i) {
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3 p = (1 - a - b) * vv.base.v[0] + a * vv.base.v[1] + b * vv.base.v[2];
    if (vv.valid(p + (z + vv.tolerance * (2 * u(rng) - 1)) * vv.base.normal)) return true;
  }
  return false;
}
}  // namespace

TEST(Validity, BasicPrism) {
  const PolyMesh m = two_triangles(0);
  ValidityOptions o;
  o.height = 0.2;
  o.tolerance = 0.004;
  o.collision_prevention = false;
  const auto vv = validity_volumes(m, o);
  ASSERT_EQ(vv.size(), 2u);
  const Vec3 c = incenter(vv[0].base);
  const Vec3 n = vv[0].base.normal;
  EXPECT_TRUE(vv[0].valid(c + 0.2 * n));
  EXPECT_TRUE(vv[0].valid(c + 0.2039 * n));
  EXPECT_FALSE(vv[0].valid(c + 0.2041 * n));
  EXPECT_FALSE(vv[0].valid(c + 0.1959 * n));
  EXPECT_FALSE(vv[0].valid(c - 0.2 * n));
  // Beyond the shared edge (x = 0) the apex protrudes over the neighbour.
  EXPECT_FALSE(vv[0].valid(Vec3(0.01, 0, 0) + 0.2 * n));
  EXPECT_TRUE(vv[0].valid(Vec3(-0.01, 0, 0) + 0.2 * n));
}

TEST(Validity, CollisionPreventionSeparatesNeighboursInAValley) {
  const PolyMesh valley = two_triangles(0.8);
  ValidityOptions o;
  o.height = 0.5;
  o.tolerance = 0.05;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  auto shared_points = [&](const std::vector<ValidityVolume>& vv) {
    int shared = 0;
    for (int i = 0; i < 200000; ++i) {
      const Vec3 a(u(rng), u(rng), u(rng) + 0.9);
      shared += vv[0].valid(a) && vv[1].valid(a);
    }
    return shared;
  };
  o.collision_prevention = false;
  EXPECT_GT(shared_points(validity_volumes(valley, o)), 0) << "without CP the VVs overlap in a valley";
  o.collision_prevention = true;
  EXPECT_EQ(shared_points(validity_volumes(valley, o)), 0) << "with CP they must be disjoint";
}

TEST(Validity, CentricityAndIsf) {
  const PolyMesh m = two_triangles(0);
  ValidityOptions o;
  o.height = 0.2;
  o.tolerance = 0.01;
  o.centricity_radius = 0.05;
  auto vv = validity_volumes(m, o);
  const Vec3 c = incenter(vv[0].base), n = vv[0].base.normal;
  const Vec3 side = (vv[0].base.v[1] - vv[0].base.v[0]).normalized();
  EXPECT_TRUE(vv[0].valid(c + 0.2 * n + 0.049 * side));
  EXPECT_FALSE(vv[0].valid(c + 0.2 * n + 0.051 * side));

  // The cube-corner pyramid: the apex (2/3)(1,1,1), mirror of the origin in the base plane
  // x + y + z = 1, sees the corners at right angles; its sides are the mirrored coordinate planes
  // and, by symmetry, the production normal is (1,1,1)/sqrt(3): draw angle arccos(1/sqrt(3)).
  const BaseTriangle t = BaseTriangle::from_corners({1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  const Vec3 apex = Vec3(1, 1, 1) * (2.0 / 3.0);
  for (double alpha : apex_angles(t, apex)) EXPECT_NEAR(alpha, M_PI / 2, 1e-15);
  EXPECT_NEAR(draw_angle(t, apex), std::acos(1 / std::sqrt(3.0)), 1e-12);
  // A flatter pyramid has a smaller draw angle; ISF [20, 50] deg accepts it, rejects the corner.
  const Vec3 flat = Vec3(1, 1, 1) / 3.0 + 0.15 * t.normal;
  EXPECT_LT(draw_angle(t, flat), draw_angle(t, apex));
  ValidityVolume vt;
  vt.base = t;
  vt.height = t.normal.dot(flat - t.v[0]);
  vt.tolerance = 1;
  for (int k = 0; k < 3; ++k) vt.side_normals[k] = t.normal.cross((t.v[(k + 1) % 3] - t.v[k]).normalized());
  vt.isf = true;
  vt.isf_min = 20 * M_PI / 180;
  vt.isf_max = 50 * M_PI / 180;
  const double flat_angle = draw_angle(t, flat) * 180 / M_PI;
  EXPECT_EQ(vt.valid(flat), flat_angle >= 20 && flat_angle <= 50) << flat_angle;
  EXPECT_FALSE(vt.valid(apex));  // 54.7 degrees > 50
}

TEST(Validity, IsfHeightFieldMovesOnlyWhereNeededAndKeepsVolumesNonEmpty) {
  // A roof with a band of thin triangles: squash the plan in y so inradii shrink. At the
  // prescribed height their draw angles exceed ISF's maximum, so their heights must come down.
  PolyMesh roof = generate::shell_roof(6);
  for (auto v : roof.vertices()) roof.point(v)[1] *= 0.35;
  ValidityOptions o;
  double mean = 0;
  for (auto e : roof.edges()) mean += roof.calc_edge_length(e);
  mean /= roof.n_edges();
  o.height = 0.2 * mean;
  o.tolerance = 0.02 * o.height;
  o.isf = true;
  o.isf_min_degrees = 20;
  o.isf_max_degrees = 50;
  const HeightField field = isf_height_field(roof, o);
  ASSERT_EQ(field.heights.size(), roof.n_faces());
  EXPECT_TRUE(field.infeasible.empty());
  EXPECT_FALSE(field.moved.empty());
  const auto volumes = validity_volumes(roof, o, field.heights);
  for (std::size_t f = 0; f < volumes.size(); ++f) {
    EXPECT_GE(field.heights[f], field.feasible_lo[f] - 1e-15);
    EXPECT_LE(field.heights[f], field.feasible_hi[f] + 1e-15);
    // Non-empty at h_T (independent random sampler).
    std::mt19937_64 rng(f);
    EXPECT_TRUE(sampler_finds_apex(volumes[f], field.heights[f], 20000, rng)) << "face " << f << " height " << field.heights[f];
  }
  // A face without a valid apex at the prescribed height must have moved.
  const auto at_h = validity_volumes(roof, o);
  std::mt19937_64 rng(7);
  int needed = 0;
  for (std::size_t f = 0; f < at_h.size(); ++f) {
    if (sampler_finds_apex(at_h[f], o.height, 20000, rng)) continue;
    ++needed;
    EXPECT_GT(std::abs(field.heights[f] - o.height), 1e-9 * o.height) << "face " << f;
  }
  EXPECT_GT(needed, 0) << "the squashed roof needs moves";
  // Faces that did not need to move stay at the prescribed height, unless smoothing pulled them.
  int unmoved = 0;
  for (std::size_t f = 0; f < volumes.size(); ++f) unmoved += std::abs(field.heights[f] - o.height) <= 1e-9 * o.height;
  EXPECT_EQ(unmoved + field.moved.size(), roof.n_faces());
}

TEST(Validity, IsfHeightFieldKeepsThePrescribedHeightWhereItIsFeasible) {
  // Regression: the feasibility samples tested apexes on the offset plane with a zero height
  // band, which rounding rejected at random, so the feasible interval of almost every face
  // collapsed to one sampled height and the field moved all faces by up to 60% of h (and left
  // custom dies on arch/dos_tri_dome). Where every face has a valid ISF apex at the prescribed
  // height (checked here by random sampling), the minimizer is h itself on every face.
  for (const PolyMesh& mesh : {generate::hemisphere(6), generate::hypar(8)}) {
    ValidityOptions o;
    o.height = 0.2 * mean_edge(mesh);
    o.tolerance = 0.02 * o.height;
    o.isf = true;
    const auto volumes = validity_volumes(mesh, o);
    std::mt19937_64 rng(3);
    for (std::size_t f = 0; f < volumes.size(); ++f)
      ASSERT_TRUE(sampler_finds_apex(volumes[f], o.height, 20000, rng)) << "precondition: face " << f << " feasible at h";
    const HeightField field = isf_height_field(mesh, o);
    EXPECT_TRUE(field.infeasible.empty());
    EXPECT_TRUE(field.moved.empty()) << field.moved.size() << " of " << mesh.n_faces() << " faces moved";
    for (std::size_t f = 0; f < volumes.size(); ++f) {
      EXPECT_NEAR(field.heights[f], o.height, 1e-9 * o.height) << "face " << f;
      // The reported feasible interval holds the prescribed height and is not a single sample.
      EXPECT_LE(field.feasible_lo[f], o.height);
      EXPECT_GE(field.feasible_hi[f], o.height);
      EXPECT_GT(field.feasible_hi[f] - field.feasible_lo[f], o.tolerance) << "face " << f;
    }
  }
}
