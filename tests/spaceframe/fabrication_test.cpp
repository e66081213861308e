// Space-frame fabrication conditions and cutting list (issue #18 items 2 and 4) on frames built
// to violate them: two coincident adjacent nodes, a zero-length strut; and the CLI on the
// generated shell roof, whose first solve has coincident nodes that the default merge removes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

#include "facet/core/errors.h"
#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/spaceframe/fabrication.h"
#include "facet/spaceframe/spaceframe.h"
#include "test_support.h"

using namespace facet;
using namespace facet::spaceframe;

namespace {

const FabricationCondition& condition(const FabricationReport& r, const std::string& name) {
  for (const auto& c : r.conditions)
    if (c.name == name) return c;
  throw std::runtime_error("no condition " + name);
}

SpaceFrameResult hemisphere_frame(PolyMesh& mesh) {
  mesh = generate::hemisphere(3);
  SpaceFrameOptions o;
  o.offset = 0.1;
  SpaceFrameResult r = build_space_frame(mesh, o, Progress::none());
  EXPECT_TRUE(r.success) << r.status;
  return r;
}

}  // namespace

TEST(SpaceFrameFabrication, NamesCoincidentNodesAndZeroLengthStruts) {
  PolyMesh mesh;
  SpaceFrameResult r = hemisphere_frame(mesh);
  FabricationLimits lim;
  lim.min_node_distance = 1e-4;
  const FabricationReport clean = verify_space_frame(mesh, r.dual, r.struts, lim);
  EXPECT_TRUE(clean.buildable()) << clean.summary();

  // Two adjacent nodes of the first dual face 1e-9 apart (not one node).
  const int a = r.dual.faces[0][0], b = r.dual.faces[0][1];
  PolygonSoup bad = r.dual;
  bad.points[b] = bad.points[a] + Vec3(1e-9, 0, 0);
  // A strut of length 0: the node of strut 5 moved onto its primal vertex.
  const auto [vi, nj] = r.struts[5];
  const auto& pv = mesh.point(PolyMesh::VertexHandle(vi));
  bad.points[nj] = Vec3(pv[0], pv[1], pv[2]);
  const FabricationReport f = verify_space_frame(mesh, bad, r.struts, lim);
  const int nv = static_cast<int>(mesh.n_vertices());
  const auto& nodes = condition(f, "distinct_nodes");
  ASSERT_GE(nodes.elements.size(), 2u);
  bool named = false;
  for (std::size_t k = 0; k + 1 < nodes.elements.size(); k += 2)
    named |= nodes.elements[k] == nv + std::min(a, b) && nodes.elements[k + 1] == nv + std::max(a, b);
  EXPECT_TRUE(named) << f.summary();
  const auto& struts = condition(f, "strut_length");
  EXPECT_NE(std::find(struts.elements.begin(), struts.elements.end(), 5L), struts.elements.end())
      << f.summary();
  EXPECT_FALSE(f.buildable());
}

TEST(SpaceFrameFabrication, CuttingListSubtractsTheNodeAllowances) {
  PolyMesh mesh;
  const SpaceFrameResult r = hemisphere_frame(mesh);
  CuttingOptions o;
  o.node_diameter = 0.05, o.strut_diameter = 0.03, o.length_tolerance = 0.01;
  const CuttingList cl = cutting_list(mesh, r.dual.points, r.dual.faces, r.struts, o);
  EXPECT_NEAR(cl.allowance, 0.02, 1e-15);  // sqrt(0.025^2 - 0.015^2)
  ASSERT_EQ(cl.struts.size(), r.struts.size());
  long counted = 0;
  for (const auto& [len, n] : cl.classes) counted += n;
  EXPECT_EQ(counted, static_cast<long>(r.struts.size()));
  for (std::size_t k = 0; k < cl.struts.size(); ++k) {
    const auto& c = cl.struts[k];
    const auto& pv = mesh.point(PolyMesh::VertexHandle(r.struts[k][0]));
    const double d = (r.dual.points[r.struts[k][1]] - Vec3(pv[0], pv[1], pv[2])).norm();
    EXPECT_NEAR(c.cut_length, d - 0.04, 1e-12);
    EXPECT_NEAR(cl.classes[c.length_class].first, c.cut_length, 0.005 + 1e-12);
    EXPECT_GE(c.angle_primal, 0);
    EXPECT_LT(c.angle_primal, 90);  // the dual layer is in front of the primal one
    EXPECT_LT(c.angle_dual, 90);
  }
  o.strut_diameter = 0.06;
  EXPECT_THROW(cutting_list(mesh, r.dual.points, r.dual.faces, r.struts, o), InputError);
}

// The shell roof's first solve has adjacent nodes closer than 1e-6: with --no-merge the command
// exits 1 naming the node pairs and writes no frame; by default they are merged (Section 5.2).
TEST(SpaceFrameCli, CoincidentNodesMergedByDefaultElseNamed) {
  facet::test::TempDir dir;
  write_mesh(dir / "roof.obj", generate::shell_roof());
  const std::string in = "spaceframe '" + (dir / "roof.obj").string() + "' --offset 0.05 --quiet -o '";
  const auto failed = facet::test::run_cli(in + (dir / "a").string() + "' --no-merge");
  EXPECT_EQ(failed.exit_code, 1) << failed.output;
  EXPECT_NE(failed.output.find("distinct_nodes ("), std::string::npos) << failed.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "a" / "dual.obj"));
  const auto merged = facet::test::run_cli(in + (dir / "b").string() + "' --node-diameter 0.001 --strut-diameter 0.0005");
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  std::ifstream csv(dir / "b" / "struts.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "id,primal_node,dual_node,length,cut_length,angle_primal_deg,angle_dual_deg,length_class,same_as");
  EXPECT_TRUE(std::filesystem::exists(dir / "b" / "strut_classes.csv"));
}

// Where merged nodes make two struts one (same primal node, equal dual node), the cutting list
// names the first for the second and counts it once in the classes.
TEST(SpaceFrameFabrication, CoincidentStrutsAreCutOnce) {
  PolyMesh mesh;
  SpaceFrameResult r = hemisphere_frame(mesh);
  const long before = cutting_list(mesh, r.dual.points, r.dual.faces, r.struts, CuttingOptions{}).distinct;
  // Make the dual nodes of two struts from the same primal node one point.
  int s0 = -1, s1 = -1;
  for (std::size_t a = 0; a < r.struts.size() && s1 < 0; ++a)
    for (std::size_t b = a + 1; b < r.struts.size(); ++b)
      if (r.struts[a][0] == r.struts[b][0] && r.dual.points[r.struts[a][1]] != r.dual.points[r.struts[b][1]]) {
        s0 = static_cast<int>(a), s1 = static_cast<int>(b);
        break;
      }
  ASSERT_GE(s1, 0);
  r.dual.points[r.struts[s1][1]] = r.dual.points[r.struts[s0][1]];
  const CuttingList cl = cutting_list(mesh, r.dual.points, r.dual.faces, r.struts, CuttingOptions{});
  EXPECT_EQ(cl.struts[s0].same_as, -1);
  EXPECT_EQ(cl.struts[s1].same_as, s0);
  long counted = 0, own = 0;
  for (const auto& [len, n] : cl.classes) counted += n;
  for (const auto& c : cl.struts) own += c.same_as < 0 ? 1 : 0;
  // Every primal node with struts to both dual nodes loses one strut to cut.
  std::set<int> at0, at1;
  for (const auto& st : r.struts) {
    if (st[1] == r.struts[s0][1]) at0.insert(st[0]);
    if (st[1] == r.struts[s1][1]) at1.insert(st[0]);
  }
  long shared = 0;
  for (int v : at0) shared += at1.count(v);
  EXPECT_GE(shared, 1);
  EXPECT_EQ(counted, before - shared);
  EXPECT_EQ(own, counted);
  EXPECT_EQ(cl.distinct, counted);
}

// Merging never leaves a dual face fewer than 3 distinct nodes (no panel), however large the
// threshold: the pairs that would are kept apart and counted.
TEST(SpaceFrameFabrication, MergingNeverCollapsesADualFace) {
  const PolyMesh mesh = generate::hemisphere(3);
  SpaceFrameOptions o;
  o.offset = 0.1;
  o.merge_distance = 2.0 * mean_edge_length(mesh);
  const SpaceFrameResult r = build_space_frame(mesh, o, Progress::none());
  EXPECT_GT(r.merged_nodes, 0);
  EXPECT_GT(r.refused_merges, 0);
  for (std::size_t f = 0; f < r.dual.faces.size(); ++f) {
    std::vector<Vec3> distinct;
    for (int k : r.dual.faces[f])
      if (std::find(distinct.begin(), distinct.end(), r.dual.points[k]) == distinct.end())
        distinct.push_back(r.dual.points[k]);
    EXPECT_GE(distinct.size(), 3u) << "face " << f;
  }
}

// simple_dual_faces (independent of the triangulation the separation rounds use) names a dual
// face made a bow-tie by swapping two of its consecutive nodes, and only faces that hold one of
// them.
TEST(SpaceFrameFabrication, NamesABowTieDualFace) {
  PolyMesh mesh;
  const SpaceFrameResult r = hemisphere_frame(mesh);
  const FabricationLimits lim;
  EXPECT_TRUE(condition(verify_space_frame(mesh, r.dual, r.struts, lim), "simple_dual_faces").pass());
  std::size_t f0 = 0;
  while (f0 < r.dual.faces.size() && r.dual.faces[f0].size() < 4) ++f0;
  ASSERT_LT(f0, r.dual.faces.size());
  const int a = r.dual.faces[f0][1], b = r.dual.faces[f0][2];
  PolygonSoup bad = r.dual;
  std::swap(bad.points[a], bad.points[b]);
  const FabricationReport f = verify_space_frame(mesh, bad, r.struts, lim);
  const auto& named = condition(f, "simple_dual_faces");
  EXPECT_NE(std::find(named.elements.begin(), named.elements.end(), static_cast<long>(f0)),
            named.elements.end())
      << "face " << f0;
  for (long g : named.elements) {
    const auto& c = r.dual.faces[g];
    const bool holds =
        std::find(c.begin(), c.end(), a) != c.end() || std::find(c.begin(), c.end(), b) != c.end();
    EXPECT_TRUE(holds) << "face " << g;
  }
}
