// The whole pipeline on a generated hemisphere, verified by the independent check.
#include <gtest/gtest.h>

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
