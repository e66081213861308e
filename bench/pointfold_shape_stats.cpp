// Triangle shape statistics of designs whose point-folding gains differ (docs/pointfold.md,
// "Gains below Table 7.1"): spread of the interior angles, minimum angles, edge-length spread,
// distinct shapes (sorted angle triples within 2 degrees, max-norm, greedy) and the angle between
// the normals of edge neighbours.
//
//   facet_bench_pointfold_shape_stats [MESH...]   (default: the Table 7.1-style arch meshes)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "facet/core/io.h"

using namespace facet;
namespace fs = std::filesystem;

namespace {

struct MeanSd {
  double mean = 0, sd = 0;
};
MeanSd mean_sd(const std::vector<double>& xs) {
  MeanSd r;
  for (double x : xs) r.mean += x;
  r.mean /= static_cast<double>(xs.size());
  for (double x : xs) r.sd += (x - r.mean) * (x - r.mean);
  r.sd = std::sqrt(r.sd / static_cast<double>(xs.size()));
  return r;
}

double degrees_between(const Vec3& u, const Vec3& v) {
  return std::acos(std::clamp(u.normalized().dot(v.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

void report(const fs::path& file) {
  const PolyMesh mesh = read_mesh(file);
  std::vector<double> angles, minima, edges, dihedral;
  std::vector<std::array<double, 3>> shapes;
  std::vector<Vec3> normals(mesh.n_faces(), Vec3::Zero());
  for (auto f : mesh.faces()) {
    std::vector<Vec3> c;
    for (auto v : mesh.fv_range(f)) c.push_back(to_eigen(mesh.point(v)));
    if (c.size() != 3) continue;
    std::array<double, 3> a{};
    for (int k = 0; k < 3; ++k) {
      const Vec3 &p0 = c[k], &p1 = c[(k + 1) % 3], &p2 = c[(k + 2) % 3];
      a[k] = degrees_between(p1 - p0, p2 - p0);
      edges.push_back((p1 - p2).norm());
    }
    angles.insert(angles.end(), a.begin(), a.end());
    std::sort(a.begin(), a.end());
    minima.push_back(a[0]);
    shapes.push_back(a);
    normals[f.idx()] = (c[1] - c[0]).cross(c[2] - c[0]);
  }
  std::sort(shapes.begin(), shapes.end());
  std::vector<std::array<double, 3>> reps;  // greedy clusters; the last 400 suffice in sorted order
  for (const auto& t : shapes) {
    bool near = false;
    for (std::size_t r = reps.size() > 400 ? reps.size() - 400 : 0; r < reps.size() && !near; ++r)
      near = std::max({std::abs(t[0] - reps[r][0]), std::abs(t[1] - reps[r][1]), std::abs(t[2] - reps[r][2])}) <= 2.0;
    if (!near) reps.push_back(t);
  }
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const auto f0 = mesh.face_handle(mesh.halfedge_handle(e, 0)), f1 = mesh.face_handle(mesh.halfedge_handle(e, 1));
    dihedral.push_back(degrees_between(normals[f0.idx()], normals[f1.idx()]));
  }
  const auto a = mean_sd(angles), m = mean_sd(minima), l = mean_sd(edges), d = mean_sd(dihedral);
  const double slivers = static_cast<double>(std::count_if(minima.begin(), minima.end(), [](double x) { return x < 30; })) /
                         static_cast<double>(minima.size());
  const auto [lo, hi] = std::minmax_element(edges.begin(), edges.end());
  std::printf("| %s | %zu | %.1f | %.1f | %.1f | %.1f%% | %.3f | %.2f | %zu (%.2f) | %.1f | %.1f |\n",
              file.filename().string().c_str(), shapes.size(), a.sd, m.mean, m.sd, 100 * slivers, l.sd / l.mean,
              *hi / *lo, reps.size(), static_cast<double>(reps.size()) / static_cast<double>(shapes.size()), d.mean, d.sd);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) files.emplace_back(argv[i]);
  if (files.empty())
    for (const char* f : {"arch/dos_tri_dome.obj", "arch/rgs_Taut.ply", "arch/gdl_CreaseShell.ply",
                          "arch/gdl_BoonieBraced.ply", "arch/gdl_BoonieChaotic.ply"})
      if (fs::exists(fs::path(FACET_DEFAULT_DATA_DIR) / f)) files.push_back(fs::path(FACET_DEFAULT_DATA_DIR) / f);
  std::printf("| mesh | triangles | angle sd (deg) | min angle mean | min angle sd | min angle < 30 deg | edge CV | "
              "edge max/min | shapes within 2 deg (per face) | normal angle mean | normal angle sd |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  try {
    for (const auto& f : files) report(f);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
