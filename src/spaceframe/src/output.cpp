// Files of a space frame and their verification from the files as written (Chapter 5; the
// conditions of issue #18 items 2 and 4).
#include "facet/spaceframe/output.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <ostream>

#include "facet/core/errors.h"
#include "facet/core/io.h"

namespace facet::spaceframe {

namespace fs = std::filesystem;

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string node_source(const DualLayout& layout, int id) {
  if (id < layout.triangles) return "triangle " + std::to_string(id);
  if (id < layout.corner_id(0)) {
    const auto& e = layout.edge_nodes[id - layout.triangles];
    return "boundary edge " + std::to_string(e[0]) + "-" + std::to_string(e[1]);
  }
  return "corner of vertex " + std::to_string(layout.corner_nodes[id - layout.corner_id(0)]);
}

void write_nodes_csv(const fs::path& path, const PolyMesh& primal, const SpaceFrameResult& r,
                     BoundaryMode mode) {
  const int nv = static_cast<int>(primal.n_vertices());
  std::vector<int> valence(nv + r.dual.points.size(), 0);
  for (const auto& s : r.struts) ++valence[s[0]], ++valence[nv + s[1]];
  const DualLayout layout = dual_layout(primal, mode);
  write_file_atomically(path, [&](std::ostream& out) {
    // Merged dual nodes: every node keeps its id; `merged_with` names the representative,
    // whose coordinates are the same.
    out << "id,layer,source,x,y,z,struts,merged_with\n";
    for (auto v : primal.vertices()) {
      const auto& p = primal.point(v);
      out << v.idx() << ",primal,vertex " << v.idx() << ',' << num(p[0]) << ',' << num(p[1]) << ','
          << num(p[2]) << ',' << valence[v.idx()] << ",\n";
    }
    for (std::size_t j = 0; j < r.dual.points.size(); ++j) {
      const Vec3& p = r.dual.points[j];
      const int rep = r.node_class[j];
      out << nv + j << ",dual," << node_source(layout, static_cast<int>(j)) << ',' << num(p[0])
          << ',' << num(p[1]) << ',' << num(p[2]) << ',' << valence[nv + j] << ','
          << (rep != static_cast<int>(j) ? std::to_string(nv + rep) : std::string()) << '\n';
    }
  });
}

void write_cutting_list(const SpaceFrameFiles& f, const CuttingList& cuts) {
  write_file_atomically(f.struts_csv, [&](std::ostream& out) {
    out << "id,primal_node,dual_node,length,cut_length,angle_primal_deg,angle_dual_deg,length_class,same_as\n";
    for (std::size_t k = 0; k < cuts.struts.size(); ++k) {
      const CutStrut& c = cuts.struts[k];
      out << k << ',' << c.primal_node << ',' << c.dual_node << ',' << num(c.centre_distance) << ','
          << num(c.cut_length) << ',' << num(c.angle_primal) << ',' << num(c.angle_dual) << ','
          << c.length_class << ',' << (c.same_as >= 0 ? std::to_string(c.same_as) : std::string()) << '\n';
    }
  });
  write_file_atomically(f.classes_csv, [&](std::ostream& out) {
    out << "class,cut_length,count\n";
    for (std::size_t k = 0; k < cuts.classes.size(); ++k)
      out << k << ',' << num(cuts.classes[k].first) << ',' << cuts.classes[k].second << '\n';
  });
}

/// The struts as written to struts.csv: (primal node, dual node - primal count) per row.
std::vector<std::array<int, 2>> read_struts_csv(const fs::path& path, int nv, int nd) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line))
    throw SolverError("spaceframe: cannot read the written " + path.string());
  std::vector<std::array<int, 2>> struts;
  while (std::getline(in, line)) {
    long id = 0, a = 0, b = 0;
    if (std::sscanf(line.c_str(), "%ld,%ld,%ld,", &id, &a, &b) != 3 || id != static_cast<long>(struts.size()) ||
        a < 0 || a >= nv || b < nv || b >= nv + nd)
      throw SolverError("spaceframe: " + path.string() + ": bad strut row " + line);
    struts.push_back({static_cast<int>(a), static_cast<int>(b - nv)});
  }
  return struts;
}

}  // namespace

SpaceFrameFiles::SpaceFrameFiles(const fs::path& dir)
    : primal(dir / "primal.obj"), dual(dir / "dual.obj"), struts_obj(dir / "struts.obj"),
      nodes_csv(dir / "nodes.csv"), struts_csv(dir / "struts.csv"),
      classes_csv(dir / "strut_classes.csv") {}

std::vector<fs::path> SpaceFrameFiles::all() const {
  return {primal, dual, struts_obj, nodes_csv, struts_csv, classes_csv};
}

void write_space_frame(const SpaceFrameFiles& f, const PolyMesh& primal, const SpaceFrameResult& r,
                       BoundaryMode mode, const CuttingList& cuts) {
  const PolygonSoup primal_soup = to_soup(primal);
  write_polygon_soup(f.primal, primal_soup);
  write_polygon_soup(f.dual, r.dual);
  // Struts: primal nodes 0..nv-1, dual nodes nv.. (in the order of dual.obj).
  const int nv = static_cast<int>(primal.n_vertices());
  PolygonSoup frame;
  frame.points = primal_soup.points;
  frame.points.insert(frame.points.end(), r.dual.points.begin(), r.dual.points.end());
  WriteOptions wo;
  for (const auto& s : r.struts) wo.attributes.lines.push_back({s[0], nv + s[1]});
  write_polygon_soup(f.struts_obj, frame, wo);
  write_nodes_csv(f.nodes_csv, primal, r, mode);
  write_cutting_list(f, cuts);
}

FileVerification verify_space_frame_files(const SpaceFrameFiles& f, BoundaryMode mode,
                                          double constraint_tolerance, const FabricationLimits& limits,
                                          const std::vector<std::string>& allowed) {
  FileVerification v;
  const PolyMesh primal = read_mesh(f.primal);
  const PolygonSoup dual = read_polygon_soup(f.dual);
  // The combinatorics again, from the written primal layer.
  const DualLayout layout = dual_layout(primal, mode);
  if (static_cast<int>(dual.points.size()) != layout.nodes() || dual.faces.size() != layout.faces.size())
    throw SolverError("spaceframe: the written layers do not match the input's element counts");
  std::vector<double> pl;
  for (const auto& face : dual.faces) {
    std::vector<Vec3> corners;
    for (int k : face) corners.push_back(dual.points[k]);
    pl.push_back(polygon_planarity(corners));
  }
  v.dual_face_planarity = summarize(pl);
  v.inequalities = evaluate_inequalities(primal, dual.points, constraint_tolerance);
  // The struts as the cutting list names them (the layout only checks the counts).
  const std::vector<std::array<int, 2>> struts = read_struts_csv(
      f.struts_csv, static_cast<int>(primal.n_vertices()), static_cast<int>(dual.points.size()));
  if (struts.size() != layout.struts.size())
    throw SolverError("spaceframe: the written struts.csv does not match the input's strut count");
  v.fabrication = verify_space_frame(primal, dual, struts, limits);
  for (auto& c : v.fabrication.conditions)
    c.allowed = std::find(allowed.begin(), allowed.end(), c.name) != allowed.end();
  char buf[200];
  if (!(v.dual_face_planarity.max <= limits.planarity_tolerance)) {
    std::snprintf(buf, sizeof buf, "dual face planarity %.3g exceeds %.3g", v.dual_face_planarity.max,
                  limits.planarity_tolerance);
    v.problem = buf;
    return v;
  }
  for (const auto& m : v.inequalities)
    if (!m.satisfied) {
      v.problem = "inequality " + m.family + " violated in the written files (min " +
                  num(m.min_value) + ") at " + m.where;
      return v;
    }
  v.problem = v.fabrication.summary();
  return v;
}

}  // namespace facet::spaceframe
