// The independent layer verification of a space frame (verify_layers.h: layers_apart and
// struts_clear) on inputs built to violate each condition: a primal triangle through a dual
// face (through its interior, and by a face edge through the triangle), a coplanar overlap, a
// non-convex face whose notch a triangle passes, struts through a face of either layer; the
// bounding-box sweep against all pairs; and the verification of the written files naming the
// elements, and the command's exit 1.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/spaceframe/fabrication.h"
#include "facet/spaceframe/output.h"
#include "facet/spaceframe/spaceframe.h"
#include "facet/spaceframe/verify_layers.h"
#include "test_support.h"

using namespace facet;
using namespace facet::spaceframe;

namespace {

using Pairs = std::vector<std::array<int, 2>>;

/// The unit square at height z as a dual face (face 0, points 0..3).
std::vector<Vec3> square(double z) { return {{0, 0, z}, {1, 0, z}, {1, 1, z}, {0, 1, z}}; }

LayerClearance one_triangle(const std::vector<Vec3>& tri, const std::vector<Vec3>& dual,
                            const std::vector<std::vector<int>>& faces,
                            const std::vector<std::array<int, 2>>& struts = {}) {
  const LayerClearance a = verify_layer_clearance(tri, {{0, 1, 2}}, dual, faces, struts);
  const LayerClearance b = verify_layer_clearance(tri, {{0, 1, 2}}, dual, faces, struts, true);
  EXPECT_EQ(a.face_triangle, b.face_triangle);
  EXPECT_EQ(a.strut_triangle, b.strut_triangle);
  EXPECT_EQ(a.strut_face, b.strut_face);
  return a;
}

const FabricationCondition& condition(const FabricationReport& r, const std::string& name) {
  for (const auto& c : r.conditions)
    if (c.name == name) return c;
  throw std::runtime_error("no condition " + name);
}

}  // namespace

// A thin vertical triangle through the square's interior (no edge of the square touches it:
// found by a triangle edge through the face), and a wide one that the square's edges cross
// (no triangle edge touches the face: found by the face's edges).
TEST(SpaceFrameVerifyLayers, TriangleThroughDualFaceEitherWay) {
  const auto faces = std::vector<std::vector<int>>{{0, 1, 2, 3}};
  const auto spike = one_triangle({{0.5, 0.5, 0}, {0.55, 0.5, 2}, {0.5, 0.55, 2}}, square(1), faces);
  EXPECT_EQ(spike.face_triangle, (Pairs{{0, 0}}));
  const auto wall = one_triangle({{0.5, -5, 0}, {0.5, 5, 0}, {0.5, 0, 5}}, square(1), faces);
  EXPECT_EQ(wall.face_triangle, (Pairs{{0, 0}}));
  // The same wall moved past the square (x = 1.5), and lowered below it (its top at z = 0.9).
  EXPECT_TRUE(one_triangle({{1.5, -5, 0}, {1.5, 5, 0}, {1.5, 0, 5}}, square(1), faces).face_triangle.empty());
  EXPECT_TRUE(one_triangle({{0.5, -5, 0}, {0.5, 5, 0}, {0.5, 0, 0.9}}, square(1), faces).face_triangle.empty());
  // Touching counts: the wall's top exactly at the square's height.
  EXPECT_EQ(one_triangle({{0.5, -5, 0}, {0.5, 5, 0}, {0.5, 0, 1}}, square(1), faces).face_triangle.size(), 1u);
}

TEST(SpaceFrameVerifyLayers, CoplanarOverlapAndSeparation) {
  const auto faces = std::vector<std::vector<int>>{{0, 1, 2, 3}};
  EXPECT_EQ(one_triangle({{0.2, 0.2, 1}, {3, 0.2, 1}, {0.2, 3, 1}}, square(1), faces).face_triangle.size(), 1u);
  // Inside the square, no edge crossing: found by the triangle's edges inside the face.
  EXPECT_EQ(one_triangle({{0.2, 0.2, 1}, {0.4, 0.2, 1}, {0.2, 0.4, 1}}, square(1), faces).face_triangle.size(), 1u);
  EXPECT_TRUE(one_triangle({{1.2, 0.2, 1}, {3, 0.2, 1}, {1.2, 3, 1}}, square(1), faces).face_triangle.empty());
}

// The L-shaped face is tested by its polygon, not its convex hull: a spike through the notch
// misses it, one through the body does not.
TEST(SpaceFrameVerifyLayers, NonConvexFaceByItsPolygon) {
  std::vector<Vec3> L;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}})
    L.push_back({x, y, 1.0});
  const auto faces = std::vector<std::vector<int>>{{0, 1, 2, 3, 4, 5}};
  auto spike = [](double x, double y) { return std::vector<Vec3>{{x, y, 0}, {x + 0.05, y, 2}, {x, y + 0.05, 2}}; };
  EXPECT_TRUE(one_triangle(spike(1.3, 1.3), L, faces).face_triangle.empty());
  EXPECT_EQ(one_triangle(spike(0.5, 0.5), L, faces).face_triangle.size(), 1u);
}

// Struts: through the dual face (counted), ending on one of its corners (not counted: it ends on
// the face), through the primal triangle (counted) and from one of its corners (not counted).
TEST(SpaceFrameVerifyLayers, StrutsThroughEitherLayer) {
  const std::vector<Vec3> tri = {{-1, -1, 0}, {3, -1, 0}, {-1, 3, 0}, {0.5, 0.5, -1}, {9, 9, 9}};
  std::vector<Vec3> dual = square(1);
  dual.push_back({0.5, 0.5, 2});  // 4: above the square
  dual.push_back({9, 9, 5});      // 5: away from everything
  const auto faces = std::vector<std::vector<int>>{{0, 1, 2, 3}};
  const std::vector<std::array<int, 2>> struts = {
      {3, 4},  // 0: from below both layers to above the face: through the triangle and the face
      {0, 2},  // 1: from a triangle corner to a face corner: ends on both
      {4, 5},  // 2: far away
      {3, 0},  // 3: from below, through the triangle, to a face corner
  };
  const auto r = verify_layer_clearance(tri, {{0, 1, 2}}, dual, faces, struts);
  EXPECT_EQ(r.strut_face, (Pairs{{0, 0}}));
  EXPECT_EQ(r.strut_triangle, (Pairs{{0, 0}, {3, 0}}));
  const auto all = verify_layer_clearance(tri, {{0, 1, 2}}, dual, faces, struts, true);
  EXPECT_EQ(all.strut_face, r.strut_face);
  EXPECT_EQ(all.strut_triangle, r.strut_triangle);
}

// The box sweep finds what all pairs find, on random triangles and segments.
TEST(SpaceFrameVerifyLayers, SweepEqualsAllPairs) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<> u(0, 4), d(-0.5, 0.5);
  std::vector<Vec3> pts, dual;
  std::vector<std::array<int, 3>> tris;
  std::vector<std::vector<int>> faces;
  std::vector<std::array<int, 2>> struts;
  for (int k = 0; k < 150; ++k) {
    const Vec3 c(u(rng), u(rng), u(rng));
    const int n = static_cast<int>(pts.size());
    for (int q = 0; q < 3; ++q) pts.push_back(c + Vec3(d(rng), d(rng), d(rng)));
    tris.push_back({n, n + 1, n + 2});
    const Vec3 e(u(rng), u(rng), u(rng));
    const int m = static_cast<int>(dual.size());
    const Vec3 a(d(rng), d(rng), 0), b(d(rng), d(rng), 0);
    for (const Vec3& off : {Vec3(0, 0, 0), a, b}) dual.push_back(e + off);
    faces.push_back({m, m + 1, m + 2});
    struts.push_back({n, m});
  }
  const auto s = verify_layer_clearance(pts, tris, dual, faces, struts);
  const auto all = verify_layer_clearance(pts, tris, dual, faces, struts, true);
  EXPECT_GT(s.face_triangle.size() + s.strut_triangle.size() + s.strut_face.size(), 10u);
  EXPECT_EQ(s.face_triangle, all.face_triangle);
  EXPECT_EQ(s.strut_triangle, all.strut_triangle);
  EXPECT_EQ(s.strut_face, all.strut_face);
}

// A frame as the command writes it, doctored: a dual node pushed through the primal surface,
// then beyond a neighbouring dual face. verify_space_frame_files (the command's verdict) names
// the dual faces through that node and the triangles they cross (layers_apart), then the node's
// struts through that face (struts_clear).
TEST(SpaceFrameVerifyLayers, WrittenFrameWithNodeThroughSurfaceNamesTheElements) {
  facet::test::TempDir dir;
  write_mesh(dir / "hemi.obj", generate::hemisphere(4));
  const auto out = dir / "frame";
  const auto res = facet::test::run_cli("spaceframe '" + (dir / "hemi.obj").string() + "' -o '" +
                                        out.string() + "' --offset 0.1 --quiet");
  ASSERT_EQ(res.exit_code, 0) << res.output;
  const SpaceFrameFiles files(out);
  FabricationLimits lim;
  auto clean = verify_space_frame_files(files, BoundaryMode::Closed, 1e-10, lim, {});
  EXPECT_TRUE(clean.problem.empty()) << clean.problem;
  const PolygonSoup written = read_polygon_soup(files.dual);
  PolygonSoup dual = written;
  const PolyMesh primal = read_mesh(files.primal);
  const int j = 40;  // an interior triangle of hemisphere(4)
  const auto c = face_corners(primal, primal.face_handle(j));
  const Vec3 centroid = (c[0] + c[1] + c[2]) / 3.0;
  const Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]).normalized();
  dual.points[j] = centroid - 0.1 * n;
  write_polygon_soup(files.dual, dual);
  const auto v = verify_space_frame_files(files, BoundaryMode::Closed, 1e-10, lim, {});
  EXPECT_FALSE(v.problem.empty());
  EXPECT_FALSE(v.fabrication.buildable());
  const auto& apart = condition(v.fabrication, "layers_apart");
  ASSERT_GT(apart.count, 0) << v.fabrication.summary();
  bool face_of_corner = false;
  for (std::size_t k = 0; k + 1 < apart.elements.size(); k += 2)
    for (int q = 0; q < 3; ++q) {
      const int corner = face_vertex_ids(primal, primal.face_handle(j))[q];
      face_of_corner |= apart.elements[k] == corner;  // closed layer: face id = vertex id
    }
  EXPECT_TRUE(face_of_corner) << v.fabrication.summary();
  const DualLayout layout = dual_layout(primal, BoundaryMode::Closed);

  // Node j moved beyond the dual face of a vertex k next to j's corners but not one of them:
  // the struts from j's corners pass through face k.
  const std::vector<int> cj = face_vertex_ids(primal, primal.face_handle(j));
  int k = -1;
  for (auto u : primal.vv_range(primal.vertex_handle(cj[0])))
    if (std::find(cj.begin(), cj.end(), u.idx()) == cj.end() && !primal.is_boundary(u)) k = u.idx();
  ASSERT_GE(k, 0);
  dual = written;
  Vec3 centre = Vec3::Zero();
  for (int q : dual.faces[k]) centre += dual.points[q];
  centre /= static_cast<double>(dual.faces[k].size());
  const Vec3 pk = to_eigen(primal.point(primal.vertex_handle(k)));
  dual.points[j] = centre + 0.5 * (centre - pk);
  write_polygon_soup(files.dual, dual);
  const auto w = verify_space_frame_files(files, BoundaryMode::Closed, 1e-10, lim, {});
  const auto& clear = condition(w.fabrication, "struts_clear");
  ASSERT_GT(clear.count, 0) << w.fabrication.summary();
  bool own_strut = false;
  for (long st : clear.elements) own_strut |= layout.struts[st][1] == j;
  EXPECT_TRUE(own_strut) << w.fabrication.summary();
  EXPECT_FALSE(w.problem.empty());  // the moved node is off its planes: planarity is named first
}
