// Symmetry mode (Section 10.3).
#include "symmetry.h"

#include <cmath>
#include <queue>
#include <set>

#include "facet/core/errors.h"
#include "grower_internal.h"

namespace facet::zome_panel {

using zome::ZVec;

Vec3 symmetry_start(const PolyMesh& surface, const SurfaceProjector& proj, const PanelOptions& o,
                    const Vec3& near) {
  Vec3 n(o.plane_normal[0], o.plane_normal[1], o.plane_normal[2]);
  if (!(n.norm() > 0)) throw InputError("zome panel: the symmetry plane's normal is zero");
  n.normalize();
  const Vec3 x0(o.plane_point[0], o.plane_point[1], o.plane_point[2]);
  auto onto_plane = [&](const Vec3& p) { return Vec3(p - n * n.dot(p - x0)); };
  Vec3 p = near;
  for (int i = 0; i < 50; ++i) p = proj.project(onto_plane(p)).point;
  const double diag = bbox_diagonal(surface);
  if ((onto_plane(p) - p).norm() > 1e-3 * diag)
    throw InputError("zome panel: the symmetry plane does not cut the patch near its centre");
  return onto_plane(p);
}

std::vector<int> mirror_vector_table(const zome::GVec& normal) {
  const zome::ZomeSystem& sys = zome::zome_system();
  const auto nd = zome::to_double(normal);
  Vec3 n(nd[0], nd[1], nd[2]);
  n.normalize();
  std::vector<int> table(zome::kZomeVectorCount, -1);
  for (int v = 0; v < zome::kZomeVectorCount; ++v) {
    const auto d = sys.vector(v).vector.to_double();
    Vec3 w(d[0], d[1], d[2]);
    w -= 2 * n.dot(w) * n;
    for (int u = 0; u < zome::kZomeVectorCount; ++u) {
      const auto e = sys.vector(u).vector.to_double();
      if ((Vec3(e[0], e[1], e[2]) - w).norm() < 1e-9) table[v] = u;
    }
  }
  return table;
}

std::vector<ZVec> mirror_nodes(const zome::ZomeModel& half, const std::vector<int>& mirror,
                               const zome::GVec& normal) {
  const zome::ZomeSystem& sys = zome::zome_system();
  const int n = int(half.nodes.size());
  std::vector<std::vector<std::pair<int, int>>> adj(n);
  for (const auto& s : half.struts) {
    if (s.vector < 0 || mirror[s.vector] < 0)
      throw SolverError("zome panel: a strut without mirror image in the half paneling");
    adj[s.a].push_back({s.b, s.vector});
    adj[s.b].push_back({s.a, zome::ZomeSystem::negated(s.vector)});
  }
  // Any node on Sigma is its own image (a repair may have removed the origin's panels).
  int origin = -1;
  for (int i = 0; i < n && origin < 0; ++i)
    if (zome::dot(half.nodes[i].to_golden(), normal).sign() == 0) origin = i;
  if (origin < 0) throw SolverError("zome panel: the half paneling does not reach the symmetry plane");
  std::vector<ZVec> img(n);
  img[origin] = half.nodes[origin];
  std::vector<char> seen(n, 0);
  std::queue<int> q;
  q.push(origin);
  seen[origin] = 1;
  while (!q.empty()) {
    const int a = q.front();
    q.pop();
    for (const auto& [b, v] : adj[a]) {
      const ZVec w = img[a] + sys.vector(mirror[v]).vector;
      if (!seen[b]) {
        seen[b] = 1;
        img[b] = w;
        q.push(b);
      } else if (img[b] != w) {
        throw SolverError("zome panel: inconsistent mirror images");
      }
    }
  }
  for (int i = 0; i < n; ++i)
    if (!seen[i]) throw SolverError("zome panel: the half paneling is not connected");
  return img;
}

SymmetricGrowth grow_symmetric(const PolyMesh& surface, const SurfaceProjector& proj,
                               const GrowingField& field, zome::Similarity frame,
                               const PanelOptions& o, Progress& progress,
                               const std::function<bool()>& stop) {
  const zome::ZomeSystem& sys = zome::zome_system();
  int plane = -1;
  for (const auto& pl : sys.planes())
    if (pl.type == o.plane_type) {
      plane = pl.index;
      break;
    }
  Vec3 n(o.plane_normal[0], o.plane_normal[1], o.plane_normal[2]);
  n.normalize();
  frame.rotation = zome::NodeOrientation::align_plane(plane, {n[0], n[1], n[2]}).rotation;
  const zome::GVec normal = sys.planes()[plane].normal;
  const std::vector<int> mirror = mirror_vector_table(normal);
  std::vector<char> mirrorable(mirror.size());
  for (std::size_t v = 0; v < mirror.size(); ++v) mirrorable[v] = mirror[v] >= 0;

  SymmetricGrowth out;
  Grower g(surface, proj, field, frame, o);
  g.set_symmetry(normal, mirrorable);
  const int origin = g.node(ZVec());
  // The first strut on Sigma, the rest of the first panel strictly on the growing side.
  auto accept = [&](int sides, const std::array<ZVec, 4>& z, const std::array<int, 4>& edges) {
    for (int k = 0; k < sides; ++k)
      if (!mirrorable[edges[k]]) return false;
    for (int k = 2; k < sides; ++k)
      if (zome::dot(z[k].to_golden(), normal).sign() <= 0) return false;
    return true;
  };
  out.outcome.initial = best_panel_at(g, proj, frame, o, origin, sys.planes()[plane].slots, accept);
  g.start(out.outcome.initial);
  const PlacedPanel initial = out.outcome.initial;
  out.outcome = grow_front(g, o, progress, stop);
  out.outcome.initial = initial;
  // Mirror (exactly) and glue along the chain of symmetry nodes.
  const zome::ZomeModel half = g.model();
  const std::vector<ZVec> img = mirror_nodes(half, mirror, normal);
  zome::ZomeModel& m = out.model;
  m.transform = half.transform;
  m.nodes = half.nodes;
  std::vector<int> twin(half.nodes.size());
  for (std::size_t i = 0; i < half.nodes.size(); ++i) {
    const int side = zome::dot(half.nodes[i].to_golden(), normal).sign();
    if (side == 0) {
      if (img[i] != half.nodes[i]) throw SolverError("zome panel: a symmetry node is not fixed by the mirror");
      twin[i] = int(i);
    } else {
      twin[i] = m.add_node(img[i]);
    }
  }
  std::set<std::pair<int, int>> struts;
  for (const auto& f : half.faces) {
    m.faces.push_back(f);
    std::vector<int> r(f.rbegin(), f.rend());
    for (int& v : r) v = twin[v];
    m.faces.push_back(r);
  }
  for (const auto& f : m.faces)
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int a = f[k], b = f[(k + 1) % f.size()];
      struts.insert({std::min(a, b), std::max(a, b)});
    }
  for (const auto& [a, b] : struts) m.add_strut(a, b);
  return out;
}

}  // namespace facet::zome_panel
