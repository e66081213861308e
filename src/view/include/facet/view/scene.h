#pragma once
// The scene of a `facet view` page: layers (meshes, struts, balls) with per-element fields, the
// report's key figures and series. It is what the page's script draws; to_json() is the schema
// the script reads (web/src/scene.js), every array base64:
//   positions, field values: little-endian float32;
//   triangles, segments: index lists as zigzag deltas of consecutive indices in LEB128 varints;
//   face_triangles: per-face triangle counts (uint8) when the triangles are in face order and no
//     face has more than 255, else triangle_face (uint32);
//   edge_mask: per triangle (uint8), bit k: its edge from corner k to k+1 is drawn as a polygon
//     edge (each edge once; the diagonals of a face's triangulation are not);
//   topology_of: a mesh with the triangles of an earlier mesh layer (an output over its input)
//     names that layer instead of repeating triangles, counts and edges.
#include <array>
#include <string>
#include <vector>

#include "facet/core/mesh.h"
#include "facet/core/report.h"

namespace facet::view {

/// One value per element of a layer (face, strut or ball). Scale "log" (log10 colour map over
/// the positive values), "linear", or "category" (integer ids; with `categories` their names and
/// colours, else colours spread over the hue circle).
struct Field {
  struct Category {
    std::string name;
    std::array<double, 3> color{0.6, 0.6, 0.6};  ///< rgb in 0..1
  };
  std::string name;
  std::string scale = "linear";
  std::string unit;
  std::vector<double> values;
  std::vector<Category> categories;
  /// The colour map's initial range; {0, 0}: the values' finite (log: positive) range.
  std::array<double, 2> range{0, 0};
};

/// The range planarity fields start with (log scale), so before and after compare on one map:
/// below 1e-12 is planar to rounding, 1e-1 is a tenth of the mean edge length out of plane.
inline constexpr std::array<double, 2> kPlanarityRange{1e-12, 1e-1};

struct Layer {
  enum class Type { Mesh, Struts, Balls };
  Type type = Type::Mesh;
  std::string name;
  std::string source;           ///< the file it was read from ("" if built)
  std::string role = "output";  ///< "input" or "output": the page's input/output toggle
  bool visible = true;
  std::array<double, 3> color{0.78, 0.78, 0.76};  ///< colour without a field
  std::vector<Vec3> positions;       ///< vertices (mesh), nodes (struts), centres (balls)
  std::vector<std::array<int, 3>> triangles;  ///< mesh: triangulated faces
  std::vector<int> triangle_face;    ///< mesh: the face each triangle belongs to
  std::vector<std::array<int, 2>> segments;   ///< struts: the struts (a mesh's polygon edges
                                              ///< are found by the page from its triangles)
  int face_count = 0;                ///< mesh: faces (the elements of its fields)
  double radius = 0;                 ///< struts/balls: 0 lets the page choose from the scene size
  std::vector<Field> fields;
  std::string default_field;         ///< the field shown first (default: the first)
  std::size_t element_count() const;
};

struct Figure {
  std::string section, key;
  json value;  ///< number, string or bool
};

struct Series {
  std::string name, xlabel;
  std::vector<double> x, y;  ///< x empty: the index
};

struct Scene {
  std::string title, subtitle;
  std::vector<Layer> layers;
  std::vector<Figure> figures;
  std::vector<Series> series;
  json to_json() const;
};

/// A mesh layer: faces triangulated (exactly for planar simple polygons, by a fan otherwise,
/// core/polygon_triangulation.h) in face order, and the per-face
/// planarity field (k-gon measure of core/metrics.h, log scale) for meshes with non-triangles.
Layer mesh_layer(const PolyMesh& mesh, const std::string& name, const std::string& role);

/// Base64 of raw bytes (RFC 4648 alphabet, with padding).
std::string base64(const void* data, std::size_t bytes);

}  // namespace facet::view
