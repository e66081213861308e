// Harmonic growing field (Section 10.2): one minimum at the start, no interior critical point.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/core/generators.h"
#include "facet/zome_panel/growing_field.h"
#include "facet/zome_panel/panel.h"

namespace facet::zome_panel {
namespace {

/// Sign changes of G(w) - G(v) around the one-ring of v (2 at a regular point, 0 at an
/// extremum, >= 4 at a saddle); neighbours with exactly the same value (the hemisphere is
/// symmetric) are skipped.
int sign_changes(const PolyMesh& m, const GrowingField& f, PolyMesh::VertexHandle v) {
  std::vector<int> s;
  for (auto w : m.vv_range(v)) {
    const double d = f.value[w.idx()] - f.value[v.idx()];
    if (std::abs(d) > 1e-12) s.push_back(d > 0 ? 1 : -1);
  }
  int changes = 0;
  for (std::size_t i = 0; i < s.size(); ++i) changes += s[i] != s[(i + 1) % s.size()];
  return changes;
}

TEST(GrowingField, HemisphereHasOneMinimumAndNoCriticalPoint) {
  const PolyMesh m = generate::hemisphere(10);
  const int c = harmonic_center(m);
  // The harmonic centre of the symmetric hemisphere is its pole.
  EXPECT_GT(m.point(m.vertex_handle(c))[2], 0.999);
  const GrowingField f = harmonic_field(m, c);
  EXPECT_EQ(f.value[c], 0.0);
  int minima = 0, interior = 0;
  for (auto v : m.vertices()) {
    if (m.is_boundary(v)) {
      EXPECT_EQ(f.value[v.idx()], 1.0);
      continue;
    }
    EXPECT_GE(f.value[v.idx()], 0.0);
    EXPECT_LT(f.value[v.idx()], 1.0);
    if (v.idx() == c) continue;
    ++interior;
    const int k = sign_changes(m, f, v);
    EXPECT_EQ(k, 2) << "critical point at vertex " << v.idx();
    bool lowest = true;
    for (auto w : m.vv_range(v)) lowest = lowest && f.value[w.idx()] > f.value[v.idx()];
    minima += lowest;
  }
  EXPECT_GT(interior, 100);
  EXPECT_EQ(minima, 0);  // the start is the only minimum
}

TEST(GrowingField, OffCentreStartStillRegular) {
  const PolyMesh m = generate::hemisphere(8);
  int start = -1;
  for (auto v : m.vertices())
    if (!m.is_boundary(v) && m.point(v)[0] > 0.5 && start < 0) start = v.idx();
  const GrowingField f = harmonic_field(m, start);
  for (auto v : m.vertices()) {
    if (!m.is_boundary(v) && v.idx() != start) {
      EXPECT_EQ(sign_changes(m, f, v), 2);
    }
  }
}

TEST(RequireDisk, RefusesClosedAndAnnulus) {
  EXPECT_THROW(require_disk(generate::icosphere(1), "sphere"), TopologyError);
  EXPECT_THROW(require_disk(generate::cylinder(8, 2), "cylinder"), TopologyError);
  EXPECT_NO_THROW(require_disk(generate::hemisphere(3), "hemisphere"));
  try {
    require_disk(generate::icosphere(1), "sphere.off");
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("cut it open"), std::string::npos);
  }
}

}  // namespace
}  // namespace facet::zome_panel
