#include "facet/view/scene.h"

#include <cstdint>
#include <cstring>
#include <unordered_map>
#include <utility>

#include "facet/core/metrics.h"
#include "facet/core/polygon_triangulation.h"

namespace facet::view {
namespace {

static_assert(sizeof(float) == 4, "float32 arrays");

std::string f32(const std::vector<double>& values) {
  std::vector<float> v(values.begin(), values.end());
  return base64(v.data(), v.size() * sizeof(float));
}

std::string f32(const std::vector<Vec3>& points) {
  std::vector<float> v;
  v.reserve(3 * points.size());
  for (const auto& p : points)
    for (int k = 0; k < 3; ++k) v.push_back(static_cast<float>(p[k]));
  return base64(v.data(), v.size() * sizeof(float));
}

/// Index lists (triangles, struts): each index minus the one before it, zigzag-mapped
/// (0, -1, 1, -2, ... -> 0, 1, 2, 3, ...) and written as LEB128 varints (7 bits a byte, high bit:
/// more bytes follow). Neighbouring elements share nearby vertices, so most take 1 or 2 bytes.
template <std::size_t N>
std::string delta_varints(const std::vector<std::array<int, N>>& items) {
  std::vector<std::uint8_t> out;
  out.reserve(2 * N * items.size());
  std::int64_t previous = 0;
  for (const auto& a : items)
    for (int x : a) {
      const std::int64_t d = std::int64_t(x) - previous;
      previous = x;
      std::uint64_t z = d >= 0 ? std::uint64_t(d) << 1 : (std::uint64_t(-d) << 1) - 1;
      for (; z >= 0x80; z >>= 7) out.push_back(static_cast<std::uint8_t>(z | 0x80));
      out.push_back(static_cast<std::uint8_t>(z));
    }
  return base64(out.data(), out.size());
}

std::string u32(const std::vector<int>& items) {
  std::vector<std::uint32_t> v(items.begin(), items.end());
  return base64(v.data(), v.size() * sizeof(std::uint32_t));
}

const char* type_name(Layer::Type t) {
  switch (t) {
    case Layer::Type::Mesh: return "mesh";
    case Layer::Type::Struts: return "struts";
    case Layer::Type::Balls: return "balls";
  }
  return "mesh";
}

/// The polygon edges the page draws as lines: bit k of mask[t] is the edge from corner k to k+1
/// of triangle t. An edge two triangles of one face share is a diagonal of the face's
/// triangulation and left out; every other edge is set once over the mesh.
std::vector<std::uint8_t> edge_mask(const Layer& l) {
  std::vector<std::uint8_t> mask(l.triangles.size(), 0);
  struct First {
    int face;
    long slot;  // 3 t + k of the first triangle edge; -1: a diagonal
  };
  std::unordered_map<std::uint64_t, First> seen;
  seen.reserve(2 * l.triangles.size());
  for (std::size_t t = 0; t < l.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(l.triangles[t][k]);
      const auto b = static_cast<std::uint32_t>(l.triangles[t][(k + 1) % 3]);
      const std::uint64_t key = a < b ? (std::uint64_t(a) << 32 | b) : (std::uint64_t(b) << 32 | a);
      const auto [it, inserted] = seen.try_emplace(key, First{l.triangle_face[t], long(3 * t + k)});
      if (!inserted && it->second.face == l.triangle_face[t]) it->second.slot = -1;
    }
  for (const auto& [key, first] : seen)
    if (first.slot >= 0) mask[first.slot / 3] |= std::uint8_t(1u << (first.slot % 3));
  return mask;
}

json layer_json(const Layer& l, int topology_of) {
  json j;
  j["type"] = type_name(l.type);
  j["name"] = l.name;
  j["role"] = l.role;
  if (!l.source.empty()) j["source"] = l.source;
  j["visible"] = l.visible;
  j["color"] = l.color;
  j["positions"] = f32(l.positions);
  if (l.type == Layer::Type::Mesh && topology_of >= 0) {
    j["topology_of"] = topology_of;  // the page takes triangles and edges from that layer
    j["face_count"] = l.face_count;
  } else if (l.type == Layer::Type::Mesh) {
    j["triangles"] = delta_varints(l.triangles);
    const std::vector<std::uint8_t> edges = edge_mask(l);
    j["edge_mask"] = base64(edges.data(), edges.size());
    // Triangles are in face order: per-face counts (one byte each) unless a face has more.
    std::vector<std::uint8_t> counts(static_cast<std::size_t>(l.face_count), 0);
    bool small = true, ordered = true;
    for (std::size_t t = 0; t < l.triangle_face.size(); ++t) {
      const int f = l.triangle_face[t];
      ordered = ordered && (t == 0 || f >= l.triangle_face[t - 1]);
      small = small && counts[f] < 255;
      if (small) ++counts[f];
    }
    if (small && ordered) j["face_triangles"] = base64(counts.data(), counts.size());
    else j["triangle_face"] = u32(l.triangle_face);
    j["face_count"] = l.face_count;
  } else if (l.type == Layer::Type::Struts) {
    j["segments"] = delta_varints(l.segments);
  }
  if (l.radius > 0) j["radius"] = l.radius;
  if (!l.default_field.empty()) j["default_field"] = l.default_field;
  j["fields"] = json::array();
  for (const auto& f : l.fields) {
    json jf{{"name", f.name}, {"scale", f.scale}, {"values", f32(f.values)}};
    if (!f.unit.empty()) jf["unit"] = f.unit;
    if (f.range[0] < f.range[1]) jf["range"] = f.range;
    for (const auto& c : f.categories) jf["categories"].push_back({{"name", c.name}, {"color", c.color}});
    j["fields"].push_back(std::move(jf));
  }
  return j;
}

}  // namespace

std::size_t Layer::element_count() const {
  switch (type) {
    case Type::Mesh: return static_cast<std::size_t>(face_count);
    case Type::Struts: return segments.size();
    case Type::Balls: return positions.size();
  }
  return 0;
}

std::string base64(const void* data, std::size_t bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((bytes + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes; i += 3) {
    const std::uint32_t n = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += alphabet[n >> 18];
    out += alphabet[(n >> 12) & 63];
    out += alphabet[(n >> 6) & 63];
    out += alphabet[n & 63];
  }
  if (i < bytes) {
    std::uint32_t n = p[i] << 16;
    if (i + 1 < bytes) n |= p[i + 1] << 8;
    out += alphabet[n >> 18];
    out += alphabet[(n >> 12) & 63];
    out += i + 1 < bytes ? alphabet[(n >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

json Scene::to_json() const {
  json j;
  j["title"] = title;
  j["subtitle"] = subtitle;
  j["layers"] = json::array();
  for (std::size_t i = 0; i < layers.size(); ++i) {
    // A mesh with an earlier mesh's faces (an output over its input) shares its triangles.
    const Layer& l = layers[i];
    int same = -1;
    for (std::size_t k = 0; k < i && same < 0 && l.type == Layer::Type::Mesh; ++k) {
      const Layer& o = layers[k];
      if (o.type == Layer::Type::Mesh && o.positions.size() == l.positions.size() &&
          o.face_count == l.face_count && o.triangles == l.triangles && o.triangle_face == l.triangle_face)
        same = static_cast<int>(k);
    }
    j["layers"].push_back(layer_json(l, same));
  }
  j["figures"] = json::array();
  for (const auto& f : figures) j["figures"].push_back(json::array({f.section, f.key, f.value}));
  j["series"] = json::array();
  for (const auto& s : series) {
    json js{{"name", s.name}, {"xlabel", s.xlabel}, {"y", s.y}};
    if (!s.x.empty()) js["x"] = s.x;
    j["series"].push_back(std::move(js));
  }
  return j;
}

Layer mesh_layer(const PolyMesh& mesh, const std::string& name, const std::string& role) {
  Layer l;
  l.type = Layer::Type::Mesh;
  l.name = name;
  l.role = role;
  const PolygonSoup soup = to_soup(mesh);
  l.positions = soup.points;
  l.face_count = static_cast<int>(soup.faces.size());
  bool polygons = false;
  std::vector<std::array<int, 3>> tris;
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const auto& cycle = soup.faces[f];
    if (cycle.size() == 3) {
      l.triangles.push_back({cycle[0], cycle[1], cycle[2]});
      l.triangle_face.push_back(static_cast<int>(f));
    } else {
      polygons = true;
      tris.clear();
      triangulate_planar_polygon(soup.points, cycle, tris);  // false: the fan it leaves is drawn
      for (const auto& t : tris) {
        l.triangles.push_back(t);
        l.triangle_face.push_back(static_cast<int>(f));
      }
    }
  }
  if (polygons) {
    Field planarity{"planarity", "log", "", face_polygon_planarity(mesh), {}, kPlanarityRange};
    l.fields.push_back(std::move(planarity));
  }
  return l;
}

}  // namespace facet::view
