// Benchmark of VTPI planarization (Tables 4.1/4.2) and of how its time grows with size.
//
//   facet_bench_planar_planarize table  [DATA]   FANDISK row of Tables 4.1/4.2: HLL, LHL, LLH, HHH
//                                               x standard/midpoint normals
//   facet_bench_planar_planarize scaling [DATA]  HLL (the default) on quads of growing size (fandisk,
//                                               fertility, gear, sword, plus generated grids)
//   facet_bench_planar_planarize mesh FILE [PRESET]
//                                               (--subdivide K: K Catmull-Clark steps first, an
//                                               all-quad mesh of about 4^K times the faces)
//   facet_bench_planar_planarize grid N [PRESET]  the generated twisted N x N quad grid
//                                               (facet generate quad-grid --resolution N;
//                                               N = 320: 102400 quads)
//   facet_bench_planar_planarize distance INPUT OUTPUT
//                                               any planarizer's OUTPUT (e.g. a peer's) against
//                                               INPUT with the figures of the `mesh` rows: mean /
//                                               max vertex displacement (same vertex count only),
//                                               Hausdorff / RMS both ways, output planarity
// Options after the mode: --warm-start N (default: the library's), --time-limit S,
// --solver auto|newton|ipopt (default auto: Newton on the points-only form, Ipopt on failure),
// --kkt auto|mumps|cholesky (the Newton path's KKT factorization; default auto: CHOLMOD, MUMPS where it cannot),
// --trace L (the solver's print level: 1 iterations, 6 every factorization).
// Prints one Markdown row per run; figures go into the issue note with the machine.
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/core/metrics.h"
#include "facet/core/report.h"
#include "facet/planar/planarize.h"

#include <OpenMesh/Tools/Subdivider/Uniform/CatmullClarkT.hh>

using namespace facet;
namespace fs = std::filesystem;

namespace {

int g_warm = -1, g_subdivide = 0, g_print_level = 0;
double g_time_limit = 0;
vtpi::SolverMethod g_method = vtpi::SolverMethod::Auto;
vtpi::KktFactorization g_kkt = vtpi::KktFactorization::Auto;

void header() {
  std::printf("| mesh | faces | preset | normals | warm start | iterations | t_opt (s) | t_fcn (s) | "
              "t_total (s) | cpu (s) | s / iteration | delta max before | delta max after | mean / max displacement (%% diag) | "
              "Hausdorff / RMS to the input (%% diag) | solver | status |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

/// CPU seconds of this process so far (user + system), for runs on a shared machine.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void run(const std::string& name, const PolyMesh& mesh, const std::string& preset, planar::NormalInit normals) {
  planar::PlanarizeOptions o;
  const auto w = planar::weight_preset(preset);
  o.weights.pos = w->pos, o.weights.vec = w->vec, o.weights.len = w->len;
  o.normals = normals;
  if (g_warm >= 0) o.warm_start_sweeps = g_warm;
  o.solver.time_limit = g_time_limit;
  o.solver.method = g_method;
  o.solver.kkt_factorization = g_kkt;
  o.solver.print_level = g_print_level;
  Stopwatch clock;
  const double cpu0 = cpu_seconds();
  const auto r = planar::planarize(mesh, o, Progress::none());
  const double total = clock.seconds(), cpu = cpu_seconds() - cpu0;
  // The output's distance to the input surface, both ways (core's surface_distance, exact
  // closest points on the other surface).
  const SurfaceDistance d = surface_distance(r.mesh, mesh);
  std::printf("| %s | %zu | %s | %s | %d | %d | %.2f | %.2f | %.2f | %.2f | %.3f | %.5f | %.2e | %.3f / %.2f | %.3f / %.4f | %s | %s |\n",
              name.c_str(), mesh.n_faces(), preset.c_str(),
              normals == planar::NormalInit::Midpoint ? "midpoint" : "standard", r.warm_start_sweeps,
              r.iterations, r.seconds_optimizer, r.seconds_function, total, cpu,
              (r.seconds_optimizer + r.seconds_function) / std::max(1, r.iterations),
              planar::worst_planarity(r.before), planar::worst_planarity(r.after),
              100 * r.displacement.mean, 100 * r.displacement.max, 100 * d.hausdorff, 100 * d.rms,
              r.solve.method.c_str(), r.status.c_str());
  std::fflush(stdout);
  // With --trace: the objective to full precision, to compare iterates between builds.
  if (g_print_level > 0) std::fprintf(stderr, "objective %.16e\n", r.solve.objective);
}

/// The `distance` mode: the figures `run` prints, for an output written by any tool.
int distance(const std::string& input, const std::string& output) {
  const PolyMesh in = read_mesh(input), out = read_mesh(output);
  std::printf("| input | output | faces | mean / max displacement (%% diag) | Hausdorff out->in / in->out / max (%% diag) | "
              "RMS out->in / in->out / pooled (%% diag) | delta_PQ max / k-gon max |\n|---|---|---|---|---|---|---|\n");
  std::string disp = "n/a (vertex count differs)";
  if (in.n_vertices() == out.n_vertices()) {
    const Summary s = vertex_displacement(out, in);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4f / %.3f", 100 * s.mean, 100 * s.max);
    disp = buf;
  }
  const SurfaceDistance d = surface_distance(out, in);  // relative to the input's diagonal
  const PlanarityReport p = planarity(out);
  std::printf("| %s | %s | %zu | %s | %.3f / %.3f / %.3f | %.4f / %.4f / %.4f | %.2e / %.2e |\n",
              fs::path(input).filename().c_str(), fs::path(output).filename().c_str(), out.n_faces(), disp.c_str(),
              100 * d.hausdorff_a_to_b, 100 * d.hausdorff_b_to_a, 100 * d.hausdorff, 100 * d.rms_a_to_b,
              100 * d.rms_b_to_a, 100 * d.rms, p.quads.max, p.polygons.max);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode = argc > 1 ? argv[1] : "table";
  std::vector<std::string> pos;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--warm-start") && i + 1 < argc) g_warm = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--subdivide") && i + 1 < argc) g_subdivide = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--time-limit") && i + 1 < argc) g_time_limit = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--solver") && i + 1 < argc) {
      const std::string m = argv[++i];
      g_method = m == "ipopt" ? vtpi::SolverMethod::Ipopt : m == "newton" ? vtpi::SolverMethod::Newton : vtpi::SolverMethod::Auto;
    }
    else if (!std::strcmp(argv[i], "--kkt") && i + 1 < argc) {
      const std::string k = argv[++i];
      g_kkt = k == "mumps" ? vtpi::KktFactorization::Mumps : k == "cholesky" ? vtpi::KktFactorization::Cholesky
                                                                               : vtpi::KktFactorization::Auto;
    }
    else if (!std::strcmp(argv[i], "--trace") && i + 1 < argc) g_print_level = std::atoi(argv[++i]);
    else pos.push_back(argv[i]);
  }
  try {
    if (mode == "mesh") {
      if (pos.empty()) return std::fprintf(stderr, "usage: mesh FILE [PRESET]\n"), 2;
      PolyMesh m = read_mesh(pos[0]);
      std::string name = fs::path(pos[0]).filename().string();
      if (g_subdivide > 0) {
        // OpenMesh's Catmull-Clark: the 30k-100k-quad rows from real meshes.
        OpenMesh::Subdivider::Uniform::CatmullClarkT<PolyMesh> cc;
        cc.attach(m);
        cc(g_subdivide);
        cc.detach();
        name += " (Catmull-Clark x" + std::to_string(g_subdivide) + ")";
      }
      header();
      run(name, m, pos.size() > 1 ? pos[1] : "HLL", planar::NormalInit::Standard);
      return 0;
    }
    if (mode == "distance") {
      if (pos.size() < 2) return std::fprintf(stderr, "usage: distance INPUT OUTPUT\n"), 2;
      return distance(pos[0], pos[1]);
    }
    if (mode == "grid") {
      if (pos.empty()) return std::fprintf(stderr, "usage: grid N [PRESET]\n"), 2;
      const int n = std::atoi(pos[0].c_str());
      header();
      run("twisted_quad_grid(" + std::to_string(n) + ")", generate::twisted_quad_grid(n),
          pos.size() > 1 ? pos[1] : "HLL", planar::NormalInit::Standard);
      return 0;
    }
    const fs::path data = pos.empty() ? fs::path(FACET_DEFAULT_DATA_DIR) : fs::path(pos[0]);
    if (mode == "table") {
      const PolyMesh m = read_mesh(data / "quads/fandisk_quads.off");
      header();
      for (const char* preset : {"HLL", "LHL", "LLH", "HHH"})
        for (auto n : {planar::NormalInit::Standard, planar::NormalInit::Midpoint}) run("fandisk_quads", m, preset, n);
      return 0;
    }
    if (mode == "scaling") {
      header();
      // The generated grid is twisted hard (about 200 Ipopt iterations already at 32 x 32), so
      // only its small sizes are run; the four data meshes span 764 to 22465 faces.
      for (int n : {16, 32}) {
        run("twisted_quad_grid(" + std::to_string(n) + ")", generate::twisted_quad_grid(n), "HLL",
            planar::NormalInit::Standard);
      }
      for (const char* f : {"quads/fandisk_quads.off", "quads/vcg_fertility_quad.off",
                            "quads/polylaplace_gear.obj", "quads/sword_quad_dominant.obj"}) {
        if (!fs::exists(data / f)) continue;
        run(fs::path(f).filename().string(), read_mesh(data / f), "HLL", planar::NormalInit::Standard);
      }
      return 0;
    }
    std::fprintf(stderr, "unknown mode '%s' (table, scaling, mesh, grid, distance)\n", mode.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
