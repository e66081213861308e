// `facet view` and --html: pages written from results, exit codes, no partial output.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/view/page.h"
#include "test_support.h"

using facet::test::run_cli;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The scene JSON inlined into a page.
nlohmann::json scene_of(const fs::path& page) {
  const std::string html = slurp(page);
  const std::string open = "<script id=\"facet-scene\" type=\"application/json\">";
  const auto a = html.find(open);
  if (a == std::string::npos) return {};
  const auto b = html.find("</script>", a);
  std::string text = html.substr(a + open.size(), b - a - open.size());
  for (auto p = text.find("<\\/"); p != std::string::npos; p = text.find("<\\/", p)) text.replace(p, 3, "</");
  return nlohmann::json::parse(text);
}

}  // namespace

TEST(ViewCli, PlanarizeReportGivesOutputAndInputLayers) {
  if (!facet::view::viewer_available()) GTEST_SKIP() << "built without npm";
  facet::test::TempDir dir;
  const auto grid = dir / "grid.obj", out = dir / "grid.planar.obj", rep = dir / "r.json", page = dir / "p.html";
  ASSERT_EQ(run_cli("generate quad-grid -o '" + grid.string() + "' -q").exit_code, 0);
  auto r = run_cli("planarize '" + grid.string() + "' -o '" + out.string() + "' -q --report '" + rep.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_cli("view '" + rep.string() + "' -o '" + page.string() + "' -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto scene = scene_of(page);
  ASSERT_GE(scene["layers"].size(), 2u);
  const auto& output = scene["layers"][0];
  EXPECT_EQ(output["role"], "output");
  std::set<std::string> names;
  for (const auto& f : output["fields"]) names.insert(f["name"]);
  // Recomputed planarity, the PLY's before/after, distance and displacement to the input.
  for (const char* n : {"planarity", "planarity_before", "planarity_after", "distance to input", "displacement"})
    EXPECT_TRUE(names.contains(n)) << n;
  EXPECT_EQ(scene["layers"].back()["role"], "input");
  EXPECT_GT(scene["figures"].size(), 10u);
}

TEST(ViewCli, HtmlOptionOnAnyCommandRecordsThePage) {
  if (!facet::view::viewer_available()) GTEST_SKIP() << "built without npm";
  facet::test::TempDir dir;
  const auto ico = dir / "ico.obj", dual = dir / "dual.obj", rep = dir / "r.json", page = dir / "d.html";
  ASSERT_EQ(run_cli("generate icosphere -o '" + ico.string() + "' -q").exit_code, 0);
  const auto r = run_cli("dualize '" + ico.string() + "' -o '" + dual.string() + "' -q --report '" +
                         rep.string() + "' --html '" + page.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(page));
  std::ifstream in(rep);
  const auto report = nlohmann::json::parse(in);
  bool listed = false;
  for (const auto& f : report["files_written"]) listed |= f == page.string();
  EXPECT_TRUE(listed);
  EXPECT_EQ(scene_of(page)["layers"][0]["type"], "mesh");
}

TEST(ViewCli, BadInputIsExitTwoWithoutPage) {
  facet::test::TempDir dir;
  const auto page = dir / "p.html";
  auto r = run_cli("view '" + (dir / "missing.json").string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("facet: error: "), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(page));
  {
    std::ofstream bad(dir / "bad.json");
    bad << "{\"command\": \"planarize\", \"files_written\": [\"nowhere.obj\"]}";
    std::ofstream notjson(dir / "x.json");
    notjson << "{";
  }
  r = run_cli("view '" + (dir / "bad.json").string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("nowhere.obj"), std::string::npos) << r.output;
  r = run_cli("view '" + (dir / "x.json").string() + "' -o '" + page.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(page));
}

TEST(ViewCli, InfoHtmlShowsTheMeshByPlanarityAndFaceDegree) {
  if (!facet::view::viewer_available()) GTEST_SKIP() << "built without npm";
  facet::test::TempDir dir;
  const auto mesh = dir / "grid.obj", rep = dir / "r.json", page = dir / "info.html";
  ASSERT_EQ(run_cli("generate quad-grid -o '" + mesh.string() + "' -q").exit_code, 0);
  const auto r = run_cli("info '" + mesh.string() + "' -q --report '" + rep.string() + "' --html '" + page.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto scene = scene_of(page);
  ASSERT_EQ(scene["layers"].size(), 1u);
  const auto& layer = scene["layers"][0];
  EXPECT_EQ(layer["role"], "output");
  std::map<std::string, nlohmann::json> fields;
  for (const auto& f : layer["fields"]) fields[f["name"]] = f;
  ASSERT_TRUE(fields.contains("face degree"));
  ASSERT_TRUE(fields.contains("planarity"));  // a quad mesh
  EXPECT_EQ(fields["face degree"]["scale"], "category");
  EXPECT_EQ(fields["face degree"]["categories"][4]["name"], "4-gon");
  bool faces_figure = false;
  for (const auto& f : scene["figures"]) faces_figure |= f[0] == "statistics" && f[1] == "faces";
  EXPECT_TRUE(faces_figure);
}

// --html is checked with the other outputs, before the work: nothing is computed or written.
TEST(ViewCli, HtmlIsRefusedBeforeTheWork) {
  facet::test::TempDir dir;
  const auto grid = dir / "grid.obj", out = dir / "p.obj", page = dir / "p.html";
  ASSERT_EQ(run_cli("generate quad-grid -o '" + grid.string() + "' -q").exit_code, 0);
  auto r = run_cli("planarize '" + grid.string() + "' -o '" + out.string() + "' -q --html '" +
                   (dir / "no" / "p.html").string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  r = run_cli("info '" + grid.string() + "' -q --html '" + dir.path().string() + "'");  // a folder
  EXPECT_EQ(r.exit_code, 2);
  r = run_cli("zome info -q --html '" + page.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no model to show"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(page));
  r = run_cli("view '" + grid.string() + "' -o '" + (dir / "v.html").string() + "' -q --html '" + page.string() + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir / "v.html"));
  EXPECT_FALSE(fs::exists(page));
  r = run_cli("view '" + grid.string() + "' -o '" + (dir / "no" / "v.html").string() + "' -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
}
