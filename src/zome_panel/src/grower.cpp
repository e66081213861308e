// The grown Zome mesh Z: nodes, panels, front, costs, commit and deadlock repair
// (Section 10.2). OptFill itself is in optfill.cpp.
#include "grower_internal.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "facet/core/errors.h"

namespace facet::zome_panel {

using zome::ZVec;

std::size_t Grower::CostKeyHash::operator()(const CostKey& k) const {
  std::size_t h = 0;
  for (int x : k.n) h = h * 1000003u ^ std::size_t(std::uint32_t(x));
  return h;
}

Grower::Grower(const PolyMesh& surface, const SurfaceProjector& projector,
               const GrowingField& field, const zome::Similarity& frame,
               const PanelOptions& options)
    : surface_(surface), projector_(projector), field_(field), frame_(frame), options_(options) {}

Grower::~Grower() = default;

int Grower::node(const ZVec& z) {
  auto it = node_index_.find(z);
  if (it != node_index_.end()) return it->second;
  Node n;
  n.z = z;
  const auto w = frame_.apply(z);
  n.w = Vec3(w[0], w[1], w[2]);
  const auto hit = projector_.project(n.w);
  n.normal = hit.normal;
  n.hit = hit;
  n.G = field_.at(surface_, hit.face, hit.point);
  n.outside = n.G >= 1 - 1e-7;
  n.dist = hit.distance;
  if (symmetric_) n.side = zome::dot(z.to_golden(), plane_normal_).sign();
  nodes_.push_back(n);
  const int id = int(nodes_.size()) - 1;
  node_index_.emplace(z, id);
  return id;
}

const ZVec& Grower::position(int v) const { return nodes_[v].z; }
double Grower::arrival_time(int v) const { return nodes_[v].G; }
bool Grower::outside(int v) const { return nodes_[v].outside; }

Grower::CostKey Grower::loop_key(int sides, const std::array<int, 4>& ids) {
  // The loop rotated to start at its smallest id (the orientation is part of the panel).
  CostKey key{{-1, -1, -1, -1}};
  int m = 0;
  for (int i = 1; i < sides; ++i)
    if (ids[i] < ids[m]) m = i;
  for (int i = 0; i < sides; ++i) key.n[i] = ids[(m + i) % sides];
  return key;
}

void Grower::forbid(const PlacedPanel& p) { forbidden_.insert(loop_key(p.sides, p.nodes)); }

std::vector<PlacedPanel> Grower::panels_around(const std::vector<int>& around, int rings) const {
  std::unordered_set<int> nodes(around.begin(), around.end());
  std::vector<char> in(faces_.size(), 0);
  for (int ring = 0; ring <= rings; ++ring) {
    std::vector<int> added;
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      if (!faces_[f].alive || in[f]) continue;
      const PlacedPanel& p = faces_[f].panel;
      for (int i = 0; i < p.sides; ++i)
        if (nodes.count(p.nodes[i])) {
          in[f] = 1;
          added.push_back(int(f));
          break;
        }
    }
    for (int f : added)
      for (int i = 0; i < faces_[f].panel.sides; ++i) nodes.insert(faces_[f].panel.nodes[i]);
  }
  std::vector<PlacedPanel> out;
  for (std::size_t f = 0; f < faces_.size(); ++f)
    if (in[f]) out.push_back(faces_[f].panel);
  return out;
}

double Grower::cost(int sides, const std::array<int, 4>& ids) {
  const CostKey key = loop_key(sides, ids);
  auto it = cost_cache_.find(key);
  if (it != cost_cache_.end()) return it->second;
  std::array<Vec3, 4> c;
  std::array<SurfaceProjector::Hit, 4> hits;
  for (int i = 0; i < sides; ++i) c[i] = nodes_[ids[i]].w, hits[i] = nodes_[ids[i]].hit;
  std::array<EdgeHits, 4> edge;
  for (int k = 0; k < sides; ++k) edge[k] = edge_hits(ids[k], ids[(k + 1) % sides]);
  const double v = panel_cost(projector_, sides, c, frame_.scale, options_.alpha, hits, edge);
  cost_cache_.emplace(key, v);
  return v;
}

EdgeHits Grower::edge_hits(int a, int b) {
  // Cached for the edge from its smaller node id; the samples' positions do not depend on
  // the direction (edge_sample), so the hits of b -> a are those of a -> b swapped.
  const bool flip = b < a;
  const int lo = flip ? b : a, hi = flip ? a : b;
  auto it = edge_samples_.find(edge_key(lo, hi));
  if (it == edge_samples_.end()) {
    const Node& l = nodes_[lo];
    const Node& h = nodes_[hi];
    it = edge_samples_.emplace(edge_key(lo, hi), edge_sample_hits(projector_, l.w, h.w, l.hit, h.hit)).first;
  }
  return flip ? EdgeHits{it->second[1], it->second[0]} : it->second;
}

namespace {

Vec3 panel_normal(int sides, const std::array<Vec3, 4>& c) {
  Vec3 n = (c[1] - c[0]).cross(c[2] - c[0]);
  if (sides == 4) n = (c[2] - c[0]).cross(c[3] - c[1]);
  return n.normalized();
}

/// (1 - alpha) E_close + alpha E_orient from the sums over `count` samples.
double combine_cost(double close, double orient, int count, double b0, double alpha) {
  const double e_close = close / (count * b0 * b0);
  const double e_orient = orient / (4.0 * count);
  return (1 - alpha) * e_close + alpha * e_orient;
}

}  // namespace

double panel_cost_lower_bound(int sides, const std::array<Vec3, 4>& c, double b0, double alpha,
                              const std::array<SurfaceProjector::Hit, 4>& corner_hits,
                              const std::array<const EdgeHits*, 4>& edge) {
  const Vec3 n = panel_normal(sides, c);
  double close = 0, orient = 0;
  for (int k = 0; k < sides; ++k) {
    close += (corner_hits[k].point - c[k]).squaredNorm();
    orient += (corner_hits[k].normal - n).squaredNorm();
  }
  for (int k = 0; k < sides; ++k) {
    if (!edge[k]) continue;
    const Vec3& a = c[k];
    const Vec3& b = c[(k + 1) % sides];
    close += ((*edge[k])[0].point - edge_sample(a, b)).squaredNorm() +
             ((*edge[k])[1].point - edge_sample(b, a)).squaredNorm();
    orient += ((*edge[k])[0].normal - n).squaredNorm() + ((*edge[k])[1].normal - n).squaredNorm();
  }
  return combine_cost(close, orient, sides == 3 ? 10 : 16, b0, alpha);
}

EdgeHits edge_sample_hits(const SurfaceProjector& proj, const Vec3& a, const Vec3& b,
                          const SurfaceProjector::Hit& ha, const SurfaceProjector::Hit& hb) {
  return {proj.project(edge_sample(a, b), ha), proj.project(edge_sample(b, a), hb)};
}

double panel_cost(const SurfaceProjector& proj, int sides, const std::array<Vec3, 4>& c,
                  double b0, double alpha, const std::array<SurfaceProjector::Hit, 4>& corner,
                  const std::array<EdgeHits, 4>& edge) {
  // Regular samples: the order-3 barycentric lattice of a triangle (10 points), the 4 x 4
  // bilinear lattice of a quad (16 points): the corners, two samples inside each edge (the
  // edge's, shared by the panels on it), the rest inside.
  const Vec3 n = panel_normal(sides, c);
  double close = 0, orient = 0;
  auto add = [&](const Vec3& p, const SurfaceProjector::Hit& hit) {
    close += (hit.point - p).squaredNorm();
    orient += (hit.normal - n).squaredNorm();
  };
  for (int k = 0; k < sides; ++k) add(c[k], corner[k]);
  for (int k = 0; k < sides; ++k) {
    const Vec3& a = c[k];
    const Vec3& b = c[(k + 1) % sides];
    add(edge_sample(a, b), edge[k][0]);
    add(edge_sample(b, a), edge[k][1]);
  }
  if (sides == 3) {
    add((c[0] + c[1] + c[2]) / 3.0, proj.project((c[0] + c[1] + c[2]) / 3.0, edge[0][0]));
  } else {
    // (u, v) in {1/3, 2/3}^2, each searched from the edge sample next to it.
    for (int i = 1; i <= 2; ++i)
      for (int j = 1; j <= 2; ++j) {
        const double u = i / 3.0, v = j / 3.0;
        const Vec3 p = (1 - u) * (1 - v) * c[0] + u * (1 - v) * c[1] + u * v * c[2] + (1 - u) * v * c[3];
        const SurfaceProjector::Hit& hint = j == 1 ? edge[0][i - 1] : edge[2][2 - i];
        add(p, proj.project(p, hint));
      }
  }
  return combine_cost(close, orient, sides == 3 ? 10 : 16, b0, alpha);
}

double panel_cost(const SurfaceProjector& proj, int sides, const std::array<Vec3, 4>& c,
                  double b0, double alpha) {
  std::array<SurfaceProjector::Hit, 4> corner;
  for (int k = 0; k < sides; ++k) corner[k] = proj.project(c[k]);
  std::array<EdgeHits, 4> edge;
  for (int k = 0; k < sides; ++k)
    edge[k] = edge_sample_hits(proj, c[k], c[(k + 1) % sides], corner[k], corner[(k + 1) % sides]);
  return panel_cost(proj, sides, c, b0, alpha, corner, edge);
}

double Grower::front_angle(int prev, int v, int next) const {
  const Vec3& n = nodes_[v].normal;
  Vec3 a = nodes_[prev].w - nodes_[v].w, b = nodes_[next].w - nodes_[v].w;
  a -= n * n.dot(a);
  b -= n * n.dot(b);
  double t = std::atan2(a.cross(b).dot(n), a.dot(b)) * 180 / M_PI;
  if (t < 0) t += 360;
  return t;
}

double Grower::front_angle(std::size_t i) const {
  const std::size_t m = front_.size();
  return front_angle(front_[(i + m - 1) % m], front_[i], front_[(i + 1) % m]);
}

void Grower::set_symmetry(const zome::GVec& normal, const std::vector<char>& mirrorable) {
  if (!nodes_.empty()) throw std::logic_error("zome panel: set_symmetry() after nodes exist");
  symmetric_ = true;
  plane_normal_ = normal;
  const auto n = zome::to_double(normal);
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  plane_unit_ = {n[0] / len, n[1] / len, n[2] / len};
  mirrorable_ = mirrorable;
}

bool Grower::on_plane(int v) const { return symmetric_ && nodes_[v].side == 0; }

bool Grower::finished(std::size_t i) const {
  const int v = front_[i];
  if (nodes_[v].outside) return true;
  if (!on_plane(v)) return false;
  const std::size_t m = front_.size();
  return on_plane(front_[(i + m - 1) % m]) && on_plane(front_[(i + 1) % m]);
}

bool Grower::symmetry_ok(const PlacedPanel& p) const {
  if (!symmetric_) return true;
  int on = 0;
  for (int k = 0; k < p.sides; ++k) {
    const Node& n = nodes_[p.nodes[k]];
    if (n.side < 0) return false;
    on += n.side == 0;
  }
  if (on > 2) return false;  // a panel in Sigma itself would be mirrored onto itself
  const zome::ZomeSystem& sys = zome::zome_system();
  for (int k = 0; k < p.sides; ++k) {
    const int a = p.nodes[k], b = p.nodes[(k + 1) % p.sides];
    const int v = sys.find(nodes_[b].z - nodes_[a].z);
    if (v < 0 || !mirrorable_[v]) return false;
    // A new symmetry node must extend the chain: joined by a plane strut to a used one.
    if (nodes_[a].side == 0 && nodes_[a].faces == 0) {
      const int prev = p.nodes[(k + p.sides - 1) % p.sides];
      const bool linked = (nodes_[b].side == 0 && nodes_[b].faces > 0) ||
                          (nodes_[prev].side == 0 && nodes_[prev].faces > 0);
      if (!linked) return false;
    }
  }
  return true;
}

int Grower::face_count() const {
  int k = 0;
  for (const Face& f : faces_) k += f.alive;
  return k;
}

std::vector<PlacedPanel> Grower::faces() const {
  std::vector<PlacedPanel> out;
  for (const Face& f : faces_)
    if (f.alive) out.push_back(f.panel);
  return out;
}

void Grower::add_face(const PlacedPanel& p) {
  Face f;
  f.panel = p;
  f.alive = true;
  std::array<ZVec, 4> z{};
  for (int i = 0; i < p.sides; ++i) z[i] = nodes_[p.nodes[i]].z;
  f.geom = detail::make_geom(p.sides, p.nodes, z);
  const int id = int(faces_.size());
  for (int i = 0; i < p.sides; ++i) {
    const int a = p.nodes[i], b = p.nodes[(i + 1) % p.sides];
    halfedges_[edge_key(a, b)] = id;
    const int v = zome::zome_system().find(nodes_[b].z - nodes_[a].z);
    set_slot(a, v / 3, b);
    set_slot(b, zome::ZomeSystem::opposite(v / 3), a);
    nodes_[a].faces += 1;
  }
  for (const auto key : grid_cells(f.geom)) grid_[key].push_back(id);
  faces_.push_back(std::move(f));
}

int Grower::slot_at(int node, int slot) const {
  const int row = nodes_[node].slot_row;
  return row < 0 ? -1 : slot_rows_[std::size_t(row)][std::size_t(slot)];
}

void Grower::set_slot(int node, int slot, int other) {
  Node& n = nodes_[node];
  if (n.slot_row < 0) {
    n.slot_row = int(slot_rows_.size());
    slot_rows_.emplace_back();
    slot_rows_.back().fill(-1);
  }
  slot_rows_[std::size_t(n.slot_row)][std::size_t(slot)] = other;
}

void Grower::start(const PlacedPanel& p) {
  if (!faces_.empty()) throw std::logic_error("zome panel: start() on a non-empty Z");
  add_face(p);
  front_.assign(p.nodes.begin(), p.nodes.begin() + p.sides);
}

void Grower::commit(const Filling& filling) {
  for (const PlacedPanel& p : filling.panels) add_face(p);
  front_ = filling.front;
}

namespace {

/// Boundary cycle of a disk given by its half-edges (Z on the left).
std::vector<int> boundary_cycle(const std::unordered_map<std::uint64_t, int>& he) {
  std::unordered_map<int, int> next;
  for (const auto& [k, f] : he) {
    const int a = int(k >> 32), b = int(k & 0xffffffffu);
    if (!he.count(edge_key(b, a))) next[a] = b;
  }
  std::vector<int> cycle;
  if (next.empty()) return cycle;
  int v = next.begin()->first;
  // Start at the smallest id for determinism.
  for (const auto& [a, b] : next) v = std::min(v, a);
  const int first = v;
  do {
    cycle.push_back(v);
    v = next.at(v);
  } while (v != first && cycle.size() <= next.size());
  return cycle;
}

}  // namespace

void Grower::rebuild(const std::vector<int>& keep) {
  std::vector<Face> old;
  old.swap(faces_);
  halfedges_.clear();
  slot_rows_.clear();
  grid_.clear();
  for (Node& n : nodes_) n.faces = 0, n.slot_row = -1;
  for (int f : keep) add_face(old[f].panel);
  front_ = boundary_cycle(halfedges_);
}

void Grower::restore(const std::vector<PlacedPanel>& panels) {
  faces_.clear();
  halfedges_.clear();
  slot_rows_.clear();
  grid_.clear();
  for (Node& n : nodes_) n.faces = 0, n.slot_row = -1;
  for (const PlacedPanel& p : panels) add_face(p);
  front_ = boundary_cycle(halfedges_);
}

int Grower::remove_around(const std::vector<int>& around, double radius, double g_floor) {
  const double r2 = radius * radius;
  std::vector<char> removed(faces_.size(), 0);
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    if (!faces_[f].alive) continue;
    const PlacedPanel& p = faces_[f].panel;
    double g_max = 0;
    for (int i = 0; i < p.sides; ++i) g_max = std::max(g_max, nodes_[p.nodes[i]].G);
    if (g_max < g_floor) continue;  // behind the front: kept
    for (int i = 0; i < p.sides && !removed[f]; ++i) {
      const auto a = nodes_[p.nodes[i]].z.to_double();
      for (int v : around) {
        const auto b = nodes_[v].z.to_double();
        const double d2 = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                          (a[2] - b[2]) * (a[2] - b[2]);
        if (d2 <= r2) {
          removed[f] = 1;
          break;
        }
      }
    }
  }
  return remove_faces(removed);
}

double Grower::arrival_span(const std::vector<int>& around) const {
  // The spread of G over the corners of the panels at these nodes: about one panel's depth in
  // arrival time there.
  double lo = 1, hi = 0;
  for (const Face& f : faces_) {
    if (!f.alive) continue;
    bool at = false;
    for (int i = 0; i < f.panel.sides && !at; ++i)
      at = std::find(around.begin(), around.end(), f.panel.nodes[i]) != around.end();
    if (!at) continue;
    for (int i = 0; i < f.panel.sides; ++i) {
      lo = std::min(lo, nodes_[f.panel.nodes[i]].G);
      hi = std::max(hi, nodes_[f.panel.nodes[i]].G);
    }
  }
  return hi > lo ? hi - lo : 0;
}

std::vector<int> Grower::replay(const std::vector<int>& order, int seed) const {
  // The faces of `order` (growing order) added from `seed` on, each only if it attaches to the
  // kept disk along one contiguous run of its edges and touches it nowhere else.
  std::vector<int> keep{seed};
  std::unordered_set<int> kept{seed};
  std::unordered_map<std::uint64_t, int> he;
  std::unordered_map<int, int> used;  // node -> kept faces
  auto take = [&](int f) {
    const PlacedPanel& p = faces_[f].panel;
    for (int i = 0; i < p.sides; ++i) {
      he[edge_key(p.nodes[i], p.nodes[(i + 1) % p.sides])] = f;
      used[p.nodes[i]] += 1;
    }
  };
  take(seed);
  bool progress = true;
  while (progress) {
    progress = false;
    for (int f : order) {
      if (kept.count(f)) continue;
      const PlacedPanel& p = faces_[f].panel;
      const int n = p.sides;
      bool ok = true;
      std::array<bool, 4> shared{};
      int count = 0;
      for (int i = 0; i < n; ++i) {
        const int a = p.nodes[i], b = p.nodes[(i + 1) % n];
        if (he.count(edge_key(a, b))) ok = false;
        shared[i] = he.count(edge_key(b, a)) > 0;
        count += shared[i];
      }
      int runs = 0;
      for (int i = 0; i < n; ++i) runs += shared[i] && !shared[(i + n - 1) % n];
      ok = ok && count >= 1 && count < n && runs == 1;
      for (int i = 0; i < n && ok; ++i) {
        const bool on_shared = shared[i] || shared[(i + n - 1) % n];
        if (!on_shared && used.count(p.nodes[i])) ok = false;
      }
      if (!ok) continue;
      kept.insert(f);
      keep.push_back(f);
      take(f);
      progress = true;
    }
  }
  std::sort(keep.begin(), keep.end());
  return keep;
}

int Grower::remove_faces(const std::vector<char>& removed) {
  // The survivors may fall apart into pieces (the deleted neighbourhood cut a neck of Z): the
  // replay is seeded with the earliest face of each piece not reached yet (at most 8) and the
  // largest disk wins, ties to the earliest seed.
  std::vector<int> order;
  for (std::size_t f = 0; f < faces_.size(); ++f)
    if (faces_[f].alive && !removed[f]) order.push_back(int(f));
  std::vector<int> best;
  std::unordered_set<int> reached;
  int tries = 0;
  for (int seed : order) {
    if (reached.count(seed)) continue;
    if (++tries > 8) break;
    std::vector<int> keep = replay(order, seed);
    for (int f : keep) reached.insert(f);
    if (keep.size() > best.size()) best.swap(keep);
  }
  int n_removed = 0;
  for (const Face& f : faces_) n_removed += f.alive;
  n_removed -= int(best.size());
  rebuild(best);
  return n_removed;
}

zome::ZomeModel Grower::model() const {
  zome::ZomeModel m;
  m.transform = frame_;
  std::unordered_map<int, int> index;
  auto id = [&](int v) {
    auto it = index.find(v);
    if (it != index.end()) return it->second;
    const int k = m.add_node(nodes_[v].z);
    index.emplace(v, k);
    return k;
  };
  std::set<std::pair<int, int>> struts;
  for (const Face& f : faces_) {
    if (!f.alive) continue;
    std::vector<int> loop;
    for (int i = 0; i < f.panel.sides; ++i) loop.push_back(id(f.panel.nodes[i]));
    for (int i = 0; i < f.panel.sides; ++i) {
      const int a = loop[i], b = loop[(i + 1) % loop.size()];
      struts.insert({std::min(a, b), std::max(a, b)});
    }
    m.faces.push_back(loop);
  }
  for (const auto& [a, b] : struts) m.add_strut(a, b);
  return m;
}

}  // namespace facet::zome_panel
