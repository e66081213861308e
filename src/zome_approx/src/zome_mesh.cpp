// The working Zome mesh (see zome_mesh.h).
#include "facet/zome_approx/zome_mesh.h"

#include <algorithm>
#include <cmath>

#include "facet/core/errors.h"

namespace facet::zome_approx {
namespace {
constexpr double kGridCell = 3.0;  // b0 units; struts are at most b2 = 2.618 long
std::uint64_t cell_key(int i, int j, int k) {
  return (std::uint64_t(std::uint32_t(i + (1 << 20))) << 42) ^
         (std::uint64_t(std::uint32_t(j + (1 << 20))) << 21) ^ std::uint64_t(std::uint32_t(k + (1 << 20)));
}
}  // namespace

void ZomeMesh::grid_update(int f, bool insert) {
  const ZFace& F = faces[f];
  Vec3 lo = nodes[F.v[0]].p, hi = lo;
  for (int k = 1; k < F.n; ++k) {
    lo = lo.cwiseMin(nodes[F.v[k]].p);
    hi = hi.cwiseMax(nodes[F.v[k]].p);
  }
  const int i0 = int(std::floor(lo[0] / kGridCell)), i1 = int(std::floor(hi[0] / kGridCell));
  const int j0 = int(std::floor(lo[1] / kGridCell)), j1 = int(std::floor(hi[1] / kGridCell));
  const int k0 = int(std::floor(lo[2] / kGridCell)), k1 = int(std::floor(hi[2] / kGridCell));
  for (int k = k0; k <= k1; ++k)
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        auto& cell = grid_[cell_key(i, j, k)];
        if (insert) cell.push_back(f);
        else cell.erase(std::remove(cell.begin(), cell.end(), f), cell.end());
      }
}

void ZomeMesh::faces_near(const Vec3& lo, const Vec3& hi, std::vector<int>* out) const {
  out->clear();
  const int i0 = int(std::floor(lo[0] / kGridCell)), i1 = int(std::floor(hi[0] / kGridCell));
  const int j0 = int(std::floor(lo[1] / kGridCell)), j1 = int(std::floor(hi[1] / kGridCell));
  const int k0 = int(std::floor(lo[2] / kGridCell)), k1 = int(std::floor(hi[2] / kGridCell));
  for (int k = k0; k <= k1; ++k)
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        auto it = grid_.find(cell_key(i, j, k));
        if (it == grid_.end()) continue;
        for (int f : it->second)
          if (std::find(out->begin(), out->end(), f) == out->end()) out->push_back(f);
      }
}

ZomeMesh ZomeMesh::from_model(const zome::ZomeModel& model) {
  ZomeMesh m;
  m.reserve(model.nodes.size() * 4 + 64, model.faces.size() * 4 + 64);
  for (const ZVec& z : model.nodes) {
    if (m.node_at(z) >= 0) throw InputError("initial model: coincident nodes");
    m.add_node(z);
  }
  for (const auto& F : model.faces) {
    if (F.size() != 3 && F.size() != 4)
      throw InputError("initial model: faces must be triangles or quads");
    for (std::size_t i = 0; i < F.size(); ++i)
      if (m.face_of(F[i], F[(i + 1) % F.size()]) >= 0)
        throw InputError("initial model: a directed edge is used by two faces");
    m.add_face(F.data(), int(F.size()));
  }
  return m;
}

zome::ZomeModel ZomeMesh::to_model(const zome::Similarity& transform) const {
  zome::ZomeModel out;
  out.transform = transform;
  std::vector<int> id(nodes.size(), -1);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].alive) id[i] = out.add_node(nodes[i].z);
  for (const ZFace& f : faces) {
    if (!f.alive) continue;
    std::vector<int> loop;
    for (int k = 0; k < f.n; ++k) loop.push_back(id[f.v[k]]);
    out.faces.push_back(loop);
    for (int k = 0; k < f.n; ++k) {
      const int a = f.v[k], b = f.v[(k + 1) % f.n];
      if (a < b) out.add_strut(id[a], id[b]);
    }
  }
  return out;
}

namespace {

/// A slot for a new element: the last freed one, else a new one at the end.
template <class T>
int allocate(std::vector<T>& elements, std::vector<int>& free_list) {
  if (free_list.empty()) {
    elements.emplace_back();
    return int(elements.size()) - 1;
  }
  const int id = free_list.back();
  free_list.pop_back();
  return id;
}

}  // namespace

void ZomeMesh::reserve(std::size_t nodes_cap, std::size_t faces_cap) {
  nodes.reserve(nodes_cap);
  faces.reserve(faces_cap);
  halfedge_.reserve(faces_cap * 4);
  position_.reserve(nodes_cap);
}

int ZomeMesh::add_node(const ZVec& z) {
  const int id = allocate(nodes, free_nodes_);
  ZNode& n = nodes[id];
  n.z = z;
  const auto d = z.to_double();
  n.p = Vec3(d[0], d[1], d[2]);
  n.alive = true;
  n.faces.clear();
  position_[z] = id;
  ++alive_nodes_;
  return id;
}

void ZomeMesh::remove_node(int id) {
  ZNode& n = nodes[id];
  auto it = position_.find(n.z);
  if (it != position_.end() && it->second == id) position_.erase(it);
  n.alive = false;
  n.faces.clear();
  free_nodes_.push_back(id);
  --alive_nodes_;
}

int ZomeMesh::add_face(const int* v, int count) {
  const int id = allocate(faces, free_faces_);
  ZFace& f = faces[id];
  f.n = count;
  f.alive = true;
  f.v = {-1, -1, -1, -1};
  for (int k = 0; k < count; ++k) f.v[k] = v[k];
  for (int k = 0; k < count; ++k) {
    halfedge_[halfedge_key(v[k], v[(k + 1) % count])] = id;
    nodes[v[k]].faces.push_back(id);
  }
  ++alive_faces_;
  grid_update(id, true);
  return id;
}

void ZomeMesh::remove_face(int id) {
  grid_update(id, false);
  ZFace& f = faces[id];
  for (int k = 0; k < f.n; ++k) {
    const int a = f.v[k], b = f.v[(k + 1) % f.n];
    auto it = halfedge_.find(halfedge_key(a, b));
    if (it != halfedge_.end() && it->second == id) halfedge_.erase(it);
    auto& nf = nodes[a].faces;
    nf.erase(std::remove(nf.begin(), nf.end(), id), nf.end());
  }
  f.alive = false;
  free_faces_.push_back(id);
  --alive_faces_;
}

std::vector<int> ZomeMesh::apply(const Change& change) {
  for (int f : change.removed_faces) remove_face(f);
  for (int n : change.removed_nodes) remove_node(n);
  std::vector<int> ids;
  for (const ZVec& z : change.new_nodes) ids.push_back(add_node(z));
  for (const Change::Face& F : change.new_faces) {
    int v[4];
    for (int k = 0; k < F.n; ++k) v[k] = F.v[k] >= 0 ? F.v[k] : ids[-1 - F.v[k]];
    add_face(v, F.n);
  }
  return ids;
}

int ZomeMesh::face_of(int a, int b) const {
  auto it = halfedge_.find(halfedge_key(a, b));
  return it == halfedge_.end() ? -1 : it->second;
}

int ZomeMesh::node_at(const ZVec& z) const {
  auto it = position_.find(z);
  return it == position_.end() ? -1 : it->second;
}

int ZomeMesh::strut_count() const { return int(halfedge_.size() / 2); }

std::vector<int> ZomeMesh::neighbors(int n) const {
  std::vector<int> out;
  for (int f : nodes[n].faces) {
    const ZFace& F = faces[f];
    for (int k = 0; k < F.n; ++k)
      if (F.v[k] == n) {
        const int a = F.v[(k + 1) % F.n];
        if (std::find(out.begin(), out.end(), a) == out.end()) out.push_back(a);
        const int b = F.v[(k + F.n - 1) % F.n];
        if (std::find(out.begin(), out.end(), b) == out.end()) out.push_back(b);
      }
  }
  return out;
}

int ZomeMesh::corner(int f, int n) const {
  const ZFace& F = faces[f];
  for (int k = 0; k < F.n; ++k)
    if (F.v[k] == n) return k;
  return -1;
}

}  // namespace facet::zome_approx
