// Results -> layers: reports by command, result folders, mesh files and Zome models.
#include <algorithm>
#include <fstream>

#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/core/surface.h"
#include "facet/view/page.h"
#include "facet/zome/io.h"
#include "readers.h"
#include "zome_layers.h"

namespace facet::view {
namespace {

namespace fs = std::filesystem;
using detail::read_csv;
using detail::csv_numbers;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool is_zome_model(const fs::path& p) {
  const auto n = lower(p.filename().string());
  return ends_with(n, ".zome.json") || ends_with(n, ".vef") || ends_with(n, ".mesh.json");
}

bool is_mesh(const fs::path& p) {
  const auto e = lower(p.extension().string());
  return !is_zome_model(p) && (e == ".obj" || e == ".off" || e == ".ply" || e == ".stl");
}

/// A file named in a report: as given, else against the report's folder, else by name there.
fs::path locate(const std::string& name, const fs::path& base) {
  const fs::path p(name);
  if (fs::exists(p)) return p;
  if (!base.empty() && fs::exists(base / p)) return base / p;
  if (!base.empty() && fs::exists(base / p.filename())) return base / p.filename();
  throw InputError(name + ": named in the report but not found");
}

std::string field_scale(const std::string& name) {
  if (name.find("cluster") != std::string::npos || name.find("panel") != std::string::npos ||
      name.find("die") != std::string::npos || name.ends_with("_id") || name == "id")
    return "category";
  if (name.find("planarity") != std::string::npos) return "log";
  return "linear";
}

/// Adds the face scalars of an ASCII PLY to `layer` (when the face counts agree).
bool merge_ply_fields(Layer& layer, const fs::path& ply) {
  auto fields = detail::read_ply_face_scalars(ply);
  if (fields.empty() || fields.begin()->second.size() != static_cast<std::size_t>(layer.face_count))
    return false;
  for (auto& [name, values] : fields) {
    auto same = std::find_if(layer.fields.begin(), layer.fields.end(),
                             [&](const Field& f) { return f.name == name; });
    if (same != layer.fields.end()) continue;
    const std::string scale = field_scale(name);
    layer.fields.push_back({name, scale, "", std::move(values), {},
                            name.find("planarity") != std::string::npos ? kPlanarityRange
                                                                        : std::array<double, 2>{0, 0}});
  }
  return true;
}

Layer mesh_file_layer(const fs::path& path, const std::string& role, PolyMesh* keep = nullptr) {
  PolyMesh mesh = read_mesh(path);
  Layer l = mesh_layer(mesh, role + ": " + path.filename().string(), role);
  l.source = path.string();
  if (lower(path.extension().string()) == ".ply") merge_ply_fields(l, path);
  if (keep) *keep = std::move(mesh);
  return l;
}

/// Per-face distance of the output to the input surface (largest over the face's corners,
/// relative to the input's bounding-box diagonal), and the corners' mean displacement where the
/// vertex order is the input's.
void add_input_fields(Layer& out, const PolyMesh& output, const PolyMesh& input) {
  const SurfaceProjector projector(input);
  Vec3 lo = to_eigen(input.point(*input.vertices_begin())), hi = lo;
  for (auto v : input.vertices()) {
    lo = lo.cwiseMin(to_eigen(input.point(v)));
    hi = hi.cwiseMax(to_eigen(input.point(v)));
  }
  const double diag = std::max((hi - lo).norm(), 1e-300);
  const bool same_vertices = output.n_vertices() == input.n_vertices();
  Field distance{"distance to input", "linear", "of the input's bbox diagonal", {}, {}};
  Field displacement{"displacement", "linear", "of the input's bbox diagonal", {}, {}};
  for (auto f : output.faces()) {
    double d = 0, move = 0;
    int n = 0;
    for (auto v : output.fv_range(f)) {
      d = std::max(d, std::sqrt(projector.squared_distance(to_eigen(output.point(v)))));
      if (same_vertices) move += (output.point(v) - input.point(PolyMesh::VertexHandle(v.idx()))).norm();
      ++n;
    }
    distance.values.push_back(d / diag);
    displacement.values.push_back(move / std::max(n, 1) / diag);
  }
  out.fields.push_back(std::move(distance));
  if (same_vertices) out.fields.push_back(std::move(displacement));
}

/// The report's input file: "input" as a path, or an object with "path" or "file".
std::string input_path(const json& report) {
  if (!report.contains("input")) return "";
  if (report["input"].is_string()) return report["input"].get<std::string>();
  if (!report["input"].is_object()) return "";
  for (const char* key : {"path", "file"})
    if (report["input"].contains(key) && report["input"][key].is_string())
      return report["input"][key].get<std::string>();
  return "";
}

/// `facet info`: the mesh itself, by planarity and by face degree (the corners of each face).
void add_info(Scene& scene, const fs::path& mesh_file) {
  PolyMesh mesh;
  Layer l = mesh_file_layer(mesh_file, "output", &mesh);
  l.name = mesh_file.filename().string();
  Field degree{"face degree", "linear", "corners", {}, {}};
  int max_degree = 0;
  for (auto f : mesh.faces()) {
    degree.values.push_back(mesh.valence(f));
    max_degree = std::max(max_degree, static_cast<int>(mesh.valence(f)));
  }
  if (max_degree <= 12) {  // few degrees: one colour each, named "3-gon", "4-gon", ...
    static const std::array<std::array<double, 3>, 13> palette{{
        {0.6, 0.6, 0.6}, {0.6, 0.6, 0.6}, {0.6, 0.6, 0.6}, {0.94, 0.56, 0.23}, {0.30, 0.55, 0.80},
        {0.36, 0.70, 0.36}, {0.62, 0.42, 0.75}, {0.85, 0.33, 0.36}, {0.55, 0.40, 0.30},
        {0.90, 0.55, 0.75}, {0.74, 0.74, 0.25}, {0.25, 0.75, 0.78}, {0.35, 0.35, 0.35}}};
    degree.scale = "category";
    for (int k = 0; k <= max_degree; ++k) degree.categories.push_back({std::to_string(k) + "-gon", palette[k]});
  }
  l.fields.push_back(std::move(degree));
  scene.layers.push_back(std::move(l));
}

void add_spaceframe(Scene& scene, const std::vector<fs::path>& files) {
  fs::path nodes_csv, struts_csv;
  for (const auto& f : files) {
    const auto name = f.filename().string();
    if (name == "primal.obj" || name == "dual.obj") {
      Layer l = mesh_file_layer(f, "output");
      l.name = name == "primal.obj" ? "primal layer" : "dual layer";
      l.color = name == "primal.obj" ? std::array<double, 3>{0.85, 0.62, 0.45}
                                     : std::array<double, 3>{0.55, 0.70, 0.85};
      scene.layers.push_back(std::move(l));
    }
    if (name == "nodes.csv") nodes_csv = f;
    if (name == "struts.csv") struts_csv = f;
  }
  if (nodes_csv.empty() || struts_csv.empty()) return;
  const auto nodes = read_csv(nodes_csv);
  const auto x = csv_numbers(nodes, "x", nodes_csv), y = csv_numbers(nodes, "y", nodes_csv),
             z = csv_numbers(nodes, "z", nodes_csv);
  const auto struts = read_csv(struts_csv);
  const auto a = csv_numbers(struts, "primal_node", struts_csv),
             b = csv_numbers(struts, "dual_node", struts_csv);
  Layer l;
  l.type = Layer::Type::Struts;
  l.name = "struts";
  for (std::size_t i = 0; i < x.size(); ++i) l.positions.emplace_back(x[i], y[i], z[i]);
  Field length{"length", "linear", "", csv_numbers(struts, "length", struts_csv), {}};
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] < 0 || b[i] < 0 || a[i] >= x.size() || b[i] >= x.size())
      throw InputError(struts_csv.string() + ": strut " + std::to_string(i) + " names a node outside nodes.csv");
    l.segments.push_back({static_cast<int>(a[i]), static_cast<int>(b[i])});
  }
  l.fields.push_back(std::move(length));
  l.color = {0.35, 0.35, 0.35};
  scene.layers.push_back(std::move(l));
}

/// Pyramids coloured by die: the OBJ's groups die_K name each face's die (Chapter 7).
void add_pointfold(Scene& scene, const std::vector<fs::path>& files) {
  for (const auto& f : files) {
    if (f.filename() != "pyramids.obj") continue;
    Layer l = mesh_file_layer(f, "output");
    l.name = "pyramids";
    Field die{"die", "category", "", {}, {}};
    for (const auto& g : detail::read_obj_face_groups(f))
      die.values.push_back(g.rfind("die_", 0) == 0 ? std::atof(g.c_str() + 4) : -1.0);
    if (die.values.size() != static_cast<std::size_t>(l.face_count))
      throw InputError(f.string() + ": the face groups do not match the faces");
    l.fields.insert(l.fields.begin(), std::move(die));
    scene.layers.push_back(std::move(l));
  }
}

/// Meshes and Zome models of a report without a dedicated view: each mesh file one layer (a PLY
/// with the faces of an earlier layer adds its face fields to that layer).
void add_generic(Scene& scene, const std::vector<fs::path>& files, std::size_t first_layer) {
  for (const auto& f : files) {
    if (is_zome_model(f)) {
      for (auto& l : detail::zome_layers(zome::read_model(f), "output: " + f.filename().string(), "output"))
        scene.layers.push_back(std::move(l));
      continue;
    }
    if (!is_mesh(f)) continue;
    if (lower(f.extension().string()) == ".ply") {
      bool merged = false;
      for (std::size_t i = first_layer; i < scene.layers.size() && !merged; ++i)
        if (scene.layers[i].type == Layer::Type::Mesh) merged = merge_ply_fields(scene.layers[i], f);
      if (merged) continue;
    }
    scene.layers.push_back(mesh_file_layer(f, "output"));
  }
}

}  // namespace

void add_report(Scene& scene, const json& report, const fs::path& base, const ViewOptions& options) {
  const std::string command = report.value("command", std::string());
  std::vector<fs::path> files;
  if (report.contains("files_written") && report["files_written"].is_array())
    for (const auto& f : report["files_written"])
      if (f.is_string()) files.push_back(locate(f.get<std::string>(), base));
  const std::size_t first = scene.layers.size();
  if (command == "spaceframe") add_spaceframe(scene, files);
  else if (command == "pointfold") add_pointfold(scene, files);
  else add_generic(scene, files, first);
  if (command == "vsa" && scene.layers.size() > first && scene.layers[first].type == Layer::Type::Mesh) {
    // VSA (Section 3.4): one output face per proxy, coloured by its id.
    Layer& panels = scene.layers[first];
    Field id{"panel", "category", "", {}, {}};
    for (int f = 0; f < panels.face_count; ++f) id.values.push_back(f);
    panels.fields.insert(panels.fields.begin(), std::move(id));
  }

  const std::string in = input_path(report);
  if (command == "info" && !in.empty()) {
    add_info(scene, locate(in, base));
  } else if (options.show_input && !in.empty()) {
    const fs::path path = locate(in, base);
    if (is_zome_model(path)) {
      for (auto& l : detail::zome_layers(zome::read_model(path), "input: " + path.filename().string(), "input")) {
        l.visible = scene.layers.size() == first;
        scene.layers.push_back(std::move(l));
      }
    } else if (is_mesh(path)) {
      PolyMesh input;
      Layer l = mesh_file_layer(path, "input", &input);
      // The first output mesh with the input's faces gets its distance to the input.
      for (std::size_t i = first; i < scene.layers.size(); ++i) {
        Layer& o = scene.layers[i];
        if (o.type != Layer::Type::Mesh || o.source.empty() || command == "pointfold") continue;
        const PolyMesh output = read_mesh(o.source);
        add_input_fields(o, output, input);
        break;
      }
      l.visible = scene.layers.size() == first;  // shown only when there is nothing else
      l.color = {0.70, 0.72, 0.80};
      scene.layers.push_back(std::move(l));
    }
  }
  for (auto& f : report_figures(report, options.max_figures)) scene.figures.push_back(std::move(f));
  for (auto& s : report_series(report)) scene.series.push_back(std::move(s));
  if (scene.subtitle.empty())
    scene.subtitle = "facet " + command + (report.contains("status") ? ": " + report["status"].dump() : "");
}

void add_result(Scene& scene, const fs::path& result, const ViewOptions& options) {
  if (!fs::exists(result)) throw InputError(result.string() + ": no such file or folder");
  if (fs::is_directory(result)) {
    const fs::path report = result / "report.json";
    if (!fs::exists(report))
      throw InputError(result.string() + ": a folder without report.json (pass the command's --report)");
    add_result(scene, report, options);
    return;
  }
  if (is_zome_model(result)) {
    for (auto& l : detail::zome_layers(zome::read_model(result), result.filename().string(), "output"))
      scene.layers.push_back(std::move(l));
    return;
  }
  if (is_mesh(result)) {
    Layer l = mesh_file_layer(result, "output");
    l.name = result.filename().string();
    scene.layers.push_back(std::move(l));
    return;
  }
  if (lower(result.extension().string()) == ".json") {
    std::ifstream in(result);
    json report;
    try {
      report = json::parse(in);
    } catch (const json::exception& e) {
      throw InputError(result.string() + ": not a JSON report: " + e.what());
    }
    if (!report.is_object() || !report.contains("command"))
      throw InputError(result.string() + ": not a facet report (no \"command\")");
    add_report(scene, report, result.parent_path(), options);
    return;
  }
  throw InputError(result.string() + ": not a report, mesh or Zome model");
}

}  // namespace facet::view
