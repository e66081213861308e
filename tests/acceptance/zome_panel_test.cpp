// Acceptance: `facet zome panel` on the patches of ../shared/data/patches (Chapter 10), free
// mode and symmetry mode with planes of type 1, 2 and 3; every result re-checked by
// `facet zome check` and by the command's independent check, the written files read back.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "facet/zome/io.h"
#include "facet/zome_panel/check.h"
#include "test_support.h"

namespace facet::test {
namespace {

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::filesystem::path patch(const std::string& name) {
  const auto dir = data_dir();
  if (dir.empty()) return {};
  const auto p = dir / "patches" / name;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

void expect_valid_paneling(const std::filesystem::path& model_path) {
  const auto check = run_cli("zome check '" + model_path.string() + "'");
  EXPECT_EQ(check.exit_code, 0) << check.output;
  const zome::ZomeModel m = zome::read_model(model_path);
  const zome_panel::PanelingCheck c = zome_panel::check_paneling(m);
  EXPECT_TRUE(c.valid) << c.to_json().dump(1);
  EXPECT_TRUE(c.disk);
  EXPECT_EQ(c.not_in_p, 0);
  EXPECT_EQ(c.intersecting_pairs, 0);
}

class FreeMode : public ::testing::TestWithParam<std::string> {};

TEST_P(FreeMode, CompleteValidDiskPaneling) {
  const auto in = patch(GetParam());
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/" << GetParam() << " not found";
  TempDir tmp;
  const auto out = tmp / "out.zome.json";
  const auto rep = tmp / "report.json";
  const auto r = run_cli("zome panel '" + in.string() + "' -o '" + out.string() + "' -o '" +
                         (tmp / "out.vef").string() + "' -o '" + (tmp / "out.ply").string() +
                         "' -o '" + (tmp / "out.csv").string() +
                         "' --faces 40 --time-limit 120 --quiet --report '" + rep.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = read_json(rep);
  EXPECT_EQ(j["status"], "complete") << j.dump(1);
  EXPECT_TRUE(j["verification"]["paneling"]["valid"].get<bool>());
  EXPECT_TRUE(j["verification"]["zome_check"]["valid"].get<bool>());
  const auto& res = j["result"];
  EXPECT_GE(res["table_10_1"]["faces"].get<int>(), 15);
  EXPECT_GT(res["covered_area_fraction"].get<double>(), 0.9);
  EXPECT_LT(res["distance"]["rms_relative_to_diagonal"].get<double>(), 0.06);
  const double colours = res["table_10_1"]["percent_red"].get<double>() +
                         res["table_10_1"]["percent_blue"].get<double>() +
                         res["table_10_1"]["percent_yellow"].get<double>();
  EXPECT_NEAR(colours, 100.0, 1e-9);
  expect_valid_paneling(out);
  // The VEF reads back to the same nodes; the BOM lists panels by type code.
  const zome::ZomeModel a = zome::read_model(out), b = zome::read_model(tmp / "out.vef");
  EXPECT_EQ(a.nodes, b.nodes);
  std::ifstream bom(tmp / "out.csv");
  const std::string text((std::istreambuf_iterator<char>(bom)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("panel "), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(tmp / "out.ply"));
}

INSTANTIATE_TEST_SUITE_P(Patches, FreeMode,
                         ::testing::Values("hemisphere.off", "patch-20.off", "nefertiti.off"),
                         [](const auto& test_info) {
                           std::string n = test_info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

class SymmetryMode : public ::testing::TestWithParam<int> {};

TEST_P(SymmetryMode, ExactlyMirrorSymmetric) {
  // The hemisphere patch is symmetric about x = 0 (Figure 10.12 uses planes of type 1, 2, 3).
  const auto in = patch("hemisphere.off");
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/hemisphere.off not found";
  TempDir tmp;
  const auto out = tmp / "sym.zome.json";
  const auto rep = tmp / "report.json";
  const auto r = run_cli("zome panel '" + in.string() + "' -o '" + out.string() +
                         "' --faces 40 --mode symmetry --plane 0,0,0,1,0,0 --plane-type " +
                         std::to_string(GetParam()) + " --time-limit 120 --quiet --report '" +
                         rep.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = read_json(rep);
  EXPECT_TRUE(j["verification"]["mirror_symmetric"].get<bool>());
  EXPECT_EQ(j["mode_table_10_1"], "A/S" + std::to_string(GetParam()));
  expect_valid_paneling(out);
  // Independently of the command: the written model is its own mirror image.
  const zome::ZomeModel m = zome::read_model(out);
  zome::GVec normal{};
  for (const auto& pl : zome::zome_system().planes())
    if (pl.type == GetParam()) {
      normal = pl.normal;
      break;
    }
  EXPECT_TRUE(zome_panel::is_mirror_symmetric(m, normal));
}

INSTANTIATE_TEST_SUITE_P(PlaneTypes, SymmetryMode, ::testing::Values(1, 2, 3));

TEST(ZomePanelInput, ClosedMeshIsRefusedWithTheHint) {
  const auto dir = data_dir();
  if (dir.empty() || !std::filesystem::exists(dir / "closed" / "eight.off"))
    GTEST_SKIP() << "../shared/data/closed/eight.off not found";
  TempDir tmp;
  const auto out = tmp / "x.zome.json";
  const auto r = run_cli("zome panel '" + (dir / "closed" / "eight.off").string() + "' -o '" +
                         out.string() + "' --faces 50");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cut it open"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ZomePanelInput, MissingScaleIsBadUsage) {
  const auto in = patch("hemisphere.off");
  if (in.empty()) GTEST_SKIP() << "../shared/data/patches/hemisphere.off not found";
  TempDir tmp;
  const auto r = run_cli("zome panel '" + in.string() + "' -o '" + (tmp / "x.zome.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace facet::test
