// Acceptance: `facet vsa` on architectural triangle meshes of ../shared/data/arch and a closed
// animal model of ../shared/data/closed: at least K panels (clusters split into disks), every
// panel simple and planar (the independent panel check on the written file), close to the input;
// with --convex every panel convex.
#include <gtest/gtest.h>

#include <fstream>

#include "facet/core/io.h"
#include "facet/core/metrics.h"
#include "facet/core/report.h"
#include "facet/planar/panel_check.h"
#include "test_support.h"

using namespace facet;

namespace {

void check_vsa(const std::string& folder, const std::string& name, int k, const std::string& extra = "",
               double hausdorff = 0.2) {
  const auto data = test::data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  const auto in = data / folder / name;
  if (!std::filesystem::exists(in)) GTEST_SKIP() << in << " is absent";
  test::TempDir dir;
  const auto out = dir / "panels.obj";
  const auto res = test::run_cli("vsa '" + in.string() + "' --proxies " + std::to_string(k) + " -o '" +
                                 out.string() + "' --quiet --report '" + (dir / "r.json").string() + "' " + extra);
  ASSERT_EQ(res.exit_code, 0) << name << ": " << res.output;
  const PolyMesh panels = read_mesh(out);
  const json report = json::parse(std::ifstream(dir / "r.json"));
  EXPECT_GE(static_cast<int>(panels.n_faces()), k) << name;
  EXPECT_EQ(report["partition"]["clusters"].get<int>(), k) << name;
  const bool convex = extra.find("--convex") != std::string::npos;
  const FabricationReport fab = planar::check_panels(panels, {1e-8, convex, false});
  EXPECT_TRUE(fab.buildable()) << name << ": " << fab.summary();
  EXPECT_LT(summarize(face_polygon_planarity(panels)).max, 1e-9) << name;
  EXPECT_LT(surface_distance(panels, read_mesh(in)).hausdorff, hausdorff) << name;
}

}  // namespace

TEST(AcceptanceVsa, RgsTaut) { check_vsa("arch", "rgs_Taut.ply", 20); }
TEST(AcceptanceVsa, GdlCreaseShell) { check_vsa("arch", "gdl_CreaseShell.ply", 30); }
TEST(AcceptanceVsa, GdlStation) { check_vsa("arch", "gdl_Station.ply", 60); }
TEST(AcceptanceVsa, GdlStationConvex) { check_vsa("arch", "gdl_Station.ply", 60, "--convex"); }
TEST(AcceptanceVsa, SpotClosed20) { check_vsa("closed", "spot.obj", 20, "", 0.25); }
TEST(AcceptanceVsa, BunnyClosed20) { check_vsa("closed", "bunny.obj", 20, "", 0.3); }
TEST(AcceptanceVsa, BunnyClosed60) { check_vsa("closed", "bunny.obj", 60, "", 0.1); }
// Defect-free only since the repair counts panels non-simple by a margin and runs 20 rounds.
TEST(AcceptanceVsa, SpotClosed60) { check_vsa("closed", "spot.obj", 60, "", 0.1); }
TEST(AcceptanceVsa, SpotClosed200) { check_vsa("closed", "spot.obj", 200, "", 0.1); }
TEST(AcceptanceVsa, BunnyClosed200) { check_vsa("closed", "bunny.obj", 200, "", 0.05); }
// Defect-free only since the merge takes edges up to a fifth of the panel's median edge.
TEST(AcceptanceVsa, ElkClosed200) { check_vsa("closed", "elk_10k.off", 200, "", 0.1); }
TEST(AcceptanceVsa, FertilityClosed60) { check_vsa("closed", "fertility_10k.off", 60, "", 0.1); }
TEST(AcceptanceVsa, FertilityClosed200) { check_vsa("closed", "fertility_10k.off", 200, "", 0.1); }

// Pins a limitation (issue 18): on the closed 10k-triangle elk with 60 proxies the solve
// succeeds, but some panels stay non-simple after the repair rounds; `facet vsa` exits 1 naming
// them and writes nothing. An improvement updates this test knowingly.
TEST(AcceptanceVsa, ElkClosed60NamesNonSimplePanels) {
  const auto data = test::data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent";
  const auto in = data / "closed" / "elk_10k.off";
  if (!std::filesystem::exists(in)) GTEST_SKIP() << in << " is absent";
  test::TempDir dir;
  const auto res = test::run_cli("vsa '" + in.string() + "' --proxies 60 -o '" + (dir / "p.obj").string() +
                                 "' --quiet --report '" + (dir / "r.json").string() + "'");
  EXPECT_EQ(res.exit_code, 1) << res.output;
  EXPECT_NE(res.output.find("simple_panels ("), std::string::npos) << res.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "p.obj"));
  const json report = json::parse(std::ifstream(dir / "r.json"));
  EXPECT_FALSE(report["fabrication"]["pass"].get<bool>());
  EXPECT_FALSE(report["fabrication"]["conditions"][0]["elements"].empty());
}
