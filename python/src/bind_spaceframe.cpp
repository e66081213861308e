// facet.spaceframe: dual-layer space frames with planar faces (Chapter 5) over facet_spaceframe.
#include "common.h"
#include "facet/core/errors.h"
#include "facet/core/stats.h"
#include "facet/spaceframe/report.h"
#include "facet/spaceframe/spaceframe.h"

namespace facet::python {

namespace {

struct SpaceFrame {
  Mesh primal;
  py::array_t<double> nodes;       // dual layer nodes (n, 3)
  py::list dual_faces;             // node index arrays, one per dual face
  py::array_t<long long> dual_face_vertex;  // primal vertex of each dual face
  py::array_t<long long> struts;   // (k, 2): primal vertex, dual node
  py::array_t<double> plane_normals;  // per primal vertex (n_v, 3)
  py::array_t<double> plane_offsets;  // per primal vertex
  py::object report;
};

template <class T, std::size_t N>
py::array_t<T> rows(const std::vector<std::array<T, N>>& v) {
  py::array_t<T> out({static_cast<py::ssize_t>(v.size()), static_cast<py::ssize_t>(N)});
  auto a = out.template mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t k = 0; k < N; ++k) a(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(k)) = v[i][k];
  return out;
}

}  // namespace

void bind_spaceframe(py::module_& m) {
  py::class_<SpaceFrame>(m, "SpaceFrame", "A dual-layer space frame: the primal layer, the planar dual layer and the struts.")
      .def_readonly("primal", &SpaceFrame::primal, "The input layer (triangles).")
      .def_readonly("nodes", &SpaceFrame::nodes, "Dual-layer nodes, float64 (n, 3), input units.")
      .def_readonly("dual_faces", &SpaceFrame::dual_faces, "Dual faces: a list of node-index arrays (planar polygons).")
      .def_readonly("dual_face_vertex", &SpaceFrame::dual_face_vertex, "The primal vertex of each dual face.")
      .def_readonly("struts", &SpaceFrame::struts, "Struts, int64 (k, 2): (primal vertex, dual node).")
      .def_readonly("plane_normals", &SpaceFrame::plane_normals, "Unit normal of each dual face's plane, per primal vertex.")
      .def_readonly("plane_offsets", &SpaceFrame::plane_offsets, "Offset h_i of each plane: its points x satisfy n_i . (x - v_i) = h_i, v_i the primal vertex (Eq. 3.5).")
      .def_readonly("report", &SpaceFrame::report, "The result's figures (dict).");

  m.def(
      "spaceframe",
      [](const Mesh& mesh, double offset, const std::string& boundary, double w_pos, double w_norm,
         double w_off, double w_fair, double w_smo, double merge_distance, double tolerance,
         double node_diameter, double strut_diameter, double length_tolerance,
         const py::object& progress) {
        spaceframe::SpaceFrameOptions o;
        if (!(offset > 0)) throw InputError("spaceframe: offset must be > 0");
        if (boundary != "closed" && boundary != "open") throw InputError("boundary: expected 'closed' or 'open'");
        o.offset = offset;
        o.boundary = boundary == "open" ? spaceframe::BoundaryMode::Open : spaceframe::BoundaryMode::Closed;
        o.weights = {.pos = w_pos, .norm = w_norm, .off = w_off, .fair = w_fair, .smo = w_smo};
        o.merge_distance = merge_distance;
        o.planarity_tolerance = tolerance;
        auto r = with_progress(progress, [&](Progress& p) { return spaceframe::build_space_frame(mesh.mesh, o, p); });
        if (!r.success) throw SolverError("spaceframe: " + r.status);
        SpaceFrame f;
        f.primal = mesh;
        py::array_t<double> nodes({static_cast<py::ssize_t>(r.dual.points.size()), py::ssize_t(3)});
        auto a = nodes.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.dual.points.size(); ++i)
          for (int k = 0; k < 3; ++k) a(static_cast<py::ssize_t>(i), k) = r.dual.points[i][k];
        f.nodes = nodes;
        for (const auto& face : r.dual.faces) f.dual_faces.append(py::array_t<long long>(
            static_cast<py::ssize_t>(face.size()), std::vector<long long>(face.begin(), face.end()).data()));
        f.dual_face_vertex = py::array_t<long long>(static_cast<py::ssize_t>(r.dual_face_vertex.size()),
            std::vector<long long>(r.dual_face_vertex.begin(), r.dual_face_vertex.end()).data());
        std::vector<std::array<long long, 2>> struts;
        for (const auto& s : r.struts) struts.push_back({s[0], s[1]});
        f.struts = rows(struts);
        f.plane_normals = rows(r.plane_normals);
        f.plane_offsets = py::array_t<double>(static_cast<py::ssize_t>(r.plane_offsets.size()), r.plane_offsets.data());
        // The same figures as the CLI's --report (the library builds them); the CLI adds the
        // input's path, the files written and their verification.
        spaceframe::CuttingOptions cut;
        cut.node_diameter = node_diameter;
        cut.strut_diameter = strut_diameter;
        cut.length_tolerance = length_tolerance;
        const spaceframe::CuttingList cuts =
            spaceframe::cutting_list(mesh.mesh, r.dual.points, r.dual.faces, r.struts, cut);
        json j;
        j["input"] = {{"stats", to_json(compute_mesh_stats(mesh.mesh))}};
        j.update(spaceframe::report_json(r, o, cut, cuts));
        j["status"] = "ok";
        f.report = to_python(j);
        return f;
      },
      py::arg("mesh"), py::arg("offset"), py::arg("boundary") = "closed", py::arg("w_pos") = 1.0,
      py::arg("w_norm") = 0.1, py::arg("w_off") = 1.0, py::arg("w_fair") = 0.1, py::arg("w_smo") = 0.1,
      py::arg("merge_distance") = 0.0, py::arg("tolerance") = 1e-9, py::arg("node_diameter") = 0.0,
      py::arg("strut_diameter") = 0.0, py::arg("length_tolerance") = 0.0, py::arg("progress") = py::none(),
      R"doc(Dual-layer space frame with planar faces (Chapter 5), like `facet spaceframe`.

  mesh: the primal layer, a triangle mesh. offset: preferred layer distance H (input units, > 0).
  boundary: "closed" (dual faces of the boundary vertices too) or "open" (the dissertation's layer).
  w_pos, w_norm, w_off, w_fair, w_smo: energy weights (unit-box frame).
  merge_distance: adjacent dual nodes closer than this (input units) are merged (0: the
  default threshold, 0.01 x the mean primal edge, as the CLI's --merge-close 0).
  tolerance: largest k-gon planarity accepted for the dual faces.
  node_diameter, strut_diameter, length_tolerance: part sizes of the cutting list (input units;
  0: none), as the CLI's options of those names.
Returns a SpaceFrame (arrays of nodes, faces, struts, planes, and the report: the same dict as
the CLI's --report but for the input's path, the files written and their verification).)doc");
}

}  // namespace facet::python
