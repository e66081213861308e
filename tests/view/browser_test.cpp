// The browser test of issue #21: the page of each result kind is loaded in headless Chromium
// (web/test/check_page.mjs, puppeteer-core; one browser for all pages, each in a fresh tab), which
// waits for window.facetReady, takes a screenshot of the canvas and checks it: enough distinct
// colours, legend and figures present, no console or page error, no external resource. Skipped
// with the reason when Chromium or node is absent.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "facet/view/page.h"
#include "facet/zome/io.h"
#include "facet/zome/system.h"
#include "test_support.h"

using facet::test::run_cli;
namespace fs = std::filesystem;

namespace {

struct Page {
  std::string kind;  ///< the result kind, for the messages
  fs::path html;
  std::string flags;  ///< check_page.mjs checks: --layers N --legend --figures --series
};

struct Checked {
  int exit_code = -1;
  std::string output;
  std::vector<nlohmann::json> results;  ///< one per page, in order
};

/// One node process, one browser: every page in turn.
Checked check_pages(const std::vector<Page>& pages) {
  const fs::path script = fs::path(FACET_SOURCE_DIR) / "web/test/check_page.mjs";
  std::string cmd = "node '" + script.string() + "'";
  for (std::size_t i = 0; i < pages.size(); ++i) {
    fs::path shot = pages[i].html;
    shot.replace_extension(".png");
    cmd += std::string(i ? " --" : "") + " '" + pages[i].html.string() + "' '" + shot.string() + "' " + pages[i].flags;
  }
  cmd += " 2>&1";
  Checked c;
  FILE* pipe = popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) c.output.append(buf, n);
  const int status = pclose(pipe);
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::istringstream lines(c.output);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("{\"ok\"", 0) == 0) c.results.push_back(nlohmann::json::parse(line, nullptr, false));
  return c;
}

class Browser : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!facet::view::viewer_available()) GTEST_SKIP() << "facet was built without npm: no viewer script";
    if (std::system("command -v node >/dev/null") != 0) GTEST_SKIP() << "node is not installed";
    if (!fs::exists(fs::path(FACET_SOURCE_DIR) / "web/node_modules/puppeteer-core"))
      GTEST_SKIP() << "web/node_modules/puppeteer-core is absent (run `make deps`)";
    if (!fs::exists("/usr/bin/chromium") && !std::getenv("FACET_CHROMIUM"))
      GTEST_SKIP() << "chromium is not installed (Debian package chromium)";
  }
  /// `facet view RESULTS -o KIND.html`, the page to be checked with `flags`.
  void add_page(const std::string& kind, const std::string& results, const std::string& flags) {
    const fs::path html = dir / (kind + ".html");
    const auto r = run_cli("view " + results + " -o '" + html.string() + "' -q");
    ASSERT_EQ(r.exit_code, 0) << kind << ": " << r.output;
    pages.push_back({kind, html, flags});
  }
  std::string in(const std::string& name) const { return "'" + (dir / name).string() + "'"; }
  void add_planarize();
  void add_vsa();
  void add_spaceframe();
  void add_pointfold();
  void add_zome();
  void add_info();
  facet::test::TempDir dir;
  std::vector<Page> pages;
};

void Browser::add_planarize() {
  ASSERT_EQ(run_cli("generate quad-grid -o " + in("g.obj") + " -q").exit_code, 0);
  ASSERT_EQ(run_cli("planarize " + in("g.obj") + " -o " + in("p.obj") + " -q --report " + in("planarize.json")).exit_code, 0);
  add_page("planarize", in("planarize.json"), "--layers 2 --legend --figures");
}

void Browser::add_vsa() {
  ASSERT_EQ(run_cli("generate shell-roof -o " + in("s.obj") + " -q").exit_code, 0);
  ASSERT_EQ(run_cli("vsa " + in("s.obj") + " --proxies 8 -o " + in("v.obj") + " -q --report " + in("vsa.json")).exit_code, 0);
  add_page("vsa", in("vsa.json"), "--layers 3 --legend --figures");
}

void Browser::add_spaceframe() {
  ASSERT_EQ(run_cli("generate hemisphere -r 4 -o " + in("h.obj") + " -q").exit_code, 0);
  const auto r = run_cli("spaceframe " + in("h.obj") + " -o " + in("frame") + " --offset 0.1 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  add_page("spaceframe", in("frame"), "--layers 4 --legend --figures");
}

void Browser::add_pointfold() {
  ASSERT_EQ(run_cli("generate shell-roof -r 2 -o " + in("roof.obj") + " -q").exit_code, 0);
  const auto r = run_cli("pointfold " + in("roof.obj") + " -o " + in("pf") +
                         " --prism-level 4 --max-level 8 --phase-one-level 3 -q --report " + in("pointfold.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  add_page("pointfold", in("pointfold.json"), "--layers 2 --legend --figures --series");
}

void Browser::add_zome() {
  // The first 24 panels of Panels(d = 0, l = 0), each on its own nodes, on a 6 x 4 grid.
  const auto& sys = facet::zome::zome_system();
  facet::zome::ZomeModel m;
  int placed = 0;
  for (const auto& loop : sys.panels(0, 0)) {
    if (placed == 24) break;
    facet::zome::ZVec origin;
    for (int k = 0; k < 5 * (placed % 6); ++k) origin = origin + sys.vector(2 * 3).vector;  // slot 2
    for (int k = 0; k < 5 * (placed / 6); ++k) origin = origin + sys.vector(4 * 3).vector;  // slot 4
    const auto corners = sys.panel_corners(loop, origin);
    std::vector<int> face;
    for (int k = 0; k < loop.sides; ++k) face.push_back(m.add_node(corners[k]));
    for (int k = 0; k < loop.sides; ++k) m.add_strut(face[k], face[(k + 1) % loop.sides]);
    m.faces.push_back(face);
    ++placed;
  }
  facet::zome::write_model(dir / "m.zome.json", m);
  add_page("zome", in("m.zome.json"), "--layers 3 --legend");
}

/// `facet info --html`: the mesh by planarity and face degree, the statistics as figures.
void Browser::add_info() {
  ASSERT_EQ(run_cli("generate shell-roof -o " + in("i.obj") + " -q").exit_code, 0);
  const fs::path html = dir / "info.html";
  const auto r = run_cli("info " + in("i.obj") + " -q --html '" + html.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  pages.push_back({"info", html, "--layers 1 --legend --figures"});
}

}  // namespace

// Planarize (output over input, planarity legend), VSA panels by id, space-frame layers and
// struts, point-fold dies by id with the search series, a Zome model's struts, balls and panels,
// and the page of `facet info --html`.
TEST_F(Browser, EveryResultKindDrawsWithLegendAndFigures) {
  add_planarize();
  add_vsa();
  add_spaceframe();
  add_pointfold();
  add_zome();
  add_info();
  if (HasFatalFailure()) return;
  const Checked c = check_pages(pages);
  if (c.exit_code == 2) GTEST_SKIP() << "the browser could not run: " << c.output;
  EXPECT_EQ(c.exit_code, 0) << c.output;
  ASSERT_EQ(c.results.size(), pages.size()) << c.output;
  for (std::size_t i = 0; i < pages.size(); ++i) {
    SCOPED_TRACE(pages[i].kind);
    const nlohmann::json& r = c.results[i];
    ASSERT_TRUE(r.is_object()) << c.output;
    EXPECT_TRUE(r["problems"].empty()) << r.dump();
    EXPECT_GE(r["colours"].get<int>(), 32) << r.dump();
    std::cout << "browser check " << pages[i].kind << ": " << r.dump() << "\n";
  }
}
