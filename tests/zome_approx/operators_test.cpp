// Section 9.5 operators on random valid models: results are valid closed Zome meshes of the same
// genus, simulate() equals E(after commit) - E(before), and the inverse operator undoes them.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "facet/core/generators.h"
#include "facet/zome/collisions.h"
#include "facet/zome/model.h"
#include "facet/zome_approx/approx.h"
#include "facet/zome_approx/operators.h"

using namespace facet;
using namespace facet::zome_approx;

namespace {

struct Fixture {
  PolyMesh surface;
  Voxelization vox;
  std::unique_ptr<SurfaceField> field;
  std::unique_ptr<Energy> energy;
  ZomeMesh mesh;
  explicit Fixture(double b1 = 0.25) {
    surface = generate::torus(48, 24, 1.0, 0.45);
    VoxelOptions o;
    o.b1 = b1;
    vox = voxelize(surface, o);
    // S in the Zome frame.
    PolyMesh s = surface;
    const auto& T = vox.model.transform;
    for (auto v : s.vertices()) {
      auto p = s.point(v);
      for (int i = 0; i < 3; ++i) p[i] = (p[i] - T.translation[i]) / T.scale;
      s.set_point(v, p);
    }
    field = std::make_unique<SurfaceField>(s);
    EnergyWeights w;
    w.n_target = double(vox.model.nodes.size());
    energy = std::make_unique<Energy>(*field, w);
    mesh = ZomeMesh::from_model(vox.model);
  }
};

/// Applies `count` random valid operations (any energy) so that the model is no longer a voxel
/// surface.
void randomize(ZomeMesh& mesh, Rng& rng, int count) {
  std::vector<Operator> ops;
  for (int k = 0; k < kOperatorCount; ++k) ops.emplace_back(OpKind(k));
  EnergySums dummy;
  for (int done = 0, tries = 0; done < count && tries < 200 * count; ++tries) {
    Operator& op = ops[rng() % kOperatorCount];
    if (!op.rand_entity(mesh, rng) || !op.valid(mesh, rng)) continue;
    op.commit(mesh, dummy);
    ++done;
  }
}

/// As randomize(), but only moves that pass the annealer's intersection test at commit
/// (change_intersects, AnnealOptions::reject_intersections).
int randomize_without_intersections(ZomeMesh& mesh, Rng& rng, int count) {
  std::vector<Operator> ops;
  for (int k = 0; k < kOperatorCount; ++k) ops.emplace_back(OpKind(k));
  EnergySums dummy;
  int done = 0;
  for (int tries = 0; done < count && tries < 200 * count; ++tries) {
    Operator& op = ops[rng() % kOperatorCount];
    if (!op.rand_entity(mesh, rng) || !op.valid(mesh, rng) || change_intersects(mesh, op.change())) continue;
    op.commit(mesh, dummy);
    ++done;
  }
  return done;
}

std::vector<std::vector<int>> face_set(const ZomeMesh& m) {
  std::vector<std::vector<int>> out;
  for (const ZFace& f : m.faces) {
    if (!f.alive) continue;
    std::vector<int> v(f.v.begin(), f.v.begin() + f.n);
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
    out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void expect_valid(const ZomeMesh& mesh, int genus, const std::string& what) {
  zome::ZomeModel m = mesh.to_model({});
  // The validity rules of Sections 9.3 and 9.5 (topology, slots, faces). Physical collisions are
  // not among them: random moves can make struts cross, which the annealer rejects separately and
  // the command's final check reports.
  zome::CheckOptions o;
  o.collisions = false;
  const zome::CheckResult c = zome::check_model(m, o);
  ASSERT_TRUE(c.valid) << what << ": " << (c.issues.empty() ? "" : c.issues[0].message);
  ASSERT_TRUE(c.closed) << what;
  ASSERT_EQ(model_genus(m), genus) << what;
}

}  // namespace

TEST(ZomeApproxOperators, EveryOperatorKeepsValidityAndItsDeltaIsExact) {
  Fixture fx;
  const int genus = model_genus(fx.vox.model);
  ASSERT_EQ(genus, 1);
  Rng rng(7);
  randomize(fx.mesh, rng, 400);
  expect_valid(fx.mesh, genus, "randomized");
  std::vector<Operator> ops;
  for (int k = 0; k < kOperatorCount; ++k) ops.emplace_back(OpKind(k));
  std::array<int, kOperatorCount> committed{};
  for (int round = 0; round < 60000 && *std::min_element(committed.begin(), committed.end()) < 8;
       ++round) {
    const int k = round % kOperatorCount;
    if (committed[k] >= 8) continue;
    Operator& op = ops[k];
    if (!op.rand_entity(fx.mesh, rng) || !op.valid(fx.mesh, rng)) continue;
    EnergySums sums = fx.energy->full(fx.mesh);
    const double before = fx.energy->value(sums);
    const double de = op.simulate(fx.mesh, *fx.energy, sums);
    op.commit(fx.mesh, sums);
    const double after = fx.energy->value(fx.energy->full(fx.mesh));
    EXPECT_NEAR(de, after - before, 1e-9 * std::max(1.0, std::abs(before))) << operator_name(OpKind(k));
    EXPECT_NEAR(fx.energy->value(sums), after, 1e-9 * std::max(1.0, std::abs(after)));
    expect_valid(fx.mesh, genus, operator_name(OpKind(k)));
    ++committed[k];
  }
  for (int k = 0; k < kOperatorCount; ++k)
    EXPECT_GE(committed[k], 1) << operator_name(OpKind(k)) << " never valid";
}

TEST(ZomeApproxOperators, InverseOperatorsUndo) {
  Fixture fx;
  Rng rng(11);
  randomize(fx.mesh, rng, 300);
  EnergySums dummy;
  int undone[3] = {0, 0, 0};
  for (int round = 0; round < 20000 && (undone[0] < 3 || undone[1] < 3 || undone[2] < 3); ++round) {
    const auto before = face_set(fx.mesh);
    const int which = round % 3;
    Operator op(which == 0 ? OpKind::AddDiag : which == 1 ? OpKind::FlipDiag : OpKind::InsNode);
    if (!op.rand_entity(fx.mesh, rng) || !op.valid(fx.mesh, rng)) continue;
    op.commit(fx.mesh, dummy);
    if (which == 0) {  // ADDDIAG -> REMDIAG on the new diagonal
      const auto& F = op.change().new_faces[0];
      Operator inv(OpKind::RemDiag);
      ASSERT_TRUE(inv.set_entity(fx.mesh, F.v[0], F.v[2]));
      ASSERT_TRUE(inv.valid(fx.mesh, rng));
      inv.commit(fx.mesh, dummy);
    } else if (which == 1) {  // FLIPDIAG twice
      const auto& F = op.change().new_faces[0];  // (a, y, x): the new diagonal is y -> x
      Operator inv(OpKind::FlipDiag);
      ASSERT_TRUE(inv.set_entity(fx.mesh, F.v[1], F.v[2]));
      if (!inv.valid(fx.mesh, rng)) continue;  // the old diagonal's slots may be taken meanwhile
      inv.commit(fx.mesh, dummy);
    } else {  // INSNODE -> REMNODE of the new node (its link is the old quad)
      const int c = fx.mesh.node_at(op.change().new_nodes[0]);
      Operator inv(OpKind::RemNode);
      ASSERT_TRUE(inv.set_entity(fx.mesh, c));
      ASSERT_TRUE(inv.valid(fx.mesh, rng));
      inv.commit(fx.mesh, dummy);
    }
    EXPECT_EQ(face_set(fx.mesh), before) << "operator " << which;
    ++undone[which];
  }
  EXPECT_GE(undone[0], 1);
  EXPECT_GE(undone[1], 1);
  EXPECT_GE(undone[2], 1);
}

TEST(ZomeApproxOperators, RegionOfANodeIsItsOneRing) {
  Fixture fx;
  const int n = 0;
  std::vector<int> link, interior;
  ASSERT_TRUE(region_link(fx.mesh, fx.mesh.nodes[n].faces, &link, &interior));
  EXPECT_EQ(interior, std::vector<int>{n});
  EXPECT_EQ(link.size(), 2 * fx.mesh.nodes[n].faces.size());  // quads around a voxel corner
}

// Moves that pass the commit-time intersection test keep the model physically buildable: the
// exact collision test of src/zome (struts crossing or touching, a strut through a ball) finds
// nothing after many random moves from the (collision-free) voxel start.
TEST(ZomeApproxOperators, MovesWithoutIntersectionsKeepTheModelFreeOfCollisions) {
  for (std::uint64_t seed : {3u, 17u}) {
    Fixture fx;
    ASSERT_EQ(zome::find_collisions(fx.vox.model).collisions.size(), 0u);
    Rng rng(seed);
    for (int round = 0; round < 3; ++round) {
      EXPECT_GT(randomize_without_intersections(fx.mesh, rng, 400), 300);
      const zome::ZomeModel m = fx.mesh.to_model({});
      const zome::CollisionResult c = zome::find_collisions(m);
      ASSERT_EQ(c.collisions.size(), 0u)
          << "seed " << seed << " round " << round << ": " << c.collisions[0].message;
      expect_valid(fx.mesh, 1, "after moves without intersections");
    }
  }
}
