// Benchmark of `spaceframe` (Chapter 5) on the architectural meshes of ../shared/data/arch of the
// dissertation's size (it reports < 30 s for 368-468 faces) and on generated shapes: every
// architectural triangle mesh of up to ~600 faces. One frame per mesh (no repetitions); prints
// faces, offset, Ipopt iterations (all solves), separation re-solves, process CPU time, solve
// wall time and the status.
// Usage: facet_bench_spaceframe [DATA_DIR] [offset in mean edge lengths, default 0.4]
//        [open] [cold] [NAME=VALUE ...]   (open: --boundary open; cold: no warm start of the
//        re-solves; NAME=VALUE: extra Ipopt options)
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <filesystem>

#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/core/report.h"
#include "facet/spaceframe/layer_intersections.h"
#include "facet/spaceframe/spaceframe.h"

using namespace facet;

namespace {

spaceframe::SpaceFrameOptions g_options;

void bench(const std::string& name, const PolyMesh& mesh, double rel_offset) {
  spaceframe::SpaceFrameOptions o = g_options;
  o.offset = rel_offset * mean_edge_length(mesh);
  o.merge = false;  // the first frame alone (merging adds a re-solve where nodes are close)
  Stopwatch clock;
  const std::clock_t cpu0 = std::clock();
  const auto r = spaceframe::build_space_frame(mesh, o, Progress::none());
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double t = clock.seconds();
  const auto li = spaceframe::check_layer_intersections(mesh, r.dual, r.dual_face_vertex, r.struts);
  std::printf("%-28s %6zu faces  H %-8.4g %5d it  %d sep  cpu %7.2f s  solve %7.2f s  total %7.2f s  %s  "
              "layer pairs %ld, strut hits %ld, dual self pairs %ld\n",
              name.c_str(), mesh.n_faces(), o.offset, r.solve.iterations + r.solve_merged.iterations,
              r.separation_rounds, cpu,
              r.solve.seconds_total + r.solve_merged.seconds_total, t,
              !r.success ? ("FAILED: " + r.status.substr(0, 60)).c_str()
              : (li.face_pairs > 0 || li.strut_hits > 0) ? "FAILED: layers intersect"
                                                        : "ok",
              li.face_pairs,
              li.strut_hits, li.dual_self_pairs);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path data = argc > 1 ? argv[1] : FACET_DEFAULT_DATA_DIR;
  const double rel = argc > 2 ? std::atof(argv[2]) : 0.4;
  for (int k = 3; k < argc; ++k) {
    const std::string a = argv[k];
    const auto eq = a.find('=');
    if (a == "open") g_options.boundary = spaceframe::BoundaryMode::Open;
    else if (a == "cold") g_options.warm_start = false;
    else if (eq != std::string::npos)
      g_options.solver.ipopt_options.push_back({a.substr(0, eq), a.substr(eq + 1)});
  }
  bench("generated hemisphere(8)", generate::hemisphere(8), rel);
  bench("generated shell_roof(14)", generate::shell_roof(14), rel);
  for (const char* name : {"arch/dos_tri_dome.obj", "arch/rgs_Ruled.ply", "arch/rgs_Taut.ply",
                           "arch/gdl_BoonieBraced.ply", "arch/gdl_BoonieChaotic.ply"}) {
    const auto path = data / name;
    if (!std::filesystem::exists(path)) {
      std::printf("%-28s skipped (absent)\n", name);
      continue;
    }
    bench(name, read_mesh(path), rel);
  }
  return 0;
}
