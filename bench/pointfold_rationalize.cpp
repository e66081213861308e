// Benchmark of facet pointfold's rationalization in the layout of Table 7.1: per mesh and
// constraint configuration (CP; CP+ISF 20..50 degrees with the smooth height field; CP+CC with
// radius 5% of the mean edge), h = 20% of the mean edge, eps = 2% of h, default levels and
// memory budget. Each run is a forked child, so that its peak resident set (getrusage) and CPU
// time are its own. Every result is re-verified (apex angles vs die, valid(T, a)) before it
// is printed. Columns "own": dies of one triangle (valid singletons); "cust": custom, invalid
// elements of empty validity volumes; "dsl": dies removed by the dissolve post-pass, "dsl s" its time
// (included in phase II).
//
// Usage: facet_bench_pointfold_rationalize [MESH | shell-roof:ROWS ...] [--configs cp,isf,cc]
//                                          [--search-budget N] [--memory-mib M] [--split-margin R]
//                                          [--cc-rel F]  (CC radius F x mean edge, default 0.05)
//                                          [--dissolve N] (post-pass on dies of <= N triangles, default 3)
// Default: arch/dos_tri_dome.obj, arch/rgs_Taut.ply (../shared/data) and shell-roof:14 (468 faces).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/core/report.h"
#include "facet/pointfold/rationalize.h"

using namespace facet;

namespace {

struct Config {
  std::string name;
  bool isf = false;
  bool cc = false;
};

PolyMesh load(const std::string& spec) {
  if (spec.rfind("shell-roof:", 0) == 0) return generate::shell_roof(std::atoi(spec.c_str() + 11));
  std::filesystem::path p(spec);
  if (!std::filesystem::exists(p)) p = std::filesystem::path(FACET_DEFAULT_DATA_DIR) / spec;
  return read_mesh(p);
}

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Settings {
  std::uint64_t budget = 2000, memory = 0;
  double split_margin = 0, cc_rel = 0.05;
  int dissolve = 3;
};

int run(const std::string& spec, const Config& c, const Settings& s) {
  const PolyMesh mesh = load(spec);
  pointfold::RationalizeOptions o;
  o.validity.height = 0.2 * mean_edge_length(mesh);
  o.validity.tolerance = 0.02 * o.validity.height;
  o.search_budget = s.budget;
  o.split_margin = s.split_margin;
  o.dissolve_max = s.dissolve;
  if (s.memory) o.memory_budget = s.memory;
  if (c.cc) o.validity.centricity_radius = s.cc_rel * mean_edge_length(mesh);
  Stopwatch clock;
  double field_seconds = 0;
  if (c.isf) {
    o.validity.isf = true;
    o.face_heights = pointfold::isf_height_field(mesh, o.validity).heights;
    field_seconds = clock.seconds();
  }
  const auto r = pointfold::rationalize(mesh, o, Progress::none());
  const double wall = clock.seconds(), cpu = cpu_seconds();
  // Re-verification with freshly built volumes.
  const auto volumes = pointfold::validity_volumes(mesh, o.validity, o.face_heights);
  double worst = 0;
  std::size_t invalid = 0;
  for (const auto& e : r.elements) {
    const auto a = pointfold::apex_angles(volumes[e.face].base.rotated(e.ordering), e.apex);
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(a[k] - r.dies[e.die].angles[k]));
    invalid += !volumes[e.face].valid(e.apex);
  }
  const bool ok = worst <= 1e-9 && invalid == r.empty_volumes.size();
  std::size_t custom = 0, own = 0;
  for (const auto& d : r.dies) custom += d.custom, own += d.singleton;
  std::printf("%-24s %6zu  %-7s %5zu %4zu %4zu %6.1f%%  %7.1f %8.1f %8.1f %8.1f %8.1f %8.0f  %2d/%2d %4d %6.1f  %s\n", spec.c_str(),
              mesh.n_faces(), c.name.c_str(), r.dies.size(), own, custom, 100 * r.gain, field_seconds, r.seconds_phase_one,
              r.seconds_phase_two, wall, cpu, peak_memory_mib(), r.phase_one_levels, r.deepest_level, r.dissolved_dies, r.seconds_dissolve,
              ok ? "verified" : "VERIFICATION FAILED");
  std::fflush(stdout);
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes;
  std::vector<Config> configs;
  Settings settings;
  std::string config_list = "cp,isf,cc";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--configs" && i + 1 < argc) config_list = argv[++i];
    else if (a == "--search-budget" && i + 1 < argc) settings.budget = std::strtoull(argv[++i], nullptr, 10);
    else if (a == "--split-margin" && i + 1 < argc) settings.split_margin = std::strtod(argv[++i], nullptr);
    else if (a == "--memory-mib" && i + 1 < argc) settings.memory = std::strtoull(argv[++i], nullptr, 10) << 20;
    else if (a == "--cc-rel" && i + 1 < argc) settings.cc_rel = std::strtod(argv[++i], nullptr);
    else if (a == "--dissolve" && i + 1 < argc) settings.dissolve = std::atoi(argv[++i]);
    else meshes.push_back(a);
  }
  if (meshes.empty()) meshes = {"arch/dos_tri_dome.obj", "arch/rgs_Taut.ply", "shell-roof:14"};
  for (const char* name : {"cp", "isf", "cc"}) {
    if (config_list.find(name) == std::string::npos) continue;
    if (!std::strcmp(name, "cp")) configs.push_back({"CP", false, false});
    if (!std::strcmp(name, "isf")) configs.push_back({"CP+ISF", true, false});
    if (!std::strcmp(name, "cc")) configs.push_back({"CP+CC", false, true});
  }
  std::printf("%-24s %6s  %-7s %5s %4s %4s %7s  %7s %8s %8s %8s %8s %8s  %5s %4s %6s\n", "mesh", "faces", "constr", "dies", "own", "cust",
              "gain", "field s", "phase I", "phase II", "wall s", "CPU s", "peak MiB", "lv", "dsl", "dsl s");
  int failures = 0;
  for (const auto& m : meshes)
    for (const auto& c : configs) {
      std::fflush(stdout);
      const pid_t pid = fork();
      if (pid == 0) {
        try {
          std::_Exit(run(m, c, settings));
        } catch (const std::exception& e) {
          std::fprintf(stderr, "%s: %s\n", m.c_str(), e.what());
          std::_Exit(2);
        }
      }
      int status = 0;
      waitpid(pid, &status, 0);
      failures += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
  return failures ? 1 : 0;
}
