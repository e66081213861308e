// panel_stats' covered area on hand-made Zome meshes over a flat patch, where the covered part
// is known exactly: the panels' footprint.
#include <gtest/gtest.h>

#include "facet/core/generators.h"
#include "facet/zome/model.h"
#include "facet/zome_panel/panel.h"

namespace facet::zome_panel {
namespace {

using zome::ZVec;

ZVec P(std::int64_t x, std::int64_t y) {
  return ZVec(zome::ZNumber::integer(x), zome::ZNumber::integer(y), zome::ZNumber::integer(0));
}

/// Unit squares of b0 struts at the given lower-left corners, counter-clockwise about +z,
/// scaled by `scale` and lifted 0.05 above z = 0.
zome::ZomeModel squares(const std::vector<std::pair<int, int>>& cells, double scale) {
  zome::ZomeModel m;
  auto node = [&](int x, int y) {
    for (std::size_t i = 0; i < m.nodes.size(); ++i)
      if (m.nodes[i] == P(x, y)) return int(i);
    return m.add_node(P(x, y));
  };
  for (const auto& [x, y] : cells)
    m.faces.push_back({node(x, y), node(x + 1, y), node(x + 1, y + 1), node(x, y + 1)});
  m.transform.scale = scale;
  m.transform.translation = {0, 0, 0.05};
  return m;
}

// S = the square [-1, 1]^2 in z = 0, 16 x 16 cells of side 0.125 (cell edges at multiples of
// 0.125, so a footprint with corners on multiples of 0.25 covers whole cells).
const PolyMesh& flat() {
  static const PolyMesh s = generate::hypar(16, 0.0);
  return s;
}

TEST(PanelStats, CoveredAreaIsTheFootprint) {
  // One square of side 0.5 over [0, 0.5]^2: 0.25 of the area 4.
  const PanelStats st = panel_stats(squares({{0, 0}}, 0.5), flat());
  EXPECT_NEAR(st.covered_area_fraction, 0.25 / 4, 1e-12);
}

TEST(PanelStats, HoleIsNotCovered) {
  // A 3 x 3 block of squares of side 0.25 without its centre: footprint 9/16 - 1/16 = 0.5; S
  // under the hole projects onto the hole's rim (the boundary of Z) and is not covered, S
  // under the interior struts is.
  std::vector<std::pair<int, int>> ring;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      if (x != 1 || y != 1) ring.push_back({x, y});
  const PanelStats st = panel_stats(squares(ring, 0.25), flat());
  EXPECT_NEAR(st.covered_area_fraction, 0.5 / 4, 1e-12);
  std::vector<std::pair<int, int>> full = ring;
  full.push_back({1, 1});
  EXPECT_NEAR(panel_stats(squares(full, 0.25), flat()).covered_area_fraction, 0.5625 / 4, 1e-12);
}

TEST(PanelStats, FarSheetUnderAPanelIsNotCovered) {
  // S = the flat square and a copy 1 below it (area 8). The square of side 0.5 at z = 0.05 is
  // the closest part of Z for both sheets' faces under it, but the lower sheet lies 1.05 away,
  // beyond 0.5 b2 = 0.5 phi^2 x 0.5 = 0.65: only the upper footprint (0.25) is covered.
  PolygonSoup soup;
  const PolyMesh& top = flat();
  for (int layer = 0; layer < 2; ++layer) {
    const int base = int(soup.points.size());
    for (auto v : top.vertices()) soup.points.push_back(to_eigen(top.point(v)) - Vec3(0, 0, layer));
    for (auto f : top.faces()) {
      std::vector<int> ids;
      for (auto v : top.fv_range(f)) ids.push_back(base + v.idx());
      soup.faces.push_back(ids);
    }
  }
  const PolyMesh two = build_polymesh(soup, "two sheets");
  EXPECT_NEAR(panel_stats(squares({{0, 0}}, 0.5), two).covered_area_fraction, 0.25 / 8, 1e-12);
}

}  // namespace
}  // namespace facet::zome_panel
