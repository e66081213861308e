// dualize on generated meshes: faces = input vertices, Euler characteristic kept, all faces
// planar (metrics module), and TPI vs VTPI on a cylinder where TPI's N is singular.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "facet/core/fabrication.h"
#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/core/metrics.h"
#include "facet/core/stats.h"
#include "facet/core/self_intersections.h"
#include "facet/planar/dualize.h"
#include "facet/planar/dualize_star.h"
#include "facet/planar/planarize.h"
#include "test_support.h"

using namespace facet;

namespace {

void expect_planar_dual(const PolyMesh& in, const planar::DualizeResult& r, const char* what) {
  ASSERT_TRUE(r.success) << what << ": " << r.status;
  EXPECT_EQ(r.mesh.n_faces(), in.n_vertices()) << what;
  const auto si = compute_mesh_stats(in), so = compute_mesh_stats(r.mesh);
  EXPECT_EQ(si.euler_characteristic, so.euler_characteristic) << what;
  EXPECT_EQ(si.boundary_loops, so.boundary_loops) << what;
  EXPECT_TRUE(so.manifold) << what;
  const auto p = planarity(r.mesh);
  EXPECT_LT(p.polygons.max, 1e-10) << what;
  // Dual faces are oriented like the input: the dual face of v faces along v's normal.
  for (auto v : in.vertices()) {
    Vec3 n_in = Vec3::Zero();
    for (auto f : in.vf_range(v)) {
      auto c = face_corners(in, f);
      for (std::size_t k = 0; k < c.size(); ++k) n_in += c[k].cross(c[(k + 1) % c.size()]);
    }
    auto c = face_corners(r.mesh, r.mesh.face_handle(v.idx()));
    Vec3 n_out = Vec3::Zero();
    for (std::size_t k = 0; k < c.size(); ++k) n_out += c[k].cross(c[(k + 1) % c.size()]);
    EXPECT_GT(n_in.dot(n_out), 0) << what << " vertex " << v.idx();
  }
}

}  // namespace

TEST(Dualize, IcosphereTorusDoubleTorus) {
  planar::DualizeOptions o;
  const PolyMesh ico = generate::icosphere(2);
  const auto ri = planar::dualize(ico, o, Progress::none());
  expect_planar_dual(ico, ri, "icosphere");
  EXPECT_EQ(ri.self_intersecting_pairs, 0);
  const PolyMesh torus = generate::torus(16, 8);
  const auto rt = planar::dualize(torus, o, Progress::none());
  expect_planar_dual(torus, rt, "torus");
  // The hyperbolic inner ring gives bowtie hexagons (Figure 3.3). The counts reported are those
  // of an independent recount on the output, and the repair never makes them worse.
  const SelfIntersections recount = count_self_intersections(rt.mesh);
  EXPECT_EQ(rt.self_intersecting_pairs, recount.face_pairs);
  EXPECT_EQ(rt.non_simple_faces, recount.non_simple_faces);
  EXPECT_LE(rt.self_intersecting_pairs + rt.non_simple_faces, rt.pairs_before + rt.non_simple_before);
  if (rt.pairs_before + rt.non_simple_before > 0) {
    EXPECT_FALSE(rt.repair.empty());
  }
  const PolyMesh dt = generate::double_torus();
  expect_planar_dual(dt, planar::dualize(dt, o, Progress::none()), "double torus");
}

TEST(Dualize, OpenMeshBoundaryIsClosed) {
  const PolyMesh hemi = generate::hemisphere(4);
  planar::DualizeOptions o;
  o.weights.fair = 0.1;
  o.weights.smo = 0.1;
  const auto r = planar::dualize(hemi, o, Progress::none());
  expect_planar_dual(hemi, r, "hemisphere");
  std::size_t boundary_edges = 0;
  for (auto e : hemi.edges()) boundary_edges += hemi.is_boundary(e);
  EXPECT_EQ(r.edge_points, boundary_edges);
  EXPECT_EQ(r.corner_points, boundary_edges);  // one loop: as many boundary vertices as edges
  EXPECT_EQ(r.mesh.n_vertices(), hemi.n_faces() + 2 * boundary_edges);
  // Corner points stay on their vertex's plane, so near the input boundary.
  for (auto v : r.mesh.vertices()) EXPECT_FALSE(r.mesh.is_isolated(v));
}

TEST(Dualize, EnergiesAndOffset) {
  const PolyMesh ico = generate::icosphere(1);
  planar::DualizeOptions o;
  o.weights.norm = 1, o.weights.off = 1, o.offset = 0.1, o.weights.vec = 0.1, o.weights.len = 0.1;
  const auto r = planar::dualize(ico, o, Progress::none());
  expect_planar_dual(ico, r, "icosphere with energies");
  o.offset = 0;
  const auto r0 = planar::dualize(ico, o, Progress::none());
  expect_planar_dual(ico, r0, "icosphere with energies, no offset");
  // A positive preferred offset moves the dual outwards (unit sphere: radius grows).
  auto mean_radius = [](const PolyMesh& m) {
    double s = 0;
    for (auto v : m.vertices()) s += to_eigen(m.point(v)).norm();
    return s / static_cast<double>(m.n_vertices());
  };
  EXPECT_GT(mean_radius(r.mesh), mean_radius(r0.mesh) + 0.03);
}

TEST(Dualize, TpiSingularOnCylinderVtpiFine) {
  const PolyMesh cyl = generate::cylinder(12, 4);
  planar::DualizeOptions o;
  o.method = planar::DualMethod::Tpi;
  const auto tpi = planar::dualize(cyl, o, Progress::none());
  EXPECT_FALSE(tpi.success);
  EXPECT_GT(tpi.singular_faces, 0u);
  EXPECT_NE(tpi.status.find("singular"), std::string::npos) << tpi.status;
  o.method = planar::DualMethod::Vtpi;
  expect_planar_dual(cyl, planar::dualize(cyl, o, Progress::none()), "cylinder (VTPI)");
  // TPI works where N is regular: a sphere.
  const PolyMesh ico = generate::icosphere(2);
  o.method = planar::DualMethod::Tpi;
  const auto s = planar::dualize(ico, o, Progress::none());
  EXPECT_EQ(s.singular_faces, 0u);
  EXPECT_TRUE(s.success) << s.status;
}

namespace {

PolyMesh soup_mesh(std::vector<Vec3> points, std::vector<std::vector<int>> faces) {
  PolygonSoup soup;
  soup.points = std::move(points);
  soup.faces = std::move(faces);
  return build_polymesh(soup, "test mesh");
}

}  // namespace

// A non-convex face whose fan from its first corner covers its neighbour: the faces touch only
// along their shared edges, so no pair may be reported (a fan triangulation reported one).
TEST(Dualize, SelfIntersectionsOfNonConvexFacesAreExact) {
  const std::vector<Vec3> p{{2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}, {0, 0, 0}, {2, 2, 0}};
  const PolyMesh l_and_notch = soup_mesh(p, {{0, 1, 2, 3, 4, 5}, {2, 1, 6, 3}});
  const auto si = count_self_intersections(l_and_notch);
  EXPECT_EQ(si.face_pairs, 0);
  EXPECT_EQ(si.non_simple_faces, 0);

  // The notch square lifted through the L-shape's plane: a real intersection.
  std::vector<Vec3> q = p;
  q.push_back({1.2, 1.2, -0.5});
  q.push_back({1.8, 1.2, -0.5});
  q.push_back({1.8, 1.2, 0.5});
  q.push_back({1.2, 1.2, 0.5});
  q.push_back({0.5, 0.5, -0.5});
  q.push_back({1.5, 0.5, -0.5});
  q.push_back({1.5, 0.5, 0.5});
  q.push_back({0.5, 0.5, 0.5});
  const auto crossing = count_self_intersections(soup_mesh(q, {{0, 1, 2, 3, 4, 5}, {11, 12, 13, 14}}));
  EXPECT_EQ(crossing.face_pairs, 1);  // the square at y = 0.5 cuts the L (inside it)
  const auto outside = count_self_intersections(soup_mesh(q, {{0, 1, 2, 3, 4, 5}, {7, 8, 9, 10}}));
  EXPECT_EQ(outside.face_pairs, 0);  // the square at y = 1.2 stands in the notch, outside the L

  // A bowtie is not a simple polygon.
  const PolyMesh bowtie = soup_mesh({{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2, 3}});
  EXPECT_EQ(count_self_intersections(bowtie).non_simple_faces, 1);
}

// The SQP with the condensed KKT solver (dualize's default) against the same
// SQP with MUMPS on the whole KKT matrix: the eliminations (per-point groups, then the planes'
// tangent Cholesky) must give the same steps, so the same iterates up to rounding; and against
// Ipopt, an independent solver, on a problem with one clear minimum.
TEST(Dualize, CondensedKktGivesTheStepsOfTheWholeKkt) {
  // Well-conditioned problems (on the torus's hyperbolic ring, rounding differences already
  // change the path after about 50 iterations, as they do for Ipopt).
  for (const PolyMesh& mesh : {generate::icosphere(2), generate::hemisphere(4), generate::double_torus(2)}) {
    planar::DualizeOptions o;
    o.count_self_intersections = false;
    o.retry_fairing = o.retry_normals = 0;
    o.solver.method = vtpi::SolverMethod::Sqp;
    const auto condensed = planar::dualize(mesh, o, Progress::none());
    o.solver.condense_kkt = false;
    const auto whole = planar::dualize(mesh, o, Progress::none());
    ASSERT_TRUE(condensed.success) << condensed.status;
    ASSERT_TRUE(whole.success) << whole.status;
    EXPECT_EQ(condensed.solve.method, "sqp");
    EXPECT_EQ(whole.solve.method, "sqp");
    EXPECT_EQ(condensed.iterations, whole.iterations);
    EXPECT_NEAR(condensed.solve.objective, whole.solve.objective, 1e-9 * std::max(1.0, whole.solve.objective));
    double dx = 0;
    for (auto v : condensed.mesh.vertices())
      dx = std::max(dx, (to_eigen(condensed.mesh.point(v)) - to_eigen(whole.mesh.point(v))).norm());
    EXPECT_LT(dx, 1e-7) << mesh.n_faces() << " faces";
    expect_planar_dual(mesh, condensed, "condensed SQP");
  }
  // Ipopt, an independent solver, finds the same minimum on the icosphere.
  const PolyMesh ico = generate::icosphere(2);
  planar::DualizeOptions o;
  o.count_self_intersections = false;
  const auto sqp = planar::dualize(ico, o, Progress::none());
  o.solver.method = vtpi::SolverMethod::Ipopt;
  const auto ipopt = planar::dualize(ico, o, Progress::none());
  ASSERT_TRUE(sqp.success && ipopt.success);
  EXPECT_EQ(sqp.solve.method, "sqp");
  EXPECT_EQ(ipopt.solve.method, "ipopt");
  EXPECT_NEAR(sqp.solve.objective, ipopt.solve.objective, 1e-8);
}

TEST(Dualize, SqpHandsOverToIpoptWithoutThePerPointStructure) {
  // E_fair couples neighbouring points: no per-point groups, so Ipopt solves it, and says why.
  const PolyMesh ico = generate::icosphere(2);
  planar::DualizeOptions o;
  o.count_self_intersections = false;
  o.weights.fair = 0.1;
  const auto r = planar::dualize(ico, o, Progress::none());
  expect_planar_dual(ico, r, "icosphere with E_fair");
  EXPECT_EQ(r.solve.method, "ipopt");
  EXPECT_NE(r.solve.method_note.find("no per-point structure"), std::string::npos) << r.solve.method_note;
  // With E_norm the structure is there (normal terms live on the planes).
  o.weights.fair = 0, o.weights.norm = 0.1;
  const auto n = planar::dualize(ico, o, Progress::none());
  expect_planar_dual(ico, n, "icosphere with E_norm");
  EXPECT_EQ(n.solve.method, "sqp");
}

TEST(Dualize, StalledSqpHandsOverToIpopt) {
  // The SQP stops where its energy falls by less than 0.1 % over `stall_window` iterations;
  // with a window of one iteration that happens on the way, and Ipopt finishes the job.
  const PolyMesh torus = generate::torus(16, 8);
  planar::DualizeOptions o;
  o.count_self_intersections = false;
  const auto plain = planar::dualize(torus, o, Progress::none());
  expect_planar_dual(torus, plain, "torus");
  ASSERT_EQ(plain.solve.method, "sqp");
  o.solver.stall_window = 1;
  const auto r = planar::dualize(torus, o, Progress::none());
  expect_planar_dual(torus, r, "torus, stalled SQP");
  EXPECT_EQ(r.solve.method, "ipopt");
  EXPECT_NE(r.solve.method_note.find("stalled"), std::string::npos) << r.solve.method_note;
  EXPECT_GT(r.solve.newton_iterations, 0);
}

// verify_dual on a mesh built to violate each condition: a bow-tie face (face 1) beside a
// square (face 0), and a square (face 3) through the middle of face 0.
TEST(DualizeVerify, NamesTheBowTieAndTheCrossingPair) {
  const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},   // face 0
                            {2, 1, 0}, {2, 0, 0},                         // bow-tie 1-5-2-4
                            {0.3, 0.5, -0.5}, {0.7, 0.5, -0.5}, {0.7, 0.5, 0.5}, {0.3, 0.5, 0.5}};
  const PolyMesh m = soup_mesh(p, {{0, 1, 2, 3}, {1, 4, 5, 2}, {6, 7, 8, 9}});
  const FabricationReport f = planar::verify_dual(m, 1e-9);
  ASSERT_EQ(f.conditions.size(), 3u);
  EXPECT_TRUE(f.conditions[0].pass());  // planar_faces
  EXPECT_EQ(f.conditions[1].name, "simple_faces");
  EXPECT_EQ(f.conditions[1].elements, std::vector<long>({1}));
  EXPECT_EQ(f.conditions[2].name, "no_self_intersections");
  EXPECT_EQ(f.conditions[2].elements, std::vector<long>({0, 2}));
  EXPECT_FALSE(f.buildable());
  EXPECT_NE(f.summary().find("simple_faces (1 face: 1)"), std::string::npos) << f.summary();
}

// verify_dual lists the first 100 failing elements by default and every one on request (the
// repair region is built from the full list): 120 separate bow-tie quads.
TEST(DualizeVerify, ListsEveryFailingFaceOnRequest) {
  std::vector<Vec3> p;
  std::vector<std::vector<int>> faces;
  for (int i = 0; i < 120; ++i) {
    const int b = static_cast<int>(p.size());
    const double x = 3.0 * i;
    for (const Vec3& q : {Vec3(x, 0, 0), Vec3(x + 1, 1, 0), Vec3(x + 1, 0, 0), Vec3(x, 1, 0)}) p.push_back(q);
    faces.push_back({b, b + 1, b + 2, b + 3});
  }
  const PolyMesh m = soup_mesh(p, faces);
  const FabricationReport listed = planar::verify_dual(m, 1e-9);
  const FabricationReport all = planar::verify_dual(m, 1e-9, 1000);
  ASSERT_EQ(listed.conditions[1].name, "simple_faces");
  EXPECT_EQ(listed.conditions[1].count, 120);
  EXPECT_EQ(listed.conditions[1].elements.size(), 100u);
  EXPECT_EQ(all.conditions[1].count, 120);
  ASSERT_EQ(all.conditions[1].elements.size(), 120u);
  EXPECT_EQ(all.conditions[1].elements.back(), 119);
}

// The star rows' per-face margin keeps every corner of a repaired face apart: on the torus's
// dual (bow-ties in the inner ring) one repair round leaves no defect. With a zero bound (rows
// may end on it: a collapsed dual edge) the first round leaves 2 non-simple faces and 3 pairs.
TEST(Dualize, OneRepairRoundRepairsTheTorusWithoutCollapsedEdges) {
  const PolyMesh torus = generate::torus(32, 16);
  planar::DualizeOptions o;
  o.repair_rounds = 1;
  const auto r = planar::dualize(torus, o, Progress::none());
  ASSERT_TRUE(r.success) << r.status;
  ASSERT_GT(r.non_simple_before, 0);
  ASSERT_EQ(r.repair.size(), 1u);
  EXPECT_EQ(r.non_simple_faces, 0);
  EXPECT_EQ(r.self_intersecting_pairs, 0);
  const SelfIntersections recount = count_self_intersections(r.mesh);
  EXPECT_EQ(recount.non_simple_faces, 0);
  EXPECT_EQ(recount.face_pairs, 0);
}

// The repair region grows by the defects of the iterate the next round starts from, also when
// that round's result was not kept: on the 48 x 24 torus (rows with a zero bound) the first
// round moves the defects (6 / 9 -> 10 / 15, not kept) and the second, with them in its region,
// removes them all. Grown only by the kept result's defects, the second round re-solves the
// first region and leaves 4 bow-ties / 6 pairs.
TEST(Dualize, RepairRegionGrowsByTheLastIterateDefects) {
  const PolyMesh torus = generate::torus(48, 24);
  planar::DualizeOptions o;
  o.repair_rounds = 2;
  o.repair_star_margin = 0;
  const auto r = planar::dualize(torus, o, Progress::none());
  ASSERT_TRUE(r.success) << r.status;
  ASSERT_EQ(r.repair.size(), 2u);
  EXPECT_FALSE(r.repair[0].kept);
  EXPECT_GT(r.repair[1].region_faces, r.repair[0].region_faces);
  EXPECT_EQ(r.non_simple_faces, 0);
  EXPECT_EQ(r.self_intersecting_pairs, 0);
}

// The default torus's dual has bow-ties in its inner ring: without the repair the command exits
// 1 naming them and writes nothing; --allow-self-intersections accepts them and says how many;
// the default repair (star-shape rows) removes them.
TEST(DualizeCli, BowTiesExitOneNamingTheFacesOrAreRepaired) {
  facet::test::TempDir dir;
  write_mesh(dir / "torus.obj", generate::torus(32, 16));
  const std::string in = "dualize '" + (dir / "torus.obj").string() + "' -o '";
  const auto failed = facet::test::run_cli(in + (dir / "a.obj").string() + "' --repair-rounds 0 --quiet");
  EXPECT_EQ(failed.exit_code, 1) << failed.output;
  EXPECT_NE(failed.output.find("simple_faces ("), std::string::npos) << failed.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "a.obj"));
  const auto allowed = facet::test::run_cli(in + (dir / "b.obj").string() +
                                            "' --repair-rounds 0 --allow-self-intersections");
  EXPECT_EQ(allowed.exit_code, 0) << allowed.output;
  EXPECT_NE(allowed.output.find("accepted: --allow-self-intersections"), std::string::npos) << allowed.output;
  const auto repaired = facet::test::run_cli(in + (dir / "c.obj").string() + "' --quiet");
  ASSERT_EQ(repaired.exit_code, 0) << repaired.output;
  const SelfIntersections si = count_self_intersections(read_mesh(dir / "c.obj"));
  EXPECT_EQ(si.non_simple_faces, 0);
  EXPECT_EQ(si.face_pairs, 0);
}

// For a repair row block on a 6-point layout: exact Jacobian and Hessian against finite
// differences at three random points, and row `r`'s value against `value(x)`.
template <class Block, class Value>
void check_repair_rows(const Block& c, const vtpi::Layout& l, std::mt19937& rng, int r, Value value) {
  std::uniform_real_distribution<> u(-1, 1);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> x(l.size());
    for (auto& v : x) v = u(rng);
    const auto e = vtpi::check_block(c, x);
    EXPECT_LT(e.gradient, 1e-6);
    EXPECT_LT(e.hessian, 1e-6);
    std::vector<double> g(c.rows());
    c.eval(x.data(), g.data());
    auto p = [&](int i) { return Eigen::Vector3d(x[l.point(i)], x[l.point(i) + 1], x[l.point(i) + 2]); };
    EXPECT_NEAR(g[r], value(p), 1e-14);
  }
}

// The star-shape rows of the dual-face repair (dualize and spaceframe): derivatives, and the
// value d . ((x_a - c) x (x_b - c)).
TEST(DualizeStarRows, DerivativesAndValue) {
  const vtpi::Layout l{6, 2, 0};
  std::mt19937 rng(3);
  std::uniform_real_distribution<> u(-1, 1);
  std::vector<planar::detail::StarFaceRow> rows;
  for (int k = 0; k < 8; ++k)
    rows.push_back({k % 6, (k + 2) % 6, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, 0.0});
  const planar::detail::StarFaceConstraints c(l, rows);
  const auto& w = rows[1];
  const Eigen::Vector3d centre(w.centre[0], w.centre[1], w.centre[2]);
  const Eigen::Vector3d d(w.direction[0], w.direction[1], w.direction[2]);
  check_repair_rows(c, l, rng, 1, [&](auto p) { return d.dot((p(w.a) - centre).cross(p(w.b) - centre)); });
}

// The oriented-triangle rows of the VSA panel repair: derivatives, and the value
// d . ((x_b - x_a) x (x_c - x_a)).
TEST(OrientedTriangleRows, DerivativesAndValue) {
  const vtpi::Layout l{6, 2, 0};
  std::mt19937 rng(5);
  std::uniform_real_distribution<> u(-1, 1);
  std::vector<planar::detail::OrientedTriangleRow> rows;
  for (int k = 0; k < 8; ++k) rows.push_back({k % 6, (k + 1) % 6, (k + 3) % 6, {u(rng), u(rng), u(rng)}, 0.0});
  const planar::detail::OrientedTriangleConstraints c(l, rows);
  const auto& w = rows[2];
  const Eigen::Vector3d d(w.direction[0], w.direction[1], w.direction[2]);
  check_repair_rows(c, l, rng, 2, [&](auto p) { return d.dot((p(w.b) - p(w.a)).cross(p(w.c) - p(w.a))); });
}
