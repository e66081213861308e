// panel_surface (entry point), the Table 10.1 statistics and the result's JSON.
#include "facet/zome_panel/panel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <cstdio>
#include <cstdlib>

#include "facet/core/errors.h"
#include "facet/core/stats.h"
#include "facet/core/surface.h"
#include "grow_internal.h"
#include "grower_internal.h"
#include "symmetry.h"

namespace facet::zome_panel {

namespace {

int nearest_vertex(const PolyMesh& s, const Vec3& p) {
  int best = 0;
  double bd = 1e300;
  for (auto v : s.vertices()) {
    const double d = (to_eigen(s.point(v)) - p).squaredNorm();
    if (d < bd) bd = d, best = v.idx();
  }
  return best;
}

}  // namespace

std::string growth_status(bool stopped, bool time_up, int open_front_nodes, double covered,
                          double min_coverage) {
  if (stopped) return time_up ? "time_limit" : "stopped";
  if (open_front_nodes > 0) return "open_front";
  return covered < min_coverage ? "low_coverage" : "complete";
}

PanelResult panel_surface(const PolyMesh& input, const PanelOptions& options, Progress& progress) {
  validate(options);
  require_disk(input, "input");
  const PolyMesh surface = as_triangles(input);
  const MeshStats ms = compute_mesh_stats(surface);
  PanelOptions o = options;
  if (!(o.b1 > 0)) o.b1 = std::sqrt(ms.area / (0.3 * o.target_faces));
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  progress("field", 0, "projector and harmonic field");
  const SurfaceProjector proj(surface);
  PanelResult r;
  // Start: the user's point projected onto S, else the harmonic centre (Section 10.2).
  Vec3 start;
  if (o.has_start) {
    start = proj.project(Vec3(o.start[0], o.start[1], o.start[2])).point;
    r.start_vertex = nearest_vertex(surface, start);
  } else {
    r.start_vertex = harmonic_center(surface);
    start = to_eigen(surface.point(surface.vertex_handle(r.start_vertex)));
  }
  if (o.mode == Mode::Symmetry) {  // the start on Sigma (Section 10.3, "Initialization")
    start = symmetry_start(surface, proj, o, start);
    r.start_vertex = nearest_vertex(surface, start);
  }
  const GrowingField field = harmonic_field(surface, r.start_vertex);
  r.field_seconds = seconds();
  r.start = {start[0], start[1], start[2]};

  zome::Similarity frame;
  frame.scale = o.b1 / zome::kPhi;
  frame.translation = r.start;
  auto stop = [&] {
    if (o.stop && o.stop->load()) return true;
    return o.time_limit > 0 && seconds() > o.time_limit;
  };
  progress("grow", -1, "advancing front");
  GrowOutcome out;
  zome::ZomeModel model;
  if (o.mode == Mode::Free) {
    Grower g(surface, proj, field, frame, o);
    out.initial = best_panel_at(g, proj, frame, o, g.node(zome::ZVec()), {});
    g.start(out.initial);
    out = [&] {
      GrowOutcome k = grow_front(g, o, progress, stop);
      k.initial = out.initial;
      return k;
    }();
    model = g.model();
  } else {
    SymmetricGrowth sg = grow_symmetric(surface, proj, field, frame, o, progress, stop);
    out = sg.outcome;
    model = std::move(sg.model);
  }
  r.grow_seconds = seconds() - r.field_seconds;
  r.model = std::move(model);
  r.fixes = out.fixes;
  r.open_places = out.open_places;
  r.fills = out.fills;
  r.fill_steps = out.fill_steps;
  r.segment_cases = out.cases;
  const bool time_up = o.time_limit > 0 && seconds() > o.time_limit;
  const zome::ZomeSystem& sys = zome::zome_system();
  for (const auto& f : r.model.faces) {
    std::vector<int> edges;
    for (std::size_t i = 0; i < f.size(); ++i)
      edges.push_back(sys.find(r.model.nodes[f[(i + 1) % f.size()]] - r.model.nodes[f[i]]));
    r.face_panel_type.push_back(sys.panel_type_of(edges));
  }
  progress("stats", -1, "distance and coverage");
  r.stats = panel_stats(r.model, surface);
  r.status = growth_status(out.stopped, time_up, out.open_front_nodes, r.stats.covered_area_fraction,
                           o.min_coverage);
  r.complete = r.status == "complete";
  return r;
}

PanelStats panel_stats(const zome::ZomeModel& m, const PolyMesh& input) {
  const PolyMesh surface = as_triangles(input);
  const zome::ZomeSystem& sys = zome::zome_system();
  PanelStats st;
  st.faces = int(m.faces.size());
  st.nodes = int(m.nodes.size());
  st.struts = int(m.struts.size());
  std::set<int> types;
  for (const auto& f : m.faces) {
    (f.size() == 3 ? st.triangles : st.quads) += 1;
    std::vector<int> edges;
    for (std::size_t i = 0; i < f.size(); ++i)
      edges.push_back(sys.find(m.nodes[f[(i + 1) % f.size()]] - m.nodes[f[i]]));
    types.insert(sys.panel_type_of(edges));
  }
  st.panel_types_used = int(types.size());
  st.quad_triangle_ratio = st.triangles ? double(st.quads) / st.triangles : 0;
  std::array<int, 3> colours{};
  for (const auto& s : m.struts)
    if (s.vector >= 0) colours[int(sys.vector(s.vector).colour)] += 1;
  if (st.struts) {
    st.blue = double(colours[0]) / st.struts;
    st.yellow = double(colours[1]) / st.struts;
    st.red = double(colours[2]) / st.struts;
  }
  if (m.faces.empty()) return st;
  // Distance: the cost function's sample lattice on every panel, projected onto S.
  const SurfaceProjector to_s(surface);
  const double diag = bbox_diagonal(surface);
  double sum = 0, mx = 0;
  long count = 0;
  PolygonSoup zsoup;
  for (const auto& p : m.nodes) {
    const auto w = m.transform.apply(p);
    zsoup.points.emplace_back(w[0], w[1], w[2]);
  }
  for (const auto& f : m.faces) {
    if (f.size() < 3 || f.size() > 4) throw std::logic_error("zome panel: face of size " + std::to_string(f.size()));
    zsoup.faces.push_back(f);
    std::array<Vec3, 4> c;
    for (std::size_t k = 0; k < f.size(); ++k) c[k] = zsoup.points[f[k]];
    for (int i = 0; i <= 3; ++i)
      for (int j = 0; j <= 3; ++j) {
        Vec3 q;
        if (f.size() == 3) {
          if (i + j > 3) continue;
          q = (double(i) * c[0] + double(j) * c[1] + double(3 - i - j) * c[2]) / 3.0;
        } else {
          const double u = i / 3.0, v = j / 3.0;
          q = (1 - u) * (1 - v) * c[0] + u * (1 - v) * c[1] + u * v * c[2] + (1 - u) * v * c[3];
        }
        const double d = to_s.project(q).distance;
        sum += d * d;
        mx = std::max(mx, d);
        ++count;
      }
  }
  st.rms_distance = std::sqrt(sum / count) / diag;
  st.max_distance = mx / diag;
  // Coverage: a face of S is covered when the closest point of Z to its centroid is not on the
  // boundary of Z (it lies in a panel or on an interior strut or node of Z: S runs under Z) and
  // lies within half the longest strut (0.5 b2) of it: parts of S far from Z (another sheet of
  // a strongly curved S under a partial Z, the back of a finger) are not under Z.
  PolyMesh zmesh;
  try {
    zmesh = build_polymesh(zsoup, "zome mesh");
  } catch (const InputError& e) {  // a result that is no manifold is a failure of the growing
    throw SolverError(std::string("zome panel: the paneling is not a manifold: ") + e.what());
  }
  const SurfaceProjector to_z(zmesh);
  auto on_boundary = [&](const SurfaceProjector::Hit& hit) {
    for (auto h : zmesh.fh_range(zmesh.face_handle(hit.face))) {
      if (!zmesh.is_boundary(zmesh.opposite_halfedge_handle(h))) continue;
      const Vec3 a = to_eigen(zmesh.point(zmesh.from_vertex_handle(h)));
      const Vec3 b = to_eigen(zmesh.point(zmesh.to_vertex_handle(h)));
      const double t = std::clamp((hit.point - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      if ((a + t * (b - a) - hit.point).norm() <= 1e-9 * diag) return true;
    }
    return false;
  };
  const double max_gap = 0.5 * zome::kPhi * zome::kPhi * m.transform.scale;  // 0.5 b2, world
  double covered = 0, total = 0;
  for (auto f : surface.faces()) {
    const auto c = face_corners(surface, f);
    const Vec3 g = (c[0] + c[1] + c[2]) / 3.0;
    const double area = 0.5 * (c[1] - c[0]).cross(c[2] - c[0]).norm();
    total += area;
    const SurfaceProjector::Hit hit = to_z.project(g);
    if (hit.distance <= max_gap && !on_boundary(hit)) covered += area;
  }
  st.covered_area_fraction = total > 0 ? covered / total : 0;
  return st;
}

json PanelResult::to_json() const {
  json j;
  j["status"] = status;
  j["complete"] = complete;
  j["table_10_1"] = {{"faces", stats.faces},
                     {"quad_triangle_ratio", stats.quad_triangle_ratio},
                     {"percent_red", 100 * stats.red},
                     {"percent_blue", 100 * stats.blue},
                     {"percent_yellow", 100 * stats.yellow},
                     {"seconds", field_seconds + grow_seconds},
                     {"fixes", fixes}};
  j["panels"] = {{"triangles", stats.triangles},
                 {"quads", stats.quads},
                 {"panel_types_used", stats.panel_types_used}};
  j["nodes"] = stats.nodes;
  j["struts"] = stats.struts;
  j["distance"] = {{"rms_relative_to_diagonal", stats.rms_distance},
                   {"max_relative_to_diagonal", stats.max_distance}};
  j["covered_area_fraction"] = stats.covered_area_fraction;
  j["growing"] = {{"fills", fills},
                  {"fill_steps", fill_steps},
                  {"segment_cases", segment_cases},
                  {"fixes", fixes},
                  {"open_places", open_places},
                  {"start", start},
                  {"start_vertex", start_vertex}};
  j["timings"] = {{"field", field_seconds}, {"grow", grow_seconds}};
  return j;
}

}  // namespace facet::zome_panel
