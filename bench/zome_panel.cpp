// Table 10.1-style rows of `facet zome panel` (Chapter 10) on the patches of
// ../shared/data/patches: |Z|, quad : triangle ratio, % red / blue / yellow struts, time, mode,
// fixes, plus distance to the input and covered area, wall and CPU seconds (the process's
// user + system time of the run) and panels per CPU minute. Prints one JSON line per row.
// Usage: facet_bench_zome_panel [faces] [time_limit_seconds] [patch[@plane_type] ...]
// `patch@T` runs symmetry mode with a plane of type T (1, 2, 3) on the patch's symmetry plane
// (hemisphere, lion-head: x = 0; nefertiti: x = 0.07; suzanne: x = 1.2535). suzanne.obj is
// prepared as its face (cut at z = 0.3, largest component, eye sockets filled),
// falconstatue_open.obj as its largest component (Section 10.5; docs/zome_panel.md).
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "facet/core/io.h"
#include "facet/zome_panel/check.h"
#include "facet/zome_panel/panel.h"
#include "facet/zome_panel/prepare.h"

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
    names = {"hemisphere.off", "patch-20.off",    "nefertiti.off",       "three_peaks.off",
             "patch-01.off",   "hand_open.obj",   "lion-head.off",       "cat_head.obj",
             "demosthenes.obj", "mannequin-devil.off", "falconstatue_open.obj", "suzanne.obj",
             "cube_no_bottom.obj", "minimal_surface.obj"};
  const std::filesystem::path dir = std::filesystem::path(FACET_DEFAULT_DATA_DIR) / "patches";
  if (!std::filesystem::exists(dir)) {
    std::printf("{\"skipped\": \"%s not found\"}\n", dir.c_str());
    return 0;
  }
  const std::map<std::string, double> symmetry_x{
      {"hemisphere.off", 0}, {"lion-head.off", 0}, {"nefertiti.off", 0.07}, {"suzanne.obj", 1.2535}};
  for (const auto& arg : names) {
    const std::string name = arg.substr(0, arg.find('@'));
    const int type = arg.find('@') == std::string::npos ? 0 : std::atoi(arg.c_str() + arg.find('@') + 1);
    zome_panel::PatchPreparation prep;
    if (name == "suzanne.obj") {
      prep.has_cut_plane = true;
      prep.cut_plane = {0, 0, 0.3, 0, 0, 1};
      prep.largest_component = prep.fill_holes = true;
    }
    if (name == "falconstatue_open.obj") prep.largest_component = true;
    const PolyMesh mesh = zome_panel::prepare_patch(read_mesh(dir / name), prep).mesh;
    zome_panel::PanelOptions o;
    o.target_faces = faces;
    o.time_limit = limit;
    if (type > 0) {
      if (!symmetry_x.count(name)) {
        std::printf("{\"model\": \"%s\", \"error\": \"no symmetry plane known\"}\n", name.c_str());
        continue;
      }
      o.mode = zome_panel::Mode::Symmetry;
      o.plane_type = type;
      o.plane_point = {symmetry_x.at(name), 0, 0};
      o.plane_normal = {1, 0, 0};
    }
    const double cpu0 = cpu_seconds();
    const zome_panel::PanelResult r = zome_panel::panel_surface(mesh, o);
    const double cpu = cpu_seconds() - cpu0;
    const bool valid = zome_panel::check_paneling(r.model).valid;
    const auto& s = r.stats;
    const std::string mode = type > 0 ? "A/S" + std::to_string(type) : "A/F";
    std::printf(
        "{\"model\": \"%s\", \"target\": %d, \"faces\": %d, \"quad_triangle\": %.2f, \"red\": %.0f, "
        "\"blue\": %.0f, \"yellow\": %.0f, \"seconds\": %.1f, \"cpu_seconds\": %.1f, "
        "\"panels_per_cpu_minute\": %.0f, \"mode\": \"%s\", \"fix\": %d, \"open_places\": %d, "
        "\"status\": \"%s\", \"rms\": %.4f, \"max\": %.4f, \"covered\": %.3f, \"valid\": %s}\n",
        name.c_str(), faces, s.faces, s.quad_triangle_ratio, 100 * s.red, 100 * s.blue, 100 * s.yellow,
        r.field_seconds + r.grow_seconds, cpu, cpu > 0 ? 60 * s.faces / cpu : 0.0, mode.c_str(), r.fixes,
        r.open_places, r.status.c_str(), s.rms_distance, s.max_distance, s.covered_area_fraction,
        valid ? "true" : "false");
    std::fflush(stdout);
  }
  return 0;
}
