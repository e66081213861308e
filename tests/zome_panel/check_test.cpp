// The independent check, and agreement of the growing's exact intersection test with it.
#include <gtest/gtest.h>

#include <random>

#include "../../src/zome_panel/src/exact_intersect.h"
#include "facet/zome/collisions.h"
#include "facet/zome/system.h"
#include "facet/zome_panel/check.h"

namespace facet::zome_panel {
namespace {

using zome::ZVec;

zome::ZomeModel two_panels(const zome::PanelLoop& a, const ZVec& oa, const zome::PanelLoop& b,
                           const ZVec& ob) {
  const zome::ZomeSystem& sys = zome::zome_system();
  zome::ZomeModel m;
  std::unordered_map<ZVec, int, zome::ZVecHash> id;
  auto node = [&](const ZVec& z) {
    auto it = id.find(z);
    if (it != id.end()) return it->second;
    const int k = m.add_node(z);
    id.emplace(z, k);
    return k;
  };
  for (const auto& [L, o] : {std::pair{a, oa}, std::pair{b, ob}}) {
    const auto c = sys.panel_corners(L, o);
    std::vector<int> f;
    for (int i = 0; i < L.sides; ++i) f.push_back(node(c[i]));
    m.faces.push_back(f);
  }
  return m;
}

TEST(CheckPaneling, SingleTriangleIsADisk) {
  const auto& sys = zome::zome_system();
  const zome::PanelLoop& t = sys.panels(0, 1).front();
  zome::ZomeModel m = two_panels(t, ZVec(), t, ZVec());
  m.faces.pop_back();
  const PanelingCheck c = check_paneling(m);
  EXPECT_TRUE(c.valid) << c.to_json().dump(1);
  EXPECT_TRUE(c.disk);
}

TEST(CheckPaneling, OverlappingCopiesIntersect) {
  const auto& sys = zome::zome_system();
  const zome::PanelLoop& t = sys.panels(0, 1).front();
  // The same panel shifted by a short strut along its first edge: coplanar overlap.
  const ZVec shift = sys.vector(zome::ZomeSystem::vector_id(0, 0)).vector;
  const PanelingCheck c = check_paneling(two_panels(t, ZVec(), t, shift));
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.intersecting_pairs, 1);
}

TEST(CheckPaneling, GrowingTestAgreesWithIndependentCheck) {
  // Random pairs of panels of P, the second placed at a node a few struts from the first:
  // the growing's node-based / separating-axis test and the CGAL check must agree exactly.
  const auto& sys = zome::zome_system();
  std::mt19937 rng(7);
  int intersecting = 0, disjoint = 0, sharing = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int va = int(rng() % zome::kZomeVectorCount), vb = int(rng() % zome::kZomeVectorCount);
    const auto pa = sys.panels(va / 3, va % 3), pb = sys.panels(vb / 3, vb % 3);
    const zome::PanelLoop& a = pa[rng() % pa.size()];
    const zome::PanelLoop& b = pb[rng() % pb.size()];
    ZVec ob;
    const int steps = int(rng() % 3);
    for (int s = 0; s < steps; ++s) ob += sys.vector(int(rng() % zome::kZomeVectorCount)).vector;
    if (steps == 0) {  // start b at a corner of a
      const auto c = sys.panel_corners(a);
      ob = c[rng() % a.sides];
    }
    const zome::ZomeModel m = two_panels(a, ZVec(), b, ob);
    if (m.faces[0] == m.faces[1]) continue;
    std::array<int, 4> ia{}, ib{};
    std::array<ZVec, 4> za{}, zb{};
    for (int i = 0; i < a.sides; ++i) ia[i] = m.faces[0][i], za[i] = m.nodes[ia[i]];
    for (int i = 0; i < b.sides; ++i) ib[i] = m.faces[1][i], zb[i] = m.nodes[ib[i]];
    const bool growing = detail::panels_intersect(detail::make_geom(a.sides, ia, za),
                                                  detail::make_geom(b.sides, ib, zb));
    const PanelingCheck c = check_paneling(m);
    ASSERT_EQ(growing, c.intersecting_pairs == 1) << "trial " << trial;
    (growing ? intersecting : disjoint) += 1;
    for (int v : m.faces[0])
      sharing += std::count(m.faces[1].begin(), m.faces[1].end(), v) > 0;
  }
  EXPECT_GT(intersecting, 20);
  EXPECT_GT(disjoint, 20);
  EXPECT_GT(sharing, 20);
}

TEST(CheckPaneling, GrowingBallClearanceNeverMissesAnExactStrutBallCollision) {
  // The growing keeps every Zome ball clear of the struts it does not end on (the strut-ball
  // condition of `facet zome check`) with a conservative floating-point test; the exact
  // collision test of src/zome must never find a collision that test let through.
  const auto& sys = zome::zome_system();
  const double ball = zome::CollisionOptions{}.ball_radius_b0();
  std::mt19937 rng(11);
  int clash = 0, clear = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const int va = int(rng() % zome::kZomeVectorCount), vb = int(rng() % zome::kZomeVectorCount);
    const auto pa = sys.panels(va / 3, va % 3), pb = sys.panels(vb / 3, vb % 3);
    const zome::PanelLoop& a = pa[rng() % pa.size()];
    const zome::PanelLoop& b = pb[rng() % pb.size()];
    ZVec ob;
    for (int s = 0, n = 1 + int(rng() % 2); s < n; ++s) ob += sys.vector(int(rng() % zome::kZomeVectorCount)).vector;
    zome::ZomeModel m = two_panels(a, ZVec(), b, ob);
    if (m.faces[0] == m.faces[1]) continue;
    for (const auto& f : m.faces)
      for (std::size_t i = 0; i < f.size(); ++i) {
        const int u = f[i], w = f[(i + 1) % f.size()];
        bool known = false;
        for (const auto& st : m.struts) known = known || (st.a == w && st.b == u) || (st.a == u && st.b == w);
        if (!known) m.add_strut(u, w);
      }
    std::array<int, 4> ia{}, ib{};
    std::array<ZVec, 4> za{}, zb{};
    for (int i = 0; i < a.sides; ++i) ia[i] = m.faces[0][i], za[i] = m.nodes[ia[i]];
    for (int i = 0; i < b.sides; ++i) ib[i] = m.faces[1][i], zb[i] = m.nodes[ib[i]];
    const auto ga = detail::make_geom(a.sides, ia, za), gb = detail::make_geom(b.sides, ib, zb);
    const bool growing = detail::ball_clash(ga, &gb, ball) || detail::ball_clash(ga, nullptr, ball) ||
                         detail::ball_clash(gb, nullptr, ball);
    const zome::CollisionResult exact = zome::find_collisions(m);
    if (exact.count(zome::CollisionKind::StrutBall) > 0) {
      ASSERT_TRUE(growing) << "trial " << trial << ": " << exact.collisions.front().message;
    }
    (growing ? clash : clear) += 1;
  }
  EXPECT_GT(clash, 20);
  EXPECT_GT(clear, 20);
}

}  // namespace
}  // namespace facet::zome_panel
