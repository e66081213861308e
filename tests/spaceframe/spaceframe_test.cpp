// Dual-layer space frames (Chapter 5): derivative checks of the Section 5.1 blocks, the sign
// convention of the edge inequality, end-to-end frames on generated shapes with independent
// checks (planarity, inequalities from coordinates, exact intersections), node merging, errors,
// and the CLI contract.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <cmath>
#include <random>
#include <set>

#include "facet/core/errors.h"
#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/core/metrics.h"
#include "facet/spaceframe/detail/interlayer.h"
#include "facet/spaceframe/layer_intersections.h"
#include "facet/spaceframe/spaceframe.h"
#include "facet/spaceframe/verify_layers.h"
#include "facet/vtpi/terms.h"
#include "test_support.h"

using namespace facet;
using namespace facet::vtpi;
using namespace facet::spaceframe;

namespace {

struct Random {
  std::mt19937 rng{777};
  double uniform(double a = -1, double b = 1) { return std::uniform_real_distribution<>(a, b)(rng); }
  int index(int n) { return std::uniform_int_distribution<>(0, n - 1)(rng); }
  std::array<double, 3> vec() { return {uniform(), uniform(), uniform()}; }
};

const Layout kLayout{8, 5, 0};

std::vector<double> random_x(Random& r) {
  std::vector<double> x(kLayout.size());
  for (auto& v : x) v = r.uniform();
  return x;
}

void expect_ok(const DerivativeError& e, const char* what) {
  EXPECT_LT(e.gradient, 1e-6) << what << " gradient";
  EXPECT_LT(e.hessian, 1e-6) << what << " hessian";
}

/// Every check a space frame must pass, recomputed from plain coordinates.
/// `synclastic`: the design is doubly curved the same way everywhere, so the planar dual has no
/// bowtie faces and must not intersect itself either.
/// Boundary edges and vertices of a mesh, counted here (not by the library).
std::pair<std::size_t, std::size_t> boundary_counts(const PolyMesh& mesh) {
  std::size_t be = 0, bv = 0;
  for (auto e : mesh.edges()) be += mesh.is_boundary(e) ? 1 : 0;
  for (auto v : mesh.vertices()) bv += mesh.is_boundary(v) ? 1 : 0;
  return {be, bv};
}

void expect_valid_frame(const PolyMesh& mesh, const SpaceFrameResult& r, const char* what,
                        bool synclastic = true, BoundaryMode mode = BoundaryMode::Closed) {
  ASSERT_TRUE(r.success) << what << ": " << r.status;
  const auto [be, bv] = boundary_counts(mesh);
  if (mode == BoundaryMode::Closed) {
    // One node per triangle, boundary edge and boundary vertex; one face per vertex.
    ASSERT_EQ(r.dual.points.size(), mesh.n_faces() + be + bv) << what;
    EXPECT_EQ(r.dual.faces.size(), mesh.n_vertices()) << what;
    EXPECT_EQ(r.struts.size(), 3 * mesh.n_faces() + 2 * be + bv) << what;
  } else {
    ASSERT_EQ(r.dual.points.size(), mesh.n_faces()) << what;
    EXPECT_EQ(r.dual.faces.size(), mesh.n_vertices() - bv) << what;
    EXPECT_EQ(r.struts.size(), 3 * mesh.n_faces()) << what;
  }
  EXPECT_FALSE(r.dual.faces.empty()) << what;
  double worst = 0;
  for (const auto& f : r.dual.faces) {
    std::vector<Vec3> c;
    for (int k : f) c.push_back(r.dual.points[k]);
    worst = std::max(worst, polygon_planarity(c));
  }
  EXPECT_LT(worst, 1e-9) << what;
  for (const auto& m : r.inequalities) EXPECT_TRUE(m.satisfied) << what << " solver " << m.family;
  const auto minima = evaluate_inequalities(mesh, r.dual.points, 1e-10);
  ASSERT_EQ(minima.size(), 3u);
  for (const auto& m : minima) {
    EXPECT_TRUE(m.satisfied) << what << " " << m.family << " min " << m.min_value << " at " << m.where;
    EXPECT_GT(m.rows, 0) << what << " " << m.family;
  }
  if (mode == BoundaryMode::Closed && be > 0) {
    // The boundary rows are recomputed too: one per edge node, one or two per corner node.
    EXPECT_GE(minima[0].rows, static_cast<long>(mesh.n_faces() + be + bv)) << what;
  }
  const auto li = check_layer_intersections(mesh, r.dual, r.dual_face_vertex, r.struts);
  EXPECT_EQ(li.face_pairs, 0) << what << (li.examples.empty() ? "" : li.examples[0]);
  EXPECT_EQ(li.strut_hits, 0) << what << (li.examples.empty() ? "" : li.examples[0]);
  if (synclastic) {
    EXPECT_EQ(li.dual_self_pairs, 0) << what << (li.examples.empty() ? "" : li.examples[0]);
  }
}

}  // namespace

TEST(SpaceFrameDerivatives, VertexIntersection) {
  Random r;
  std::vector<VertexIntersectionConstraints::Row> rows;
  for (int k = 0; k < 10; ++k) rows.push_back({r.index(kLayout.points), r.vec(), r.vec()});
  VertexIntersectionConstraints c(kLayout, rows, 0.01);
  for (int trial = 0; trial < 3; ++trial) expect_ok(check_block(c, random_x(r)), "vertex");
  std::vector<double> lo(c.rows()), up(c.rows());
  c.bounds(lo.data(), up.data());
  EXPECT_EQ(lo[0], 0.01);
  EXPECT_TRUE(std::isinf(up[0]));
}

TEST(SpaceFrameDerivatives, FaceIntersection) {
  Random r;
  FaceIntersectionConstraints c(kLayout, {0, 2, 4, 1});
  for (int trial = 0; trial < 3; ++trial) expect_ok(check_block(c, random_x(r)), "face");
  std::vector<double> x = random_x(r), g(4);
  c.eval(x.data(), g.data());
  EXPECT_EQ(g[1], x[kLayout.offset(2)]);
}

TEST(SpaceFrameDerivatives, EdgeIntersection) {
  Random r;
  std::vector<EdgeIntersectionConstraints::Row> rows;
  for (int k = 0; k < 12; ++k) {
    int a = r.index(kLayout.points), b = r.index(kLayout.points);
    if (a == b) b = (a + 1) % kLayout.points;
    rows.push_back({a, b, r.vec(), r.vec()});
  }
  EdgeIntersectionConstraints c(kLayout, rows);
  for (int trial = 0; trial < 4; ++trial) expect_ok(check_block(c, random_x(r)), "edge");
}

TEST(SpaceFrameDerivatives, Separation) {
  Random r;
  std::vector<PlaneSideConstraints::Row> rows;
  for (int k = 0; k < 12; ++k)
    rows.push_back({r.index(kLayout.planes), k % 3 == 0 ? -1 : r.index(kLayout.points), r.vec(), r.vec(),
                    k % 2 ? 1.0 : -1.0});
  PlaneSideConstraints c(kLayout, rows, 0.02);
  for (int trial = 0; trial < 4; ++trial) expect_ok(check_block(c, random_x(r)), "separation");
  // The value is sign * (n^T (y - v) - h).
  std::vector<double> x = random_x(r), g(c.rows());
  c.eval(x.data(), g.data());
  const auto& w = rows[1];
  double v = -x[kLayout.offset(w.plane)];
  for (int d = 0; d < 3; ++d)
    v += x[kLayout.normal(w.plane) + d] * (x[kLayout.point(w.point) + d] - w.anchor[d]);
  EXPECT_NEAR(g[1], w.sign * v, 1e-14);
}

// The engine's warm start (used by the lazy edge rounds): it returns the multipliers, and a
// re-solve from the solution with them takes fewer iterations than one from the same point
// without them, and ends at the same point. One plane through one point, h >= 0.2 active.
TEST(SpaceFrameWarmStart, EngineReturnsAndAcceptsMultipliers) {
  const Layout l{1, 1, 0};
  Problem p;
  p.allocate(l);
  p.add_constraint(std::make_shared<IntersectionConstraints>(
      l, std::vector<Incidence>{{0, 0}}, std::vector<std::array<double, 3>>{{0, 0, 0}}));
  p.add_constraint(std::make_shared<UnitNormalConstraints>(l));
  p.add_constraint(std::make_shared<FaceIntersectionConstraints>(l, std::vector<int>{0}, 0.2));
  p.add_term(make_position_term(l, {{0.1, 0.05, 0.1}}), 1.0);
  p.add_term(std::make_shared<OffsetTerm>(l, std::vector<double>{0.0}), 1.0);
  p.add_term(std::make_shared<NormalTerm>(l, std::vector<std::array<double, 3>>{{0, 0, 1}}), 0.1);
  p.start = {0, 0, 0.5, 0, 0, 1, 0.5};
  SolverOptions so;
  so.method = SolverMethod::Ipopt;
  const SolveResult cold = solve(p, so, Progress::none());
  ASSERT_TRUE(cold.success) << cold.status;
  ASSERT_EQ(cold.lambda.size(), 3u);
  EXPECT_NEAR(cold.x[l.offset(0)], 0.2, 1e-7);   // the inequality is active
  EXPECT_GT(std::abs(cold.lambda[2]), 1e-3);      // with a nonzero multiplier
  Problem again = p;
  again.start = cold.x;
  const SolveResult from_point = solve(again, so, Progress::none());
  SolverOptions warm = so;
  warm.warm_lambda = cold.lambda;
  warm.ipopt_options = {{"mu_init", "1e-9"}, {"warm_start_bound_push", "1e-9"},
                        {"warm_start_slack_bound_push", "1e-9"}, {"warm_start_mult_bound_push", "1e-9"}};
  const SolveResult w = solve(again, warm, Progress::none());
  ASSERT_TRUE(w.success) << w.status;
  EXPECT_LT(w.iterations, from_point.iterations) << "warm " << w.iterations << ", from the point " << from_point.iterations;
  std::printf("[ warm start ] %d iterations, from the point alone %d\n", w.iterations, from_point.iterations);
  for (std::size_t k = 0; k < w.x.size(); ++k) EXPECT_NEAR(w.x[k], cold.x[k], 1e-6) << k;
}

// Warm and cold re-solves give valid frames (the lazy rounds of the shell roof).
TEST(SpaceFrameWarmStart, ColdOptionGivesValidFrameToo) {
  const PolyMesh mesh = generate::shell_roof(8);
  SpaceFrameOptions o;
  o.offset = 0.06;
  o.warm_start = false;
  const auto r = build_space_frame(mesh, o, Progress::none());
  expect_valid_frame(mesh, r, "cold shell roof", false);
  o.warm_start = true;
  const auto w = build_space_frame(mesh, o, Progress::none());
  expect_valid_frame(mesh, w, "warm shell roof", false);
}

// Primal edge a -> b on z = 0 with the left triangle at y > 0 (counter-clockwise seen from +z):
// a dual edge above the primal edge satisfies the inequality, one below violates it.
TEST(SpaceFrameInequalities, EdgeSignConvention) {
  const std::array<double, 3> a{0, 0, 0}, b{1, 0, 0};
  const std::array<double, 3> left_up{0.5, 0.3, 0.2}, right_up{0.5, -0.3, 0.2};
  const std::array<double, 3> left_down{0.5, 0.3, -0.2}, right_down{0.5, -0.3, -0.2};
  EXPECT_LT(edge_intersection_value(a, b, right_up, left_up), 0);
  EXPECT_GT(edge_intersection_value(a, b, right_down, left_down), 0);
}

TEST(SpaceFrame, Hemisphere) {
  const PolyMesh mesh = generate::hemisphere(5);
  SpaceFrameOptions o;
  o.offset = 0.08;
  const auto r = build_space_frame(mesh, o, Progress::none());
  expect_valid_frame(mesh, r, "hemisphere");
  // The offsets stay near H: the layer is at the requested distance.
  double mean = 0;
  for (double h : r.plane_offsets) mean += h;
  mean /= static_cast<double>(r.plane_offsets.size());
  EXPECT_NEAR(mean, o.offset, 0.5 * o.offset);
}

TEST(SpaceFrame, ShellRoof) {
  const PolyMesh mesh = generate::shell_roof(10);
  SpaceFrameOptions o;
  o.offset = 0.06;
  const auto r = build_space_frame(mesh, o, Progress::none());
  // The roof has a saddle between its domes: bowtie dual faces there are allowed.
  expect_valid_frame(mesh, r, "shell roof", false);
}

// --boundary open: the dissertation's layer, faces of the interior vertices only.
TEST(SpaceFrame, OpenBoundaryIsTheDissertationsLayer) {
  const PolyMesh mesh = generate::hemisphere(4);
  SpaceFrameOptions o;
  o.offset = 0.1;
  o.boundary = BoundaryMode::Open;
  const auto r = build_space_frame(mesh, o, Progress::none());
  expect_valid_frame(mesh, r, "open hemisphere", true, BoundaryMode::Open);
  EXPECT_EQ(r.boundary_edge_nodes, 0);
  EXPECT_EQ(r.corner_nodes, 0);
}

// The boundary rows use the Section 5.1 blocks with the boundary nodes as points: a boundary
// edge node as the "right" node of an edge row, corner and edge nodes in vertex rows. Their
// derivatives, at random points, against finite differences.
TEST(SpaceFrameDerivatives, BoundaryRows) {
  Random r;
  const PolyMesh mesh = generate::hemisphere(2);
  const DualLayout d = dual_layout(mesh, BoundaryMode::Closed);
  const Layout l{d.nodes(), static_cast<int>(mesh.n_vertices()), 0};
  std::vector<EdgeIntersectionConstraints::Row> edge;
  std::vector<VertexIntersectionConstraints::Row> vertex;
  for (std::size_t k = 0; k < d.edge_nodes.size(); ++k) {
    const int id = d.triangles + static_cast<int>(k);
    edge.push_back({id, d.edge_nodes[k][2], r.vec(), r.vec(), 0.7});
    vertex.push_back({id, r.vec(), r.vec()});
  }
  for (std::size_t k = 0; k < d.corner_nodes.size(); ++k)
    vertex.push_back({d.corner_id(static_cast<int>(k)), r.vec(), r.vec()});
  EdgeIntersectionConstraints ec(l, edge);
  VertexIntersectionConstraints vc(l, vertex);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> x(l.size());
    for (auto& v : x) v = r.uniform();
    expect_ok(check_block(ec, x), "boundary edge rows");
    expect_ok(check_block(vc, x), "boundary vertex rows");
  }
}

// The layout of the closed layer, counted here: node ids, one face per vertex, a boundary
// vertex's face = [edge node leaving, its triangles, edge node entering, corner node], struts
// joining every node of face i to vertex i.
TEST(SpaceFrame, ClosedLayoutCombinatorics) {
  const PolyMesh mesh = generate::shell_roof(6);
  const auto [be, bv] = boundary_counts(mesh);
  ASSERT_GT(be, 0u);
  const DualLayout d = dual_layout(mesh, BoundaryMode::Closed);
  const int nf = static_cast<int>(mesh.n_faces());
  EXPECT_EQ(d.nodes(), nf + static_cast<int>(be + bv));
  ASSERT_EQ(d.faces.size(), mesh.n_vertices());
  std::set<std::pair<int, int>> struts;
  for (const auto& st : d.struts) struts.insert({st[0], st[1]});
  std::size_t expected_struts = 0;
  for (auto v : mesh.vertices()) {
    const auto& f = d.faces[v.idx()];
    EXPECT_EQ(d.face_vertex[v.idx()], v.idx());
    std::set<int> tris;
    for (auto t : mesh.vf_range(v)) tris.insert(t.idx());
    std::set<int> in_face_tris;
    for (int j : f)
      if (j < nf) in_face_tris.insert(j);
    EXPECT_EQ(in_face_tris, tris) << "vertex " << v.idx();
    if (mesh.is_boundary(v)) {
      ASSERT_EQ(f.size(), tris.size() + 3) << "vertex " << v.idx();
      EXPECT_GE(f.front(), nf);
      EXPECT_LT(f.front(), d.corner_id(0));
      EXPECT_GE(f[f.size() - 2], nf);
      EXPECT_LT(f[f.size() - 2], d.corner_id(0));
      EXPECT_GE(f.back(), d.corner_id(0));
      EXPECT_EQ(d.corner_nodes[f.back() - d.corner_id(0)], v.idx());
      // The edge nodes are those of boundary edges at v.
      for (int en : {f.front(), f[f.size() - 2]}) {
        const auto& e = d.edge_nodes[en - nf];
        EXPECT_TRUE(e[0] == v.idx() || e[1] == v.idx());
        const auto h = mesh.find_halfedge(mesh.vertex_handle(e[0]), mesh.vertex_handle(e[1]));
        EXPECT_TRUE(mesh.is_boundary(mesh.edge_handle(h)));
        EXPECT_EQ(mesh.face_handle(h).idx(), e[2]);
      }
    } else {
      EXPECT_EQ(f.size(), tris.size());
    }
    for (int j : f) EXPECT_TRUE(struts.count({v.idx(), j})) << v.idx() << " " << j;
    expected_struts += f.size();
  }
  EXPECT_EQ(d.struts.size(), expected_struts);
  EXPECT_EQ(d.struts.size(), 3 * mesh.n_faces() + 2 * be + bv);
}

// A corner node pushed behind the surface violates its vertex row in the file-based check.
TEST(SpaceFrame, ChecksDetectBoundaryNodeBehindSurface) {
  const PolyMesh mesh = generate::hemisphere(4);
  SpaceFrameOptions o;
  o.offset = 0.1;
  auto r = build_space_frame(mesh, o, Progress::none());
  ASSERT_TRUE(r.success) << r.status;
  const DualLayout d = dual_layout(mesh, BoundaryMode::Closed);
  ASSERT_FALSE(d.corner_nodes.empty());
  const int id = d.corner_id(0), v = d.corner_nodes[0];
  const Vec3 p = to_eigen(mesh.point(mesh.vertex_handle(v)));
  // The hemisphere's normals point outwards: move the corner node to the inside.
  r.dual.points[id] = 0.8 * p;
  const auto minima = evaluate_inequalities(mesh, r.dual.points, 1e-10);
  EXPECT_FALSE(minima[0].satisfied);
  EXPECT_NE(minima[0].where.find("corner node " + std::to_string(id)), std::string::npos)
      << minima[0].where;
}

// The independent checks do fail: a dual node pushed through its triangle violates the vertex
// inequality and the exact test finds the crossing.
TEST(SpaceFrame, ChecksDetectPenetration) {
  const PolyMesh mesh = generate::hemisphere(4);
  SpaceFrameOptions o;
  o.offset = 0.1;
  auto r = build_space_frame(mesh, o, Progress::none());
  ASSERT_TRUE(r.success) << r.status;
  // An interior triangle: all of its corners have dual faces.
  int j = -1;
  std::vector<int> has_face(mesh.n_vertices(), 0);
  for (int v : r.dual_face_vertex) has_face[v] = 1;
  for (auto f : mesh.faces()) {
    bool all = true;
    for (auto v : mesh.fv_range(f)) all = all && has_face[v.idx()];
    if (all) { j = f.idx(); break; }
  }
  ASSERT_GE(j, 0);
  const auto corners = face_corners(mesh, mesh.face_handle(j));
  const Vec3 c = (corners[0] + corners[1] + corners[2]) / 3.0;
  const Vec3 n = (corners[1] - corners[0]).cross(corners[2] - corners[0]).normalized();
  r.dual.points[j] = c - 0.5 * o.offset * n;
  const auto minima = evaluate_inequalities(mesh, r.dual.points, 1e-10);
  EXPECT_FALSE(minima[0].satisfied);
  EXPECT_EQ(minima[0].argmin, j);
  const auto li = check_layer_intersections(mesh, r.dual, r.dual_face_vertex, r.struts);
  EXPECT_GT(li.face_pairs + li.strut_hits, 0);
  EXPECT_FALSE(li.examples.empty());
}

namespace {
/// A nearly flat, irregular roof: an n x n grid on [-1, 1]^2 with alternating diagonals, interior
/// vertices jittered in the plane by up to `jitter` cells, z = h x y plus noise up to `noise`
/// (a deterministic hash, the same on every platform with IEEE doubles and a correctly rounded
/// sin). The three planes of a triangle are then nearly parallel (Section 3.1, problem 1), so
/// the dual nodes slide sideways and the layer can fold over a neighbour's struts.
PolyMesh jittered_roof(int n, double h, double jitter, double noise, int seed) {
  auto r = [seed](int i, int j, int k) {
    const double v = std::sin(12.9898 * i + 78.233 * j + 37.719 * (k + 3 * seed)) * 43758.5453;
    return 2 * (v - std::floor(v)) - 1;
  };
  PolygonSoup s;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      double x = -1 + 2.0 * i / n, y = -1 + 2.0 * j / n;
      if (i > 0 && i < n && j > 0 && j < n) x += jitter * r(i, j, 0) * 2 / n, y += jitter * r(i, j, 1) * 2 / n;
      s.points.push_back({x, y, h * x * y + noise * r(i, j, 2)});
    }
  auto id = [n](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2) s.faces.push_back({a, b, c}), s.faces.push_back({a, c, d});
      else s.faces.push_back({a, b, d}), s.faces.push_back({b, c, d});
    }
  return build_polymesh(s, "jittered roof");
}
}  // namespace

// The outer loop on the exact test: on a nearly flat irregular roof the frame of the Section 5.1
// constraints alone has struts through dual faces (checked here, so the test shows the loop is
// needed); with the separation rows the re-solved frame passes every check.
TEST(SpaceFrame, SeparationLoopRemovesStrutHits) {
  const PolyMesh mesh = jittered_roof(10, 0.1, 0.45, 0.02, 5);
  SpaceFrameOptions o;
  o.offset = 0.08;
  o.separation_rounds = 0;
  const auto plain = build_space_frame(mesh, o, Progress::none());
  ASSERT_TRUE(plain.success) << plain.status;
  const auto before = check_layer_intersections(mesh, plain.dual, plain.dual_face_vertex, plain.struts);
  ASSERT_GT(before.face_pairs + before.strut_hits, 0) << "the design no longer needs the loop";
  EXPECT_EQ(before.pairs.size(), static_cast<std::size_t>(before.face_pairs + before.strut_hits));
  // The fabrication check's own test (verify_layers.h) finds the same pairs.
  std::vector<Vec3> pv;
  for (auto v : mesh.vertices()) pv.push_back(to_eigen(mesh.point(v)));
  std::vector<std::array<int, 3>> tris;
  for (auto f : mesh.faces()) {
    const auto c = face_vertex_ids(mesh, f);
    tris.push_back({c[0], c[1], c[2]});
  }
  const auto own = verify_layer_clearance(pv, tris, plain.dual.points, plain.dual.faces, plain.struts);
  EXPECT_EQ(static_cast<long>(own.face_triangle.size()), before.face_pairs);
  EXPECT_EQ(static_cast<long>(own.strut_triangle.size() + own.strut_face.size()), before.strut_hits);
  o.separation_rounds = 8;
  const auto r = build_space_frame(mesh, o, Progress::none());
  expect_valid_frame(mesh, r, "separated roof", false);
  EXPECT_GE(r.separation_rounds, 1);
  EXPECT_GT(r.separation_rows, 0);
  EXPECT_EQ(r.separation_pairs_first, static_cast<long>(before.pairs.size()));
  EXPECT_EQ(r.separation_pairs_last, 0);
}

// The command on the same roof without the separation rounds: the fabrication check of the
// written files (verify_layers.h) refuses the frame with exit 1, naming the struts, and leaves
// no frame behind.
TEST(SpaceFrameCli, StrutsThroughDualFacesExitOneNamingThem) {
  facet::test::TempDir dir;
  write_mesh(dir / "roof.obj", jittered_roof(10, 0.1, 0.45, 0.02, 5));
  const auto out = dir / "frame";
  const auto res = facet::test::run_cli("spaceframe '" + (dir / "roof.obj").string() + "' -o '" +
                                        out.string() + "' --offset 0.08 --separation-rounds 0 --quiet");
  EXPECT_EQ(res.exit_code, 1) << res.output;
  EXPECT_NE(res.output.find("struts_clear ("), std::string::npos) << res.output;
  EXPECT_FALSE(std::filesystem::exists(out / "dual.obj"));
}

// Where no separation row can be added (a strut that leaves its primal vertex behind the plane
// of a nearby primal triangle of this noisy roof crosses it inside its own prism), the loop
// stops and the frame fails, naming the strut and the triangle.
// (The dissertation's open layer; the closed layer of the same roof passes: its boundary nodes
// hold the border nodes in place.)
TEST(SpaceFrame, SeparationLoopFailsCleanlyAndSaysWhere) {
  const PolyMesh mesh = jittered_roof(10, 0.1, 0.45, 0.02, 3);
  SpaceFrameOptions o;
  o.offset = 0.08;
  o.boundary = BoundaryMode::Open;
  // The solver path of the loop's failure (the warm-started lazy rounds reach another local
  // optimum of this roof, which the loop does separate; so does the repair of the dual faces,
  // whose local fairing leads the re-solves elsewhere).
  o.warm_start = false;
  o.repair_dual_faces = false;
  const auto r = build_space_frame(mesh, o, Progress::none());
  EXPECT_FALSE(r.success);
  EXPECT_GT(r.separation_pairs_last, 0);
  EXPECT_NE(r.status.find("still intersect after"), std::string::npos) << r.status;
  EXPECT_NE(r.status.find("strut"), std::string::npos) << r.status;
  EXPECT_NE(r.status.find(" near ("), std::string::npos) << r.status;
  o.boundary = BoundaryMode::Closed;
  const auto closed = build_space_frame(mesh, o, Progress::none());
  expect_valid_frame(mesh, closed, "closed jittered roof", false);
}

// --merge-close: nodes closer than D become one node on all their planes (valence 4+), still
// planar, still separated.
TEST(SpaceFrame, MergeCloseNodes) {
  const PolyMesh mesh = generate::hemisphere(4);
  SpaceFrameOptions o;
  o.offset = 0.1;
  const auto first = build_space_frame(mesh, o, Progress::none());
  ASSERT_TRUE(first.success) << first.status;
  // Merge the closest adjacent pair (threshold just above its distance).
  double dmin = 1e300;
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const auto h = mesh.halfedge_handle(e, 0);
    const int a = mesh.face_handle(h).idx(), b = mesh.face_handle(mesh.opposite_halfedge_handle(h)).idx();
    dmin = std::min(dmin, (first.dual.points[a] - first.dual.points[b]).norm());
  }
  o.merge_distance = dmin * 1.0001;
  o.close_distance = dmin * 1.0001;
  const auto r = build_space_frame(mesh, o, Progress::none());
  EXPECT_GE(r.close_pairs.size(), 1u);
  EXPECT_GE(r.merged_nodes, 1);
  expect_valid_frame(mesh, r, "merged");
  for (std::size_t j = 0; j < r.node_class.size(); ++j) {
    const int rep = r.node_class[j];
    if (rep != static_cast<int>(j)) {
      EXPECT_EQ(r.dual.points[j], r.dual.points[rep]);
    }
  }
}

// Section 5.2 limitation: on the concave side of a unit hemisphere an offset beyond the radius
// collapses dual faces; the frame fails and names the place.
TEST(SpaceFrame, OffsetBeyondCurvatureRadiusFails) {
  PolygonSoup soup = to_soup(generate::hemisphere(4));
  for (auto& f : soup.faces) std::reverse(f.begin(), f.end());
  const PolyMesh inverted = build_polymesh(soup, "inverted hemisphere");
  SpaceFrameOptions o;
  o.offset = 0.3;
  const auto ok = build_space_frame(inverted, o, Progress::none());
  EXPECT_TRUE(ok.success) << ok.status;
  o.offset = 1.5;
  // The open layer converges to collapsed faces, which the planarity check names (unmerged:
  // merged, each collapsed face becomes one node, which verify_space_frame names, see
  // SpaceFrameCli.ExitCodes).
  o.boundary = BoundaryMode::Open;
  o.merge = false;
  const auto r = build_space_frame(inverted, o, Progress::none());
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.status.find("vertex"), std::string::npos) << r.status;
  EXPECT_NE(r.status.find(" at ("), std::string::npos) << r.status;
  // The closed layer is infeasible there (the border nodes cannot stay in front of the rim):
  // Ipopt does not converge; the frame fails and names the worst constraint (capped here).
  o.boundary = BoundaryMode::Closed;
  o.solver.max_iterations = 40;
  const auto c = build_space_frame(inverted, o, Progress::none());
  EXPECT_FALSE(c.success);
  EXPECT_NE(c.status.find("Ipopt"), std::string::npos) << c.status;
  EXPECT_NE(c.status.find("worst constraint"), std::string::npos) << c.status;
}

TEST(SpaceFrame, BadInput) {
  SpaceFrameOptions o;
  o.offset = 0.1;
  EXPECT_THROW(build_space_frame(generate::twisted_quad_grid(4), o, Progress::none()), InputError);
  o.offset = 0;
  EXPECT_THROW(build_space_frame(generate::hemisphere(3), o, Progress::none()), InputError);
  o.offset = -1;
  EXPECT_THROW(build_space_frame(generate::hemisphere(3), o, Progress::none()), InputError);
}

TEST(SpaceFrameCli, WritesVerifiedFrame) {
  facet::test::TempDir dir;
  write_mesh(dir / "hemi.obj", generate::hemisphere(4));
  const auto out = dir / "frame";
  const auto res = facet::test::run_cli("spaceframe '" + (dir / "hemi.obj").string() + "' -o '" +
                                        out.string() + "' --offset 0.1 --quiet");
  ASSERT_EQ(res.exit_code, 0) << res.output;
  for (const char* f : {"primal.obj", "dual.obj", "struts.obj", "nodes.csv", "struts.csv", "report.json"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  const PolygonSoup dual = read_polygon_soup(out / "dual.obj");
  const PolyMesh primal = read_mesh(out / "primal.obj");
  const auto [be, bv] = boundary_counts(primal);
  EXPECT_EQ(dual.points.size(), primal.n_faces() + be + bv);
  std::ifstream csv(out / "struts.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 1 + 3 * static_cast<int>(primal.n_faces()) + 2 * static_cast<int>(be) +
                       static_cast<int>(bv));
  std::ifstream rep(out / "report.json");
  const std::string text((std::istreambuf_iterator<char>(rep)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"buildable\": true"), std::string::npos);
  EXPECT_NE(text.find("\"status\": \"ok\""), std::string::npos);
}

namespace {
/// `facet generate SHAPE -r RES`, then `facet spaceframe` with the default (closed) boundary, and
/// every check from the written files: one planar dual face per primal vertex (boundary ones
/// included), struts.csv joins each vertex exactly to the nodes of its dual face, the Section 5.1
/// families and the boundary rows hold, no inter-layer intersection (exact test, struts read
/// from struts.csv), and the corner nodes are near their vertices (the layer reaches the border).
void check_closed_frame_from_files(const std::string& shape, int res, double offset) {
  facet::test::TempDir dir;
  const auto in = dir / (shape + ".obj");
  auto gen = facet::test::run_cli("generate " + shape + " -r " + std::to_string(res) + " -o '" +
                                  in.string() + "' --quiet");
  ASSERT_EQ(gen.exit_code, 0) << gen.output;
  const auto out = dir / "frame";
  char off[32];
  std::snprintf(off, sizeof off, "%.6g", offset);
  const auto run = facet::test::run_cli("spaceframe '" + in.string() + "' -o '" + out.string() +
                                        "' --offset " + off + " --quiet");
  ASSERT_EQ(run.exit_code, 0) << shape << ": " << run.output;
  const PolyMesh primal = read_mesh(out / "primal.obj");
  const PolygonSoup dual = read_polygon_soup(out / "dual.obj");
  const int nv = static_cast<int>(primal.n_vertices()), nf = static_cast<int>(primal.n_faces());
  const auto [be, bv] = boundary_counts(primal);
  ASSERT_GT(bv, 0u) << shape;
  ASSERT_EQ(dual.faces.size(), primal.n_vertices()) << shape;
  ASSERT_EQ(dual.points.size(), primal.n_faces() + be + bv) << shape;
  std::size_t boundary_faces = 0;
  for (int v = 0; v < nv; ++v) {
    const auto& f = dual.faces[v];
    std::vector<Vec3> c;
    for (int k : f) c.push_back(dual.points[k]);
    EXPECT_LT(polygon_planarity(c), 1e-9) << shape << ": dual face of vertex " << v;
    const bool boundary = primal.is_boundary(primal.vertex_handle(v));
    boundary_faces += boundary ? 1 : 0;
    // A boundary vertex's face has its triangles' nodes and three boundary nodes.
    std::size_t tris = 0;
    for (auto t : primal.vf_range(primal.vertex_handle(v))) {
      (void)t;
      ++tris;
    }
    EXPECT_EQ(f.size(), tris + (boundary ? 3 : 0)) << shape << ": vertex " << v;
  }
  EXPECT_EQ(boundary_faces, bv);
  // struts.csv: (primal node i, dual node nv + j) with j a node of face i, each such pair once.
  std::set<std::pair<int, int>> expected, found;
  for (int v = 0; v < nv; ++v)
    for (int k : dual.faces[v]) expected.insert({v, k});
  std::vector<std::array<int, 2>> struts;
  {
    std::ifstream csv(out / "struts.csv");
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) {
      int id = 0, i = 0, j = 0;
      ASSERT_EQ(std::sscanf(line.c_str(), "%d,%d,%d", &id, &i, &j), 3) << line;
      EXPECT_EQ(id, static_cast<int>(struts.size()));
      struts.push_back({i, j - nv});
      EXPECT_TRUE(found.insert({i, j - nv}).second) << "duplicate strut " << line;
    }
  }
  EXPECT_EQ(found, expected) << shape;
  EXPECT_EQ(struts.size(), 3 * primal.n_faces() + 2 * be + bv);
  const auto minima = evaluate_inequalities(primal, dual.points, 1e-10);
  for (const auto& m : minima)
    EXPECT_TRUE(m.satisfied) << shape << " " << m.family << " min " << m.min_value << " at " << m.where;
  EXPECT_GE(minima[0].rows, static_cast<long>(nf + be + bv));
  EXPECT_GE(minima[1].rows, nv);  // every vertex has a face of >= 3 nodes now
  // One edge row per primal edge, except interior edges whose two triangle nodes were merged
  // into one (Section 5.2, on by default): those have no dual edge.
  long merged_edges = 0;
  for (auto e : primal.edges()) {
    if (primal.is_boundary(e)) continue;
    const auto h = primal.halfedge_handle(e, 0);
    const int l = primal.face_handle(h).idx(), r = primal.face_handle(primal.opposite_halfedge_handle(h)).idx();
    if (dual.points[l] == dual.points[r]) ++merged_edges;
  }
  EXPECT_EQ(minima[2].rows, static_cast<long>(primal.n_edges()) - merged_edges);
  std::vector<int> identity(nv);
  for (int v = 0; v < nv; ++v) identity[v] = v;
  const auto li = check_layer_intersections(primal, dual, identity, struts);
  EXPECT_EQ(li.face_pairs, 0) << shape << (li.examples.empty() ? "" : li.examples[0]);
  EXPECT_EQ(li.strut_hits, 0) << shape << (li.examples.empty() ? "" : li.examples[0]);
  // nodes.csv names the boundary nodes; a corner node is within 3 H of its vertex.
  std::ifstream ncsv(out / "nodes.csv");
  std::string line;
  int corners = 0, edge_nodes = 0, lines = 0;
  while (std::getline(ncsv, line)) {
    ++lines;
    int id = 0, v = 0;
    if (std::sscanf(line.c_str(), "%d,dual,corner of vertex %d,", &id, &v) == 2) {
      ++corners;
      const Vec3 q = dual.points[id - nv];
      const Vec3 p = to_eigen(primal.point(primal.vertex_handle(v)));
      EXPECT_LT((q - p).norm(), 3 * offset) << line;
    } else if (line.find(",dual,boundary edge ") != std::string::npos) {
      ++edge_nodes;
    }
  }
  EXPECT_EQ(lines, 1 + nv + static_cast<int>(dual.points.size()));
  EXPECT_EQ(corners, static_cast<int>(bv));
  EXPECT_EQ(edge_nodes, static_cast<int>(be));
}
}  // namespace

TEST(SpaceFrameCli, ClosedBoundaryHemisphereFromFiles) {
  check_closed_frame_from_files("hemisphere", 5, 0.08);
}

TEST(SpaceFrameCli, ClosedBoundaryShellRoofFromFiles) {
  check_closed_frame_from_files("shell-roof", 10, 0.06);
}

// --boundary open writes the dissertation's layer: interior faces, one node per triangle.
TEST(SpaceFrameCli, OpenBoundaryOption) {
  facet::test::TempDir dir;
  write_mesh(dir / "hemi.obj", generate::hemisphere(4));
  const auto out = dir / "frame";
  const auto res = facet::test::run_cli("spaceframe '" + (dir / "hemi.obj").string() + "' -o '" +
                                        out.string() + "' --offset 0.1 --boundary open --quiet");
  ASSERT_EQ(res.exit_code, 0) << res.output;
  const PolygonSoup dual = read_polygon_soup(out / "dual.obj");
  const PolyMesh primal = read_mesh(out / "primal.obj");
  const auto [be, bv] = boundary_counts(primal);
  EXPECT_EQ(dual.points.size(), primal.n_faces());
  EXPECT_EQ(dual.faces.size(), primal.n_vertices() - bv);
  (void)be;
}

TEST(SpaceFrameCli, ExitCodes) {
  facet::test::TempDir dir;
  write_mesh(dir / "quads.obj", generate::twisted_quad_grid(4));
  auto res = facet::test::run_cli("spaceframe '" + (dir / "quads.obj").string() + "' -o '" +
                                  (dir / "a").string() + "' --offset 0.1 --quiet");
  EXPECT_EQ(res.exit_code, 2) << res.output;
  EXPECT_NE(res.output.find("facet: error:"), std::string::npos);
  res = facet::test::run_cli("spaceframe '" + (dir / "missing.obj").string() + "' -o '" +
                             (dir / "b").string() + "' --offset 0.1 --quiet");
  EXPECT_EQ(res.exit_code, 2) << res.output;
  // Infeasible offset (beyond the radius on the concave side): exit 1, the report says where.
  PolygonSoup soup = to_soup(generate::hemisphere(4));
  for (auto& f : soup.faces) std::reverse(f.begin(), f.end());
  write_polygon_soup(dir / "bowl.obj", soup);
  res = facet::test::run_cli("spaceframe '" + (dir / "bowl.obj").string() + "' -o '" +
                             (dir / "c").string() + "' --offset 1.5 --boundary open --quiet");
  // The faces collapse; the merge does not make a face one node (no panel), so the close nodes
  // stay and the command fails naming a vertex where the offset is too large: a collapsed face
  // (planarity) or the re-solve's infeasible plane (with --no-merge the solver's planarity test
  // says where the offset is too large).
  EXPECT_EQ(res.exit_code, 1) << res.output;
  EXPECT_NE(res.output.find("vertex "), std::string::npos) << res.output;
  std::ifstream rep(dir / "c" / "report.json");
  const std::string text((std::istreambuf_iterator<char>(rep)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"status\": \"failed\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "c" / "dual.obj"));
  res = facet::test::run_cli("spaceframe '" + (dir / "bowl.obj").string() + "' -o '" +
                             (dir / "d").string() + "' --offset 1.5 --boundary open --no-merge --quiet");
  EXPECT_EQ(res.exit_code, 1) << res.output;
  EXPECT_NE(res.output.find("too large for the design there"), std::string::npos) << res.output;
}

// The exact test covers a non-convex panel by exactly its polygon: a primal triangle through the
// notch of an L-shaped dual face (inside the fan from the face's first corner, outside the
// polygon) does not intersect it; one through the L's body does.
TEST(SpaceFrameChecks, NonConvexPanelIsTestedByItsPolygon) {
  PolygonSoup dual;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}})
    dual.points.push_back({x, y, 1.0});
  dual.faces = {{0, 1, 2, 3, 4, 5}};
  auto spike = [](double x, double y) {
    PolygonSoup s;
    s.points = {{x, y, 0}, {x + 0.05, y, 2}, {x, y + 0.05, 2}};
    s.faces = {{0, 1, 2}};
    return build_polymesh(s, "spike");
  };
  const auto notch = check_layer_intersections(spike(1.3, 1.3), dual, {0}, {});
  EXPECT_EQ(notch.face_pairs, 0);
  EXPECT_EQ(notch.non_simple_dual_faces, 0);
  const auto body = check_layer_intersections(spike(0.5, 0.5), dual, {0}, {});
  EXPECT_EQ(body.face_pairs, 1);
}
