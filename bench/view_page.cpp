// Benchmark of `facet view` (issue #21): pages of twisted quad grids (the output over the flat
// grid as its input, both with their per-face fields) and of any results given, their size, the
// time to build them, and the time headless Chromium takes to open them (web/test/check_page.mjs,
// one browser for all pages, each opened 3 times after a warm-up page: the navigation timing's
// load event, the browser's CPU time, and the page script's own marks). Run via `make bench`:
//   facet_bench_view_page [N ...] [RESULT ...]
// N: grid sizes (N x N quads; default 32 100 317, about 1k, 10k and 100k faces); RESULT: a
// report, result folder, mesh or Zome model. The browser part is skipped when node or chromium
// is absent. With FACET_BENCH_KEEP set, the pages and results stay in $TMPDIR/facet-bench-view.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/core/report.h"
#include "facet/view/page.h"

using namespace facet;
namespace fs = std::filesystem;

namespace {

struct Page {
  std::string name;
  fs::path html;
  std::size_t faces = 0, bytes = 0;
  double scene_s = 0, write_s = 0;
};

Page make_page(const std::string& name, const fs::path& result, const fs::path& dir) {
  Page p{name, dir / (name + ".html")};
  Stopwatch clock;
  const view::Scene scene = view::build_scene({result}, {}, Progress::none());
  p.scene_s = clock.seconds();
  clock = Stopwatch();
  p.bytes = view::write_page(scene, p.html).bytes;
  p.write_s = clock.seconds();
  for (const auto& l : scene.layers)
    if (l.type == view::Layer::Type::Mesh && l.visible) p.faces += l.element_count();
  return p;
}

/// A planarize-like report: the twisted grid over the flat one.
fs::path grid_result(int n, const fs::path& dir) {
  const fs::path out = dir / ("grid" + std::to_string(n) + ".obj"), in = dir / ("flat" + std::to_string(n) + ".obj");
  write_mesh(out, generate::twisted_quad_grid(n, 0.6));
  write_mesh(in, generate::twisted_quad_grid(n, 0.0));
  const json report = {{"command", "planarize"}, {"input", {{"path", in.string()}}}, {"files_written", {out.string()}}};
  const fs::path r = dir / ("grid" + std::to_string(n) + ".json");
  write_file_atomically(r, [&](std::ostream& s) { s << report.dump(); });
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (!view::viewer_available()) {
    std::printf("view_page: facet was built without npm, no viewer script\n");
    return 0;
  }
  std::vector<int> sizes;
  std::vector<fs::path> results;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (!a.empty() && a.find_first_not_of("0123456789") == std::string::npos) sizes.push_back(std::stoi(a));
    else results.emplace_back(a);
  }
  if (sizes.empty() && results.empty()) sizes = {32, 100, 317};
  const fs::path dir = fs::temp_directory_path() / "facet-bench-view";
  fs::create_directories(dir);
  std::vector<Page> pages;
  for (int n : sizes) pages.push_back(make_page("grid" + std::to_string(n), grid_result(n, dir), dir));
  for (std::size_t i = 0; i < results.size(); ++i)
    pages.push_back(make_page("result" + std::to_string(i), results[i], dir));

  // A warm-up page first (the browser's first page pays its GPU process start), then every page
  // kRepeats times; the medians are reported.
  constexpr int kRepeats = 3;
  std::string cmd = "node '" + (fs::path(FACET_SOURCE_DIR) / "web/test/check_page.mjs").string() + "'";
  const std::string shot = " '" + (dir / "shot.png").string() + "' --legend";
  cmd += " '" + pages.front().html.string() + "'" + shot;
  for (int r = 0; r < kRepeats; ++r)
    for (const Page& p : pages) cmd += " -- '" + p.html.string() + "'" + shot;
  std::string output;
  if (FILE* pipe = popen((cmd + " 2>&1").c_str(), "r")) {
    char buf[4096];
    for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) output.append(buf, n);
    pclose(pipe);
  }
  std::vector<json> opened;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("{\"ok\"", 0) == 0) opened.push_back(json::parse(line, nullptr, false));
  const bool complete = opened.size() == 1 + kRepeats * pages.size();
  if (!complete) std::printf("view_page: browser: %s\n", output.c_str());

  std::printf("view_page: page, shown faces, MiB, scene s, write s | Chromium, median of %d: load ms, "
              "browser CPU ms until ready / until the screenshot, script start / decoded / built / drawn ms\n",
              kRepeats);
  for (std::size_t i = 0; i < pages.size(); ++i) {
    const Page& p = pages[i];
    std::printf("view_page: %-8s %8zu %7.2f %6.2f %6.2f", p.name.c_str(), p.faces, p.bytes / 1048576.0,
                p.scene_s, p.write_s);
    if (complete) {
      auto median = [&](auto get) {
        std::vector<double> v;
        for (int r = 0; r < kRepeats; ++r) v.push_back(get(opened[1 + r * pages.size() + i]));
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
      };
      auto mark = [&](const char* name) {
        return median([&](const json& o) { return o.contains("timing") ? o["timing"].value(name, -1.0) : -1.0; });
      };
      bool ok = true;
      for (int r = 0; r < kRepeats; ++r) ok = ok && opened[1 + r * pages.size() + i].value("ok", false);
      std::printf(" | %6.0f %6.0f %6.0f   %5.0f / %5.0f / %5.0f / %5.0f  %s",
                  median([](const json& o) { return o.value("load_ms", -1.0); }),
                  median([](const json& o) { return o.value("browser_cpu_ready_ms", -1.0); }),
                  median([](const json& o) { return o.value("browser_cpu_ms", -1.0); }), mark("start"),
                  mark("decoded"), mark("built"), mark("drawn"), ok ? "ok" : "check failed");
    }
    std::printf("\n");
  }
  if (!std::getenv("FACET_BENCH_KEEP")) fs::remove_all(dir);  // set: keep the pages and results
  else std::printf("view_page: kept %s\n", dir.string().c_str());
  return 0;
}
