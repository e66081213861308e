// prepare_patch (Section 10.5, "cut it open") on generated shapes whose topology is known: the
// result passes require_disk, with the counts the preparation reports.
#include <gtest/gtest.h>

#include "facet/core/errors.h"
#include "facet/core/generators.h"
#include "facet/core/stats.h"
#include "facet/zome_panel/panel.h"
#include "facet/zome_panel/prepare.h"

namespace facet::zome_panel {
namespace {

void expect_disk(const PolyMesh& m) {
  const MeshStats s = compute_mesh_stats(m);
  EXPECT_EQ(s.components, 1u);
  EXPECT_EQ(s.boundary_loops, 1u);
  EXPECT_EQ(s.euler_characteristic, 1);
  EXPECT_TRUE(s.manifold);
  EXPECT_NO_THROW(require_disk(m, "prepared"));
}

TEST(PreparePatch, NothingAskedLeavesTheMesh) {
  const PolyMesh c = generate::cylinder(12, 4);
  const PreparedPatch p = prepare_patch(c, {});
  EXPECT_EQ(p.mesh.n_faces(), c.n_faces());
  EXPECT_THROW(require_disk(p.mesh, "cylinder"), TopologyError);  // an annulus
}

TEST(PreparePatch, SeamCutsAnAnnulusOpen) {
  const PolyMesh c = generate::cylinder(12, 4);  // open tube: 2 boundary loops, chi 0
  PatchPreparation o;
  o.cut_seams = true;
  const PreparedPatch p = prepare_patch(c, o);
  EXPECT_EQ(p.boundary_loops, 2);
  EXPECT_EQ(p.seams, 1);
  EXPECT_GE(p.seam_edges, 4);  // the tube is 4 rings high
  EXPECT_EQ(p.mesh.n_faces(), c.n_faces());
  EXPECT_EQ(p.mesh.n_vertices(), c.n_vertices() + std::size_t(p.seam_edges) + 1);
  EXPECT_NEAR(p.seam_length, 2.0, 1e-9);  // straight up the side, h = 2
  expect_disk(p.mesh);
}

TEST(PreparePatch, FillHolesClosesAllButTheLongestLoop) {
  PatchPreparation o;
  o.fill_holes = true;
  const PreparedPatch p = prepare_patch(generate::cylinder(12, 4), o);
  EXPECT_EQ(p.filled_holes, 1);
  expect_disk(p.mesh);
}

TEST(PreparePatch, CutPlaneOpensAClosedMesh) {
  const PolyMesh s = generate::icosphere(2);
  EXPECT_THROW(require_disk(s, "sphere"), TopologyError);
  PatchPreparation o;
  o.has_cut_plane = true;
  o.cut_plane = {0, 0, -0.3, 0, 0, 1};  // keep z > -0.3
  const PreparedPatch p = prepare_patch(s, o);
  EXPECT_GT(p.cut_faces, 0);
  EXPECT_LT(p.cut_faces, int(s.n_faces()) / 2);
  expect_disk(p.mesh);
  for (auto v : p.mesh.vertices()) EXPECT_GT(p.mesh.point(v)[2], -0.3 - 0.7);
}

TEST(PreparePatch, LargestComponentAfterSplittingABowtie) {
  // Two fans meeting in vertex 0 (a boundary touching itself) and a separate small triangle.
  PolygonSoup soup;
  soup.points = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {-1, 0, 0}, {-1, -1, 0},
                 {5, 5, 0}, {5.1, 5, 0}, {5, 5.1, 0}};
  soup.faces = {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {6, 7, 8}};
  const PolyMesh m = build_polymesh(soup, "bowtie");
  EXPECT_FALSE(compute_mesh_stats(m).manifold);
  PatchPreparation o;
  o.largest_component = true;
  const PreparedPatch p = prepare_patch(m, o);
  EXPECT_EQ(p.split_vertices, 1);
  EXPECT_EQ(p.components, 3);
  EXPECT_EQ(p.dropped_faces, 2);
  EXPECT_EQ(p.mesh.n_faces(), 2u);
  EXPECT_NEAR(p.kept_area_fraction, 4.0 / (4.0 + 0.5 + 0.005), 1e-12);
  expect_disk(p.mesh);
}

}  // namespace
}  // namespace facet::zome_panel
