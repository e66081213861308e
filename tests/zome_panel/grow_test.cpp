// The whole pipeline on a generated hemisphere, verified by the independent check.
#include <gtest/gtest.h>

#include <cmath>

#include "facet/core/errors.h"
#include "facet/core/generators.h"
#include "facet/zome/model.h"
#include "facet/zome_panel/check.h"
#include "facet/zome_panel/panel.h"

namespace facet::zome_panel {
namespace {

TEST(PanelSurface, CoarseHemisphereIsAValidDiskPaneling) {
  const PolyMesh m = generate::hemisphere(12);
  PanelOptions o;
  o.target_faces = 30;
  const PanelResult r = panel_surface(m, o);
  EXPECT_EQ(r.status, "complete");
  EXPECT_TRUE(r.complete);
  EXPECT_GT(r.stats.faces, 20);
  EXPECT_GT(r.stats.covered_area_fraction, 0.9);
  EXPECT_LT(r.stats.rms_distance, 0.05);
  const PanelingCheck c = check_paneling(r.model);
  EXPECT_TRUE(c.valid) << c.to_json().dump(1);
  zome::ZomeModel copy = r.model;
  const zome::CheckResult z = zome::check_model(copy);
  EXPECT_TRUE(z.valid) << (z.issues.empty() ? "" : z.issues[0].message);
  EXPECT_TRUE(z.manifold);
  for (int t : r.face_panel_type) EXPECT_GE(t, 0);
}

TEST(PanelSurface, CompleteRequiresTheCoverage) {
  // The front reaching the boundary of S everywhere is not enough: Z must cover min_coverage of
  // S's area (hand_open at 400 panels with 2 repairs per place closed over the fingers and
  // covered 47 %).
  const PolyMesh m = generate::hypar(12);  // a coarse Z leaves S's corners uncovered
  PanelOptions o;
  o.target_faces = 20;
  const PanelResult r = panel_surface(m, o);
  ASSERT_EQ(r.status, "complete");
  ASSERT_LT(r.stats.covered_area_fraction, 1.0);
  o.min_coverage = std::nextafter(r.stats.covered_area_fraction, 2.0);
  const PanelResult low = panel_surface(m, o);
  EXPECT_EQ(low.stats.faces, r.stats.faces);  // the same growing
  EXPECT_EQ(low.status, "low_coverage");
  EXPECT_FALSE(low.complete);
  o.min_coverage = 1.5;
  EXPECT_THROW(panel_surface(m, o), InputError);
}

TEST(GrowthStatus, StopBeforeFrontBeforeCoverage) {
  EXPECT_EQ(growth_status(true, true, 0, 1.0, 0.9), "time_limit");
  EXPECT_EQ(growth_status(true, false, 3, 1.0, 0.9), "stopped");
  EXPECT_EQ(growth_status(false, false, 3, 0.2, 0.9), "open_front");
  EXPECT_EQ(growth_status(false, false, 0, 0.469, 0.9), "low_coverage");
  EXPECT_EQ(growth_status(false, false, 0, 0.9, 0.9), "complete");
}

TEST(PanelSurface, TimeLimitGivesAValidPartialPaneling) {
  const PolyMesh m = generate::hemisphere(12);
  PanelOptions o;
  o.target_faces = 400;
  o.time_limit = 0.5;
  const PanelResult r = panel_surface(m, o);
  EXPECT_EQ(r.status, "time_limit");
  EXPECT_FALSE(r.complete);
  EXPECT_GE(r.stats.faces, 1);
  EXPECT_TRUE(check_paneling(r.model).valid);
}

TEST(PanelSurface, StopFlagStopsAtOnce) {
  const PolyMesh m = generate::hemisphere(8);
  PanelOptions o;
  o.target_faces = 100;
  std::atomic<bool> stop{true};
  o.stop = &stop;
  const PanelResult r = panel_surface(m, o);
  EXPECT_EQ(r.status, "stopped");
  EXPECT_EQ(r.stats.faces, 1);  // the initial panel
  EXPECT_LT(r.stats.covered_area_fraction, 0.1);  // one panel of about 1/100 of the area
  EXPECT_TRUE(check_paneling(r.model).valid);
}

TEST(PanelSurface, SymmetryModeIsExactlyMirrorSymmetric) {
  const PolyMesh m = generate::hemisphere(12);
  PanelOptions o;
  o.target_faces = 30;
  o.mode = Mode::Symmetry;
  o.plane_point = {0, 0, 0};
  o.plane_normal = {1, 0, 0};
  o.plane_type = 1;
  const PanelResult r = panel_surface(m, o);
  const PanelingCheck c = check_paneling(r.model);
  EXPECT_TRUE(c.valid) << c.to_json().dump(1);
  zome::GVec normal{};
  for (const auto& pl : zome::zome_system().planes())
    if (pl.type == 1) {
      normal = pl.normal;
      break;
    }
  EXPECT_TRUE(is_mirror_symmetric(r.model, normal));
  EXPECT_GT(r.stats.faces, 10);
}

TEST(PanelSurface, RejectsBadOptions) {
  const PolyMesh m = generate::hemisphere(4);
  PanelOptions o;
  EXPECT_THROW(panel_surface(m, o), InputError);  // no scale
  o.b1 = 0.2;
  o.alpha = 2;
  EXPECT_THROW(panel_surface(m, o), InputError);
}

}  // namespace
}  // namespace facet::zome_panel
