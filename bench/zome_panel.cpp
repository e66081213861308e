// Table 10.1-style rows of `facet zome panel` (Chapter 10) on the patches of
// ../shared/data/patches: |Z|, quad : triangle ratio, % red / blue / yellow struts, time, mode,
// fixes, plus distance to the input and covered area, wall and CPU seconds (the process's
// user + system time of the run). Prints one JSON line per row.
// Usage: facet_bench_zome_panel [faces] [time_limit_seconds] [patch ...]
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "facet/core/io.h"
#include "facet/zome_panel/check.h"
#include "facet/zome_panel/panel.h"

using namespace facet;

namespace {
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

int main(int argc, char** argv) {
  const int faces = argc > 1 ? std::atoi(argv[1]) : 100;
  const double limit = argc > 2 ? std::atof(argv[2]) : 600;
  std::vector<std::string> names;
  for (int i = 3; i < argc; ++i) names.push_back(argv[i]);
  if (names.empty())
    names = {"hemisphere.off", "patch-20.off", "nefertiti.off", "three_peaks.off",
             "patch-01.off",   "hand_open.obj", "lion-head.off"};
  const std::filesystem::path dir = std::filesystem::path(FACET_DEFAULT_DATA_DIR) / "patches";
  if (!std::filesystem::exists(dir)) {
    std::printf("{\"skipped\": \"%s not found\"}\n", dir.c_str());
    return 0;
  }
  for (const auto& name : names) {
    const PolyMesh mesh = read_mesh(dir / name);
    zome_panel::PanelOptions o;
    o.target_faces = faces;
    o.time_limit = limit;
    const double cpu0 = cpu_seconds();
    const zome_panel::PanelResult r = zome_panel::panel_surface(mesh, o);
    const double cpu = cpu_seconds() - cpu0;
    const bool valid = zome_panel::check_paneling(r.model).valid;
    const auto& s = r.stats;
    std::printf(
        "{\"model\": \"%s\", \"faces\": %d, \"quad_triangle\": %.2f, \"red\": %.0f, \"blue\": %.0f, "
        "\"yellow\": %.0f, \"seconds\": %.1f, \"cpu_seconds\": %.1f, \"mode\": \"A/F\", \"fix\": %d, "
        "\"open_places\": %d, \"status\": \"%s\", \"rms\": %.4f, \"max\": %.4f, \"covered\": %.3f, "
        "\"valid\": %s}\n",
        name.c_str(), s.faces, s.quad_triangle_ratio, 100 * s.red, 100 * s.blue, 100 * s.yellow,
        r.field_seconds + r.grow_seconds, cpu, r.fixes, r.open_places, r.status.c_str(), s.rms_distance,
        s.max_distance, s.covered_area_fraction, valid ? "true" : "false");
    std::fflush(stdout);
  }
  return 0;
}
