// Algorithm 10.1 on hand-made segments on a flat patch lying in a Zome plane of type 1, where
// every in-plane filling has cost exactly 0 and so the known optimum is 0.
#include <gtest/gtest.h>

#include <memory>

#include "facet/core/generators.h"
#include "facet/core/surface.h"
#include "../../src/zome_panel/src/grower_internal.h"  // panel_cost
#include "facet/zome_panel/grower.h"

namespace facet::zome_panel {
namespace {

using zome::ZVec;

struct Flat {
  PolyMesh mesh = generate::hypar(16, 0.0);  // z = 0 over [-1, 1]^2
  SurfaceProjector proj{mesh};
  GrowingField field;
  zome::Similarity frame;
  PanelOptions options;
  Flat() {
    int centre = 0;
    double best = 1e300;
    for (auto v : mesh.vertices()) {
      const double d = to_eigen(mesh.point(v)).norm();
      if (d < best) best = d, centre = v.idx();
    }
    field = harmonic_field(mesh, centre);
    frame.scale = 0.1;
  }
};

/// Square of side b1 in z = 0, counter-clockwise about +z, with its first corner at `o`.
PlacedPanel square(Grower& g, const ZVec& o) {
  const ZVec x = ZVec(zome::ZNumber(2, 0), zome::ZNumber(), zome::ZNumber());  // (phi, 0, 0)
  const ZVec y = ZVec(zome::ZNumber(), zome::ZNumber(2, 0), zome::ZNumber());
  PlacedPanel p;
  p.sides = 4;
  p.nodes = {g.node(o), g.node(o + x), g.node(o + x + y), g.node(o + y)};
  return p;
}

TEST(OptFill, ConvexCornerOfAFlatSquareHasCostZero) {
  Flat f;
  Grower g(f.mesh, f.proj, f.field, f.frame, f.options);
  g.start(square(g, ZVec()));
  ASSERT_EQ(g.front().size(), 4u);
  // Case 1: the segment {s0, s1} around corner 1.
  const int corner = g.front()[1];
  EXPECT_NEAR(g.front_angle(1), 270.0, 1e-9);
  const Filling fill = g.opt_fill(0, 1);
  ASSERT_TRUE(fill.found);
  EXPECT_LT(fill.cost, 1e-20);
  EXPECT_GE(fill.penalty, 1.0);  // multiplies a zero cost: any in-plane filling is optimal
  EXPECT_EQ(std::count(fill.front.begin(), fill.front.end(), corner), 0);  // covered
  for (const auto& p : fill.panels)
    for (int k = 0; k < p.sides; ++k) EXPECT_TRUE(g.position(p.nodes[k])[2].is_zero());
  g.commit(fill);
  EXPECT_EQ(g.face_count(), 1 + int(fill.panels.size()));
}

TEST(OptFill, ConcaveNotchIsClosedWithCostZero) {
  Flat f;
  Grower g(f.mesh, f.proj, f.field, f.frame, f.options);
  // Three squares in an L: the inner corner is a concave front node (90 degrees).
  const ZVec x = ZVec(zome::ZNumber(2, 0), zome::ZNumber(), zome::ZNumber());
  const ZVec y = ZVec(zome::ZNumber(), zome::ZNumber(2, 0), zome::ZNumber());
  g.start(square(g, ZVec()));
  // The two other squares as hand-made fillings.
  Filling a;
  a.found = true;
  a.panels = {square(g, x)};
  // Front after adding the square at +x: 0, x, 2x, 2x+y, x+y, y.
  a.front = {g.node(ZVec()), g.node(x), g.node(x * 2), g.node(x * 2 + y), g.node(x + y), g.node(y)};
  g.commit(a);
  Filling b;
  b.found = true;
  b.panels = {square(g, y)};
  b.front = {g.node(ZVec()), g.node(x), g.node(x * 2), g.node(x * 2 + y), g.node(x + y),
             g.node(x + y * 2), g.node(y * 2), g.node(y)};
  g.commit(b);
  const int notch = g.node(x + y);
  const auto& fr = g.front();
  const std::size_t i = std::size_t(std::find(fr.begin(), fr.end(), notch) - fr.begin());
  ASSERT_LT(i, fr.size());
  EXPECT_NEAR(g.front_angle(i), 90.0, 1e-9);
  const Filling fill = g.opt_fill((i + fr.size() - 1) % fr.size(), 1);
  ASSERT_TRUE(fill.found);
  EXPECT_LT(fill.cost, 1e-20);
  EXPECT_EQ(std::count(fill.front.begin(), fill.front.end(), notch), 0);
  EXPECT_GE(fill.penalty, 1.0);  // multiplies a zero cost: any in-plane filling is optimal
  for (const auto& p : fill.panels)
    for (int k = 0; k < p.sides; ++k) EXPECT_TRUE(g.position(p.nodes[k])[2].is_zero());
}

/// The loop rotated to start at its smallest node id.
std::vector<int> canonical(const PlacedPanel& p) {
  std::vector<int> loop(p.nodes.begin(), p.nodes.begin() + p.sides);
  std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());
  return loop;
}

TEST(OptFill, ForbiddenPanelsAreNotPlacedAgain) {
  // Deadlock repair (Section 10.2) forbids the panels of a dead end; OptFill must then find a
  // different filling of the same segment.
  Flat f;
  Grower g(f.mesh, f.proj, f.field, f.frame, f.options);
  g.start(square(g, ZVec()));
  const Filling first = g.opt_fill(0, 1);
  ASSERT_TRUE(first.found);
  std::vector<std::vector<int>> banned;
  for (const auto& p : first.panels) {
    g.forbid(p);
    banned.push_back(canonical(p));
  }
  EXPECT_EQ(g.forbidden_count(), int(first.panels.size()));
  const Filling second = g.opt_fill(0, 1);
  ASSERT_TRUE(second.found);
  EXPECT_LT(second.cost, 1e-20);  // the plane has other zero-cost fillings
  for (const auto& p : second.panels)
    EXPECT_EQ(std::count(banned.begin(), banned.end(), canonical(p)), 0);
}

TEST(DeadlockRepair, KeepsTheLargerSideOfACutAndRestoresAnEarlierZ) {
  // A strip of five squares A..E in growing order; deleting the two at the node between B and
  // C leaves {A} and {D, E}: the repair keeps the larger piece (Z stays a disk), and restore()
  // gives back the earlier Z with its front.
  Flat f;
  Grower g(f.mesh, f.proj, f.field, f.frame, f.options);
  const ZVec x = ZVec(zome::ZNumber(2, 0), zome::ZNumber(), zome::ZNumber());
  std::vector<PlacedPanel> strip;
  for (int i = 0; i < 5; ++i) strip.push_back(square(g, x * (i - 2)));
  g.restore(strip);
  ASSERT_EQ(g.face_count(), 5);
  EXPECT_EQ(g.front().size(), 12u);
  const int between = strip[1].nodes[1];  // corner shared by B and C
  ASSERT_EQ(between, strip[2].nodes[0]);
  EXPECT_EQ(g.remove_around({between}, 0.1), 3);
  const auto kept = g.faces();
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].nodes, strip[3].nodes);
  EXPECT_EQ(kept[1].nodes, strip[4].nodes);
  EXPECT_EQ(g.front().size(), 6u);
  g.restore(strip);
  EXPECT_EQ(g.face_count(), 5);
  EXPECT_EQ(g.front().size(), 12u);
}

TEST(DeadlockRepair, TabuRingsGrowByOnePanelRingAroundTheSegment) {
  // A 5 x 5 grid of squares; the tabu set of a repair (Section 10.2, a repeated deadlock in a
  // place) around the centre square's corner node: ring 0 the 4 squares at the node, ring 1
  // the 4 x 4 block around them, ring 2 the whole grid.
  Flat f;
  Grower g(f.mesh, f.proj, f.field, f.frame, f.options);
  const ZVec x = ZVec(zome::ZNumber(2, 0), zome::ZNumber(), zome::ZNumber());
  const ZVec y = ZVec(zome::ZNumber(), zome::ZNumber(2, 0), zome::ZNumber());
  std::vector<PlacedPanel> grid;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j) grid.push_back(square(g, x * i + y * j));
  g.restore(grid);
  ASSERT_EQ(g.face_count(), 25);
  const int node = g.node(ZVec());  // corner of the squares at (-1..0) x (-1..0)
  EXPECT_EQ(g.panels_around({node}, 0).size(), 4u);
  EXPECT_EQ(g.panels_around({node}, 1).size(), 16u);
  EXPECT_EQ(g.panels_around({node}, 2).size(), 25u);
  // Ring 1 of a two-node segment along the x axis: the squares within one square of it.
  EXPECT_EQ(g.panels_around({node, g.node(x)}, 0).size(), 6u);
  EXPECT_EQ(g.panels_around({node, g.node(x)}, 1).size(), 20u);
  for (const PlacedPanel& p : g.panels_around({node}, 1)) g.forbid(p);
  EXPECT_EQ(g.forbidden_count(), 16);
  int forbidden = 0;
  for (const PlacedPanel& p : grid) forbidden += g.forbidden(p);
  EXPECT_EQ(forbidden, 16);
}

TEST(OptFill, NoFillingWithinTooSmallDepth) {
  Flat f;
  f.options.max_depth = 1;
  Grower g(f.mesh, f.proj, f.field, f.frame, f.options);
  g.start(square(g, ZVec()));
  // A 270-degree corner needs at least two panels of P in the plane (the largest angle of a
  // panel of P is below 180 degrees).
  const Filling fill = g.opt_fill(0, 1);
  EXPECT_FALSE(fill.found);
}

}  // namespace
}  // namespace facet::zome_panel

namespace facet::zome_panel {
namespace {

/// A Grower on the generated hemisphere with the Zome frame at `translation` (scale 0.15), and
/// the panels of Panels(d, l) placed in it.
struct HemisphereGrower {
  PolyMesh mesh = generate::hemisphere(10);
  SurfaceProjector proj{mesh};
  GrowingField field = harmonic_field(mesh, harmonic_center(mesh));
  zome::Similarity frame;
  PanelOptions options;
  std::unique_ptr<Grower> g;

  explicit HemisphereGrower(const std::array<double, 3>& translation) {
    frame.scale = 0.15;
    frame.translation = translation;
    g = std::make_unique<Grower>(mesh, proj, field, frame, options);
  }

  /// f(sides, corner node ids, world corners) for the panels of the Zome vectors first, first +
  /// step, ... whose normal has z >= min_z, each placed at every origin; returns their count.
  template <class F>
  int for_each_panel(int first, int step, double min_z, const std::vector<ZVec>& origins, F f) {
    const zome::ZomeSystem& sys = zome::zome_system();
    int placed = 0;
    for (int v = first; v < zome::kZomeVectorCount; v += step)
      for (const auto& L : sys.panels(v / 3, v % 3)) {
        const auto nz = zome::to_double(sys.vector(L.edges[0]).vector.cross(sys.vector(L.edges[1]).vector));
        if (Vec3(nz[0], nz[1], nz[2]).normalized()[2] < min_z) continue;
        for (const ZVec& o : origins) {
          const auto z = sys.panel_corners(L, o);
          std::array<int, 4> ids{-1, -1, -1, -1};
          std::array<Vec3, 4> w;
          for (int k = 0; k < L.sides; ++k) {
            ids[k] = g->node(z[k]);
            const auto p = frame.apply(z[k]);
            w[k] = Vec3(p[0], p[1], p[2]);
          }
          f(L.sides, ids, w);
          ++placed;
        }
      }
    return placed;
  }
};

TEST(PanelCost, CachedCostEqualsDirectEvaluation) {
  // Grower::cost caches per placed panel (keyed by its node loop); it must equal the direct
  // evaluation of Section 10.2's cost for every panel, however the loop is entered.
  HemisphereGrower h({0, 0, 1});
  const int compared = h.for_each_panel(0, 7, 0.5, {ZVec()}, [&](int sides, const auto& ids, const auto& w) {
    const double direct = panel_cost(h.proj, sides, w, h.frame.scale, h.options.alpha);
    EXPECT_NEAR(h.g->cost(sides, ids), direct, 1e-9 * (1 + direct));
  });
  EXPECT_GT(compared, 300);
}

TEST(PanelCost, EqualsThePlainLatticeEvaluation) {
  // Section 10.2's cost written out here: the order-3 barycentric lattice of a triangle, the
  // 4 x 4 bilinear lattice of a quad, each sample projected by the plain closest-point search
  // (no hints, no shared edge samples), (1 - alpha) E_close + alpha E_orient. The frame is
  // off the mesh's mirror planes: a sample on one can have two closest points (mirror images
  // with different normals), which the searches may pick differently.
  HemisphereGrower h({0.0123, 0.0371, 1});
  auto plain = [&](int sides, const std::array<Vec3, 4>& c) {
    std::vector<Vec3> samples;
    if (sides == 3) {
      for (int i = 0; i <= 3; ++i)
        for (int j = 0; i + j <= 3; ++j) samples.push_back((i * c[0] + j * c[1] + (3 - i - j) * c[2]) / 3.0);
    } else {
      for (int i = 0; i <= 3; ++i)
        for (int j = 0; j <= 3; ++j) {
          const double u = i / 3.0, v = j / 3.0;
          samples.push_back((1 - u) * (1 - v) * c[0] + u * (1 - v) * c[1] + u * v * c[2] + (1 - u) * v * c[3]);
        }
    }
    const Vec3 n = (sides == 3 ? (c[1] - c[0]).cross(c[2] - c[0]) : (c[2] - c[0]).cross(c[3] - c[1])).normalized();
    double close = 0, orient = 0;
    for (const Vec3& q : samples) {
      const auto hit = h.proj.project(q);
      close += (hit.point - q).squaredNorm();
      orient += (hit.normal - n).squaredNorm();
    }
    const double m = double(samples.size());
    return (1 - h.options.alpha) * close / (m * h.frame.scale * h.frame.scale) + h.options.alpha * orient / (4 * m);
  };
  // Two placements: at the origin and one short strut away (panels then share edges).
  const ZVec shifted = zome::zome_system().vector(zome::ZomeSystem::vector_id(4, 1)).vector;
  const int compared = h.for_each_panel(1, 5, 0.3, {ZVec(), shifted}, [&](int sides, const auto& ids, const auto& w) {
    const double expected = plain(sides, w);
    EXPECT_NEAR(h.g->cost(sides, ids), expected, 1e-12 * (1 + expected));
  });
  EXPECT_GT(compared, 300);
}

}  // namespace
}  // namespace facet::zome_panel
