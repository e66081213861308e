// Energy against time of `zome approx` (Chapter 9) on bunny, elk and fertility_10k for 1 and 2
// threads, and the dissertation's own bunny (../shared/data/zome/bunny_zimmer2014.vef) measured
// the same way after a best similarity fit to closed/bunny.obj. Prints JSON.
// Usage: facet_bench_zome_approx [seconds per run = 300] [mesh names, default bunny elk fertility_10k]
//        facet_bench_zome_approx measure MESH MODEL...  (strut distances of given models, as stored
//        and after the best similarity fit)
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "facet/core/io.h"
#include "facet/core/surface.h"
#include "facet/zome/io.h"
#include "facet/zome_approx/approx.h"

using namespace facet;
using namespace facet::zome_approx;

namespace {

std::filesystem::path data(const std::string& rel) {
  const char* env = std::getenv("FACET_DATA_DIR");
  return std::filesystem::path(env ? env : FACET_DEFAULT_DATA_DIR) / rel;
}

struct Scene {
  const char* name;
  const char* file;
  int nodes;
};

/// Best similarity (s, R, t) taking the model's nodes onto the surface: ICP with Umeyama's
/// closed form, from 24 axis-aligned starting rotations (centroids and bounding-box diagonals
/// matched), keeping the lowest RMS.
zome::Similarity fit(const zome::ZomeModel& m, const PolyMesh& surface) {
  const SurfaceProjector proj(surface);
  std::vector<Vec3> x;
  for (const auto& n : m.nodes) {
    const auto d = n.to_double();
    x.emplace_back(d[0], d[1], d[2]);
  }
  Vec3 lo = x[0], hi = x[0];
  for (const Vec3& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  Vec3 slo = Vec3::Constant(1e300), shi = -slo;
  Vec3 sc = Vec3::Zero();
  for (auto v : surface.vertices()) {
    const Vec3 p = to_eigen(surface.point(v));
    slo = slo.cwiseMin(p), shi = shi.cwiseMax(p), sc += p;
  }
  sc /= double(surface.n_vertices());
  Vec3 xc = Vec3::Zero();
  for (const Vec3& p : x) xc += p;
  xc /= double(x.size());
  const double s0 = (shi - slo).norm() / (hi - lo).norm();
  double best_rms = 1e300;
  zome::Similarity best;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int p = 0; p < 6; ++p)
    for (int sg = 0; sg < 8; ++sg) {
      Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) R(i, perms[p][i]) = (sg >> i & 1) ? -1 : 1;
      if (R.determinant() < 0) continue;
      double s = s0;
      Vec3 t = sc - s * R * xc;
      double rms = 0;
      for (int it = 0; it < 60; ++it) {
        std::vector<Vec3> y(x.size());
        Vec3 mx = Vec3::Zero(), my = Vec3::Zero();
        rms = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
          const auto h = proj.project(s * R * x[i] + t);
          y[i] = h.point;
          rms += h.distance * h.distance;
          mx += x[i], my += y[i];
        }
        rms = std::sqrt(rms / double(x.size()));
        mx /= double(x.size()), my /= double(x.size());
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        double vx = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
          S += (y[i] - my) * (x[i] - mx).transpose();
          vx += (x[i] - mx).squaredNorm();
        }
        Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
        if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
        R = svd.matrixU() * D * svd.matrixV().transpose();
        s = (svd.singularValues().asDiagonal() * D).trace() / vx;
        t = my - s * R * mx;
      }
      if (rms < best_rms) {
        best_rms = rms;
        best.scale = s;
        for (int i = 0; i < 3; ++i) {
          best.translation[i] = t[i];
          for (int j = 0; j < 3; ++j) best.rotation[3 * i + j] = R(i, j);
        }
      }
    }
  return best;
}

/// Strut-sample distances of each model to `mesh`: with its own transform and after fit().
int measure(int argc, char** argv) {
  const PolyMesh mesh = read_mesh(argv[2]);
  std::printf("[\n");
  for (int a = 3; a < argc; ++a) {
    zome::ZomeModel m = zome::read_model(argv[a]);
    const DistanceReport own = model_distance(m, mesh, 5, false);
    m.transform = fit(m, mesh);
    const DistanceReport fitted = model_distance(m, mesh, 5, false);
    std::printf("%s {\"model\": \"%s\", \"nodes\": %zu, \"struts\": %zu, \"strut_rms\": %.5f,"
                " \"strut_max\": %.5f, \"fitted_strut_rms\": %.5f, \"fitted_strut_max\": %.5f,"
                " \"fitted_b0\": %.6g}\n",
                a > 3 ? "," : "", argv[a], m.nodes.size(), m.struts.size(), own.rms, own.max, fitted.rms,
                fitted.max, m.transform.scale);
  }
  std::printf("]\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 3 && argv[1] == std::string("measure")) return measure(argc, argv);
  const double seconds = argc > 1 ? std::atof(argv[1]) : 300;
  std::vector<Scene> scenes = {{"bunny", "closed/bunny.obj", 392},
                               {"elk", "closed/elk.off", 400},
                               {"fertility_10k", "closed/fertility_10k.off", 0}};
  if (argc > 2) {
    std::vector<Scene> chosen;
    for (int a = 2; a < argc; ++a)
      for (const Scene& s : scenes)
        if (argv[a] == std::string(s.name)) chosen.push_back(s);
    scenes = chosen;
  }
  std::printf("{\"seconds_per_run\": %g, \"runs\": [\n", seconds);
  bool first = true;
  for (const Scene& sc : scenes) {
    const auto path = data(sc.file);
    if (!std::filesystem::exists(path)) continue;
    const PolyMesh mesh = read_mesh(path);
    // "dissertation": Section 9.6's w_d and T_min (kDissertationPreset); "close" (bunny): the
    // defaults (kClosePreset) with N_target 384 (docs/zome_approx.md).
    for (int run = 0; run < 4; ++run) {
      const bool close = run >= 2;
      const int threads = 1 + run % 2;
      if (close && std::string(sc.name) != "bunny") continue;
      ApproxOptions o;
      o.nodes = sc.nodes;
      if (!sc.nodes) o.b1 = 11.78;  // fertility: a scale whose voxelization keeps genus 4
      o.anneal.threads = threads;
      o.anneal.seed = 1;
      o.anneal.time_limit = seconds;
      const Preset& preset = close ? kClosePreset : kDissertationPreset;
      o.weights.w_distance = preset.w_distance;
      o.anneal.t_min = preset.t_min;
      if (close) o.weights.n_target = 384;
      const std::clock_t cpu0 = std::clock();
      const auto wall0 = std::chrono::steady_clock::now();
      const ApproxResult r = approximate(mesh, o, Progress::none());
      const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      // Annealing rates: proposals per second of the annealing's wall clock and per CPU second
      // of the whole run (process CPU of all threads; initialization and verification included).
      const DistanceReport struts = model_distance(r.model, mesh, 5, false);
      std::printf("%s {\"mesh\": \"%s\", \"settings\": \"%s\", \"threads\": %d, \"cpu_seconds\": %.1f,"
                  " \"wall_seconds\": %.1f, \"anneal_wall_seconds\": %.1f, \"proposals_per_cpu_second\": %.0f,"
                  " \"proposals_per_anneal_second\": %.0f,"
                  " \"b1\": %.6g, \"nodes0\": %zu, \"nodes\": %zu,"
                  " \"struts\": %zu, \"status\": \"%s\", \"proposals\": %llu, \"accepted\": %llu,"
                  " \"E0\": %.6g, \"E\": %.6g, \"rms\": %.5f, \"max\": %.5f, \"strut_rms\": %.5f,"
                  " \"strut_max\": %.5f, \"intersections\": %d, \"genus\": %d,\n   \"series\": [",
                  first ? "" : ",", sc.name, close ? "close" : "dissertation", threads, cpu, wall, r.seconds_anneal,
                  double(r.anneal.proposals) / std::max(cpu, 1e-9),
                  double(r.anneal.proposals) / std::max(r.seconds_anneal, 1e-9), r.b1, r.initial.nodes.size(), r.model.nodes.size(),
                  r.model.struts.size(), r.anneal.status.c_str(), (unsigned long long)r.anneal.proposals,
                  (unsigned long long)r.anneal.accepted, r.anneal.start.total, r.anneal.end.total,
                  r.distance_final.rms, r.distance_final.max, struts.rms, struts.max,
                  r.intersections.face_pairs, r.output_genus);
      first = false;
      const std::size_t step = std::max<std::size_t>(1, r.anneal.series.size() / 40);
      for (std::size_t i = 0; i < r.anneal.series.size(); i += step)
        std::printf("%s[%.2f, %.5g]", i ? ", " : "", r.anneal.series[i].seconds, r.anneal.series[i].energy.total);
      std::printf("]}\n");
      std::fflush(stdout);
    }
  }
  // The dissertation's bunny, fitted to closed/bunny.obj, struts sampled as above.
  const auto vef = data("zome/bunny_zimmer2014.vef");
  const auto bunny = data("closed/bunny.obj");
  if (std::filesystem::exists(vef) && std::filesystem::exists(bunny)) {
    zome::ZomeModel m = zome::read_model(vef);
    const PolyMesh mesh = read_mesh(bunny);
    m.transform = fit(m, mesh);
    const DistanceReport d = model_distance(m, mesh, 5, false);
    std::printf("%s {\"mesh\": \"bunny_zimmer2014.vef\", \"nodes\": %zu, \"struts\": %zu,"
                " \"strut_rms\": %.5f, \"strut_max\": %.5f}\n",
                first ? "" : ",", m.nodes.size(), m.struts.size(), d.rms, d.max);
  }
  std::printf("]}\n");
  return 0;
}
