// VSA with planar panels (Section 3.4, Figure 3.7): every panel planar and a simple polygon
// (checked by the independent panel check), non-disk clusters split into disks, --convex, the
// panel check on panels built to violate it, errors, CLI.
#include <gtest/gtest.h>

#include <fstream>
#include <tuple>

#include "facet/core/errors.h"
#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/core/metrics.h"
#include "facet/core/report.h"
#include "facet/planar/panel_check.h"
#include "facet/planar/vsa.h"
#include "test_support.h"

using namespace facet;
using namespace facet::planar;

namespace {

const FabricationCondition* condition(const FabricationReport& r, const std::string& name) {
  for (const auto& c : r.conditions)
    if (c.name == name) return &c;
  return nullptr;
}

/// Runs VSA with K proxies and checks the panels independently: simple, planar (and convex).
VsaResult expect_buildable_panels(const PolyMesh& in, int k, const char* what, bool convex = false,
                                  bool close = true) {
  VsaOptions o;
  o.proxies = k;
  o.convex = convex;
  VsaResult r = vsa_planar(in, o, Progress::none());
  EXPECT_TRUE(r.success) << what << ": " << r.status;
  EXPECT_EQ(r.clusters, k) << what;
  EXPECT_EQ(static_cast<int>(r.mesh.n_faces()), r.regions + r.convex_splits) << what;
  EXPECT_GE(r.regions, k) << what;
  EXPECT_EQ(r.face_cluster.size(), in.n_faces()) << what;
  const FabricationReport fab = check_panels(r.mesh, {1e-8, convex, false});
  EXPECT_TRUE(fab.buildable()) << what << ": " << fab.summary();
  for (double v : face_polygon_planarity(r.mesh)) EXPECT_LT(v, 1e-9) << what;
  if (close) {
    EXPECT_GT(summarize(r.planarity_before).max, 1e-4) << what;  // the solve did something
    EXPECT_LT(surface_distance(r.mesh, in).hausdorff, 0.25) << what;
  }
  return r;
}

/// A polygon mesh from points and faces.
PolyMesh soup(std::vector<Vec3> pts, std::vector<std::vector<int>> faces) {
  PolygonSoup s;
  s.points = std::move(pts);
  s.faces = std::move(faces);
  return build_polymesh(s, "test");
}

}  // namespace

TEST(Vsa, ShellRoofAndSphere) {
  expect_buildable_panels(generate::shell_roof(12), 10, "shell roof");
  expect_buildable_panels(generate::icosphere(3), 24, "icosphere");
}

// Issue 18: on the default shell roof with 20 proxies, clusters that are annuli gave slit
// panels and 6 of 20 panels were non-convex. Now every region is a disk, every panel simple;
// with --convex every panel convex, the extra panels counted.
TEST(Vsa, ShellRoofPanelsSimpleAndConvex) {
  const PolyMesh roof = generate::shell_roof();
  const VsaResult plain = expect_buildable_panels(roof, 20, "shell roof K=20");
  const VsaResult convex = expect_buildable_panels(roof, 20, "shell roof K=20 convex", true);
  EXPECT_GT(convex.convex_splits, 0);
  EXPECT_EQ(static_cast<int>(convex.mesh.n_faces()), static_cast<int>(plain.mesh.n_faces()) + convex.convex_splits);
  EXPECT_EQ(convex.panel_region.size(), convex.mesh.n_faces());
}

// An annular VSA cluster: the two clusters of a torus split by orientation (K = 2) are annuli
// (genus 0, two boundary cycles). They are split into disks, and every panel is simple.
TEST(Vsa, AnnularClustersAreSplitIntoDisks) {
  const VsaResult r = expect_buildable_panels(generate::torus(32, 16), 2, "torus K=2", false, false);
  ASSERT_EQ(r.cluster_genus.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(r.cluster_genus[c], 0);
    EXPECT_EQ(r.cluster_boundaries[c], 2);
  }
  EXPECT_EQ(r.non_disk_clusters, 2);
  EXPECT_GE(r.disk_splits, 2);
  EXPECT_GE(r.regions, 4);
  // Every region is one cluster's, and every face is in one region.
  ASSERT_EQ(r.face_region.size(), r.face_cluster.size());
  for (std::size_t f = 0; f < r.face_region.size(); ++f)
    EXPECT_EQ(r.region_cluster[r.face_region[f]], r.face_cluster[f]);
}

// Clusters of higher genus and several boundary cycles (double torus, few proxies) are split
// into disk regions and solved to planar panels; the repair rounds (20, with the margin test)
// leave no panel that is not simple (with 6 rounds and the exact test alone some were left).
TEST(Vsa, CoarseDoubleTorusEndsWithSimplePlanarPanels) {
  VsaOptions o;
  o.proxies = 6;
  const VsaResult r = vsa_planar(generate::double_torus(3, 2), o, Progress::none());
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_GE(r.non_disk_clusters, 1);
  EXPECT_GT(r.disk_splits, 0);
  EXPECT_GT(r.regions, 6);
  for (double v : face_polygon_planarity(r.mesh)) EXPECT_LT(v, 1e-9);
  const FabricationReport fab = check_panels(r.mesh, {1e-8, false, false});
  const auto* simple = condition(fab, "simple_panels");
  ASSERT_NE(simple, nullptr);
  EXPECT_EQ(simple->count, 0) << fab.summary();
  EXPECT_EQ(condition(fab, "planar_panels")->count, 0);
}

// The repair of non-simple panels (ours, after Section 3.4's solve): on a torus with 50 proxies
// panels' corners come together (a collapsed edge is merged into one corner) and guarded
// re-solves and splits do the rest; every panel ends simple and planar.
TEST(Vsa, RepairMergesCollapsedCornersAndGuardsRegions) {
  VsaOptions o;
  o.proxies = 50;
  const VsaResult r = vsa_planar(generate::torus(), o, Progress::none());
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_GT(r.repair_merges, 0);
  EXPECT_GT(r.repair_guards, 0);
  EXPECT_GT(r.solves, 1);
  const FabricationReport fab = check_panels(r.mesh, {1e-8, false, false});
  EXPECT_TRUE(fab.buildable()) << fab.summary();
  o.repair_rounds = 0;  // without the repair, the same partition leaves non-simple panels
  const VsaResult plain = vsa_planar(generate::torus(), o, Progress::none());
  EXPECT_GT(condition(check_panels(plain.mesh, {1e-8, false, false}), "simple_panels")->count, 0);
}

// The repair runs until no panel is non-simple by a margin stricter than the fabrication
// check's, up to 20 rounds: the generated genus-2 double torus at 16 proxies needs more than 6
// rounds (and leaves a non-simple panel with 6).
TEST(Vsa, RepairRoundsEndWithSimplePanelsOnDoubleTorus) {
  VsaOptions o;
  o.proxies = 16;
  const VsaResult r = vsa_planar(generate::double_torus(), o, Progress::none());
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_GT(r.solves, 7);
  const FabricationReport fab = check_panels(r.mesh, {1e-8, false, false});
  EXPECT_TRUE(fab.buildable()) << fab.summary();
  o.repair_rounds = 6;
  const VsaResult six = vsa_planar(generate::double_torus(), o, Progress::none());
  EXPECT_GT(condition(check_panels(six.mesh, {1e-8, false, false}), "simple_panels")->count, 0);
}

// The merge takes edges up to a fifth of the panel's median edge (`repair_collapse` 0.2): corners
// that came close, not only together, become one corner of four regions. On the double torus at
// 20 proxies that ends with simple panels; merging only edges below 0.02 of the median leaves a
// non-simple one after all rounds.
TEST(Vsa, RepairMergesShortEdgesOnDoubleTorus) {
  VsaOptions o;
  o.proxies = 20;
  EXPECT_EQ(o.repair_collapse, 0.2);
  const VsaResult r = vsa_planar(generate::double_torus(), o, Progress::none());
  ASSERT_TRUE(r.success) << r.status;
  EXPECT_GT(r.repair_merges, 0);
  EXPECT_TRUE(check_panels(r.mesh, {1e-8, false, false}).buildable());
  o.repair_collapse = 0.02;
  const VsaResult tight = vsa_planar(generate::double_torus(), o, Progress::none());
  EXPECT_GT(condition(check_panels(tight.mesh, {1e-8, false, false}), "simple_panels")->count, 0);
}

// The repair's patience rule: stop once the fewest non-simple panels of any round has not
// fallen for `patience` rounds (0: never). On the double torus at 16 proxies the count does not
// fall every round, so patience 1 ends the repair with fewer solves than without the rule.
TEST(Vsa, RepairPatienceStopsWhenTheFewestNonSimpleStalls) {
  EXPECT_FALSE(repair_stalled(5, 5, 3));
  EXPECT_FALSE(repair_stalled(7, 5, 3));
  EXPECT_TRUE(repair_stalled(8, 5, 3));
  EXPECT_TRUE(repair_stalled(9, 5, 3));
  EXPECT_FALSE(repair_stalled(100, 0, 0));
  VsaOptions o;
  o.proxies = 16;
  o.repair_patience = 0;
  const VsaResult off = vsa_planar(generate::double_torus(), o, Progress::none());
  ASSERT_TRUE(off.success) << off.status;
  o.repair_patience = 1;
  const VsaResult one = vsa_planar(generate::double_torus(), o, Progress::none());
  ASSERT_TRUE(one.success) << one.status;
  EXPECT_LT(one.solves, off.solves);
  EXPECT_GE(one.solves, 2);
  o.repair_patience = -1;
  EXPECT_THROW(vsa_planar(generate::double_torus(), o, Progress::none()), InputError);
}

// The independent panel check on panels built to violate each condition.
TEST(PanelCheck, NamesTheFailingPanels) {
  // Face 0: a unit square (fine). Face 1: an L-shaped hexagon (simple, not convex). Face 2: a
  // slit polygon around a hole (two corners doubled, as a bridged annulus was). Face 3: a bowtie.
  // Face 4: a non-planar quad.
  const PolyMesh m = soup(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},                               // 0-3
       {2, 0, 0}, {4, 0, 0}, {4, 1, 0}, {3, 1, 0}, {3, 2, 0}, {2, 2, 0},         // 4-9
       {5, 0, 0}, {8, 0, 0}, {8, 3, 0}, {5, 3, 0}, {6, 1, 0}, {6, 2, 0}, {7, 2, 0}, {7, 1, 0},  // 10-17
       {9, 0, 0}, {10, 1, 0}, {10, 0, 0}, {9, 1, 0},                             // 18-21
       {11, 0, 0}, {12, 0, 0}, {12, 1, 0.5}, {11, 1, 0},                         // 22-25
       {5, 0, 0}, {6, 1, 0}},  // 26, 27: second copies of 10 and 14 (the slit's two sides)
      {{0, 1, 2, 3}, {4, 5, 6, 7, 8, 9}, {10, 11, 12, 13, 26, 14, 15, 16, 17, 27}, {18, 19, 20, 21},
       {22, 23, 24, 25}});
  FabricationReport r = check_panels(m, {1e-8, true, false});
  const auto* simple = condition(r, "simple_panels");
  const auto* planar = condition(r, "planar_panels");
  const auto* convex = condition(r, "convex_panels");
  ASSERT_TRUE(simple && planar && convex);
  EXPECT_EQ(simple->elements, (std::vector<long>{2, 3}));
  EXPECT_EQ(planar->elements, (std::vector<long>{4}));
  EXPECT_EQ(convex->elements, (std::vector<long>{1, 2, 3}));
  EXPECT_FALSE(r.buildable());
  EXPECT_NE(r.summary().find("simple_panels (2 faces: 2, 3)"), std::string::npos) << r.summary();
  // Convexity is a condition only when asked for; non-simple panels may be accepted knowingly.
  r = check_panels(m, {1e-8, false, true});
  EXPECT_EQ(condition(r, "convex_panels"), nullptr);
  EXPECT_TRUE(condition(r, "simple_panels")->allowed);
  EXPECT_EQ(r.blocking().size(), 1u);  // planar_panels still blocks
  // A loose planarity tolerance accepts the bent quad (0.5 of a diagonal of ~12.4: 0.04).
  r = check_panels(m, {0.05, false, true});
  EXPECT_TRUE(r.buildable()) << r.summary();
}

TEST(Vsa, BadInput) {
  VsaOptions o;
  o.proxies = 4;
  EXPECT_THROW(vsa_planar(generate::twisted_quad_grid(4), o, Progress::none()), InputError);
  o.proxies = 100000;
  EXPECT_THROW(vsa_planar(generate::icosphere(2), o, Progress::none()), InputError);
  o.proxies = 0;
  o.error_drop = 2;
  EXPECT_THROW(vsa_planar(generate::icosphere(2), o, Progress::none()), InputError);
}

TEST(VsaCli, WritesPanelsAndPartition) {
  facet::test::TempDir dir;
  write_mesh(dir / "ico.obj", generate::icosphere(3));
  auto res = facet::test::run_cli("vsa '" + (dir / "ico.obj").string() + "' --proxies 12 -o '" +
                                  (dir / "panels.obj").string() + "' --report '" +
                                  (dir / "r.json").string() + "' --quiet");
  ASSERT_EQ(res.exit_code, 0) << res.output;
  const PolyMesh panels = read_mesh(dir / "panels.obj");
  EXPECT_EQ(panels.n_faces(), 12u);
  EXPECT_LT(summarize(face_polygon_planarity(panels)).max, 1e-9);
  EXPECT_FALSE(std::filesystem::exists(dir / "panels.partial.obj"));
  std::ifstream ply(dir / "panels.partition.ply");
  std::string header((std::istreambuf_iterator<char>(ply)), std::istreambuf_iterator<char>());
  EXPECT_NE(header.find("property uchar red"), std::string::npos);
  const json report = json::parse(std::ifstream(dir / "r.json"));
  EXPECT_TRUE(report["fabrication"]["pass"].get<bool>());
  EXPECT_EQ(report["fabrication"]["conditions"].size(), 2u);
  res = facet::test::run_cli("vsa '" + (dir / "ico.obj").string() + "' --proxies abc -o '" +
                             (dir / "x.obj").string() + "' --quiet");
  EXPECT_EQ(res.exit_code, 2) << res.output;
  EXPECT_NE(res.output.find("facet: error:"), std::string::npos);
}

// A failing fabrication condition (here planar_panels with a tolerance no float meets): exit 1,
// the panels named, nothing written; with --keep-partial the rejected panels are kept as
// OUT.partial.obj.
TEST(VsaCli, FailedConditionWritesNothing) {
  facet::test::TempDir dir;
  write_mesh(dir / "roof.obj", generate::shell_roof(12));
  const std::string base = "vsa '" + (dir / "roof.obj").string() + "' --proxies 10 -o '" +
                           (dir / "p.obj").string() + "' --check-planarity 1e-300 --quiet --report '" +
                           (dir / "r.json").string() + "'";
  auto res = facet::test::run_cli(base);
  EXPECT_EQ(res.exit_code, 1) << res.output;
  EXPECT_NE(res.output.find("planar_panels ("), std::string::npos) << res.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "p.obj"));
  EXPECT_FALSE(std::filesystem::exists(dir / "p.partial.obj"));
  EXPECT_FALSE(std::filesystem::exists(dir / "p.partition.ply"));
  const json report = json::parse(std::ifstream(dir / "r.json"));
  EXPECT_FALSE(report["fabrication"]["pass"].get<bool>());
  EXPECT_EQ(report["status"], "failed");
  res = facet::test::run_cli(base + " --keep-partial");
  EXPECT_EQ(res.exit_code, 1) << res.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "p.partial.obj"));
  EXPECT_FALSE(std::filesystem::exists(dir / "p.obj"));
}
