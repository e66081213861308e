// facet.pointfold: anti-diversification of point-folded elements (Chapter 7) over facet_pointfold.
#include <cmath>

#include "common.h"
#include "facet/core/errors.h"
#include "facet/pointfold/report.h"

namespace facet::python {

namespace {

struct PointFold {
  py::array_t<double> apexes;       // (m, 3) apex per input triangle
  py::array_t<long long> die;       // (m,) die id per triangle
  py::array_t<double> die_angles;   // (d, 3) apex angle triplet per die, radians
  py::array_t<double> heights, prescribed_heights;  // (m,)
  py::array_t<bool> valid;          // (m,) valid(T, apex)
  std::string elements_csv, dies_csv;
  py::object report;
};

PointFold make_pointfold(const pointfold::PointfoldRun& run, py::object report) {
  const auto& r = run.result;
  PointFold f;
  const auto n = static_cast<py::ssize_t>(r.elements.size());
  f.apexes = py::array_t<double>({n, py::ssize_t(3)});
  f.die = py::array_t<long long>(n);
  f.heights = py::array_t<double>(n);
  f.prescribed_heights = py::array_t<double>(n);
  f.valid = py::array_t<bool>(n);
  auto ap = f.apexes.mutable_unchecked<2>();
  auto di = f.die.mutable_unchecked<1>();
  auto he = f.heights.mutable_unchecked<1>();
  auto pr = f.prescribed_heights.mutable_unchecked<1>();
  auto va = f.valid.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& e = r.elements[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; ++k) ap(i, k) = e.apex[k];
    di(i) = e.die;
    he(i) = e.height;
    pr(i) = run.options.face_heights.empty() ? run.options.validity.height : run.options.face_heights[e.face];
    va(i) = e.valid;
  }
  f.die_angles = py::array_t<double>({static_cast<py::ssize_t>(r.dies.size()), py::ssize_t(3)});
  auto an = f.die_angles.mutable_unchecked<2>();
  for (std::size_t d = 0; d < r.dies.size(); ++d)
    for (int k = 0; k < 3; ++k) an(static_cast<py::ssize_t>(d), k) = r.dies[d].angles[k];
  f.elements_csv = run.elements_csv;
  f.dies_csv = run.dies_csv;
  f.report = std::move(report);
  return f;
}

}  // namespace

void bind_pointfold(py::module_& m) {
  py::class_<PointFold>(m, "PointFold", "Point-folded elements: one pyramid per triangle, cut from few dies.")
      .def_readonly("apexes", &PointFold::apexes, "Apex per input triangle, float64 (m, 3), input units.")
      .def_readonly("die", &PointFold::die, "Die id per input triangle, int64 (m,).")
      .def_readonly("die_angles", &PointFold::die_angles, "Apex angle triplet of each die (radians), float64 (d, 3).")
      .def_readonly("heights", &PointFold::heights, "Apex height above the base per triangle, float64 (m,), input units.")
      .def_readonly("prescribed_heights", &PointFold::prescribed_heights,
                    "Prescribed height h_T per triangle (the option's, or the ISF height field's), float64 (m,).")
      .def_readonly("valid", &PointFold::valid, "valid(T, apex) per triangle (false only for custom elements of empty validity volumes).")
      .def_readonly("elements_csv", &PointFold::elements_csv, "elements.csv of `facet pointfold`, as text.")
      .def_readonly("dies_csv", &PointFold::dies_csv, "dies.csv of `facet pointfold`, as text.")
      .def_readonly("report", &PointFold::report, "The report of `facet pointfold --report` (dict).")
      .def("__repr__", [](const PointFold& f) {
        return "<facet.PointFold " + std::to_string(f.die.size()) + " elements, " +
               std::to_string(f.die_angles.shape(0)) + " dies>";
      });

  m.def(
      "pointfold",
      [](const Mesh& mesh, const py::object& height, double height_rel, const py::object& tolerance,
         double tolerance_rel, bool collision_prevention, const py::object& centricity,
         const py::object& centricity_rel, const std::string& center, const py::object& isf,
         const std::string& memory, int max_level, int prism_level, int phase_one_level,
         std::uint64_t search_budget, double split_margin, int dissolve, bool allow_custom,
         const py::object& progress) {
        pointfold::require_pointfold_input(mesh.mesh, "pointfold");
        pointfold::PointfoldSettings s;
        s.height = height.is_none() ? -1 : height.cast<double>();
        s.height_rel = height_rel;
        s.tolerance = tolerance.is_none() ? -1 : tolerance.cast<double>();
        s.tolerance_rel = tolerance_rel;
        s.collision_prevention = collision_prevention;
        s.centricity = centricity.is_none() ? -1 : centricity.cast<double>();
        s.centricity_rel = centricity_rel.is_none() ? -1 : centricity_rel.cast<double>();
        if (!centricity.is_none() && !centricity_rel.is_none())
          throw InputError("pointfold: give centricity or centricity_rel, not both");
        s.center = center;
        if (!isf.is_none()) s.isf = isf.cast<std::vector<double>>();
        s.memory = memory;
        s.max_level = max_level;
        s.prism_level = prism_level;
        s.phase_one_level = phase_one_level;
        s.search_budget = search_budget;
        s.split_margin = split_margin;
        s.dissolve_max = dissolve;
        for (double v : {s.height_rel, s.tolerance_rel})
          if (!(v >= 0)) throw InputError("pointfold: relative height and tolerance must be >= 0");
        const pointfold::RationalizeOptions ro = pointfold::rationalize_options(s, mesh.mesh);
        auto run = with_progress(progress, [&](Progress& p) {
          return pointfold::run_pointfold(mesh.mesh, ro, allow_custom, p);
        });
        json j = pointfold::report_json(mesh.mesh, run);
        if (!run.fabrication.buildable()) raise_solver_error(pointfold::failure_message(run), std::move(j));
        j["status"] = "ok";
        return make_pointfold(run, to_python(j));
      },
      py::arg("mesh"), py::arg("height") = py::none(), py::arg("height_rel") = 0.2,
      py::arg("tolerance") = py::none(), py::arg("tolerance_rel") = 0.02,
      py::arg("collision_prevention") = true, py::arg("centricity") = py::none(),
      py::arg("centricity_rel") = py::none(), py::arg("center") = "incenter", py::arg("isf") = py::none(),
      py::arg("memory") = "2G", py::arg("max_level") = 15, py::arg("prism_level") = 7,
      py::arg("phase_one_level") = 5, py::arg("search_budget") = 2000, py::arg("split_margin") = 0.0,
      py::arg("dissolve") = 3, py::arg("allow_custom") = false, py::arg("progress") = py::none(),
      R"doc(Point-folded elements with few distinct dies (Chapter 7), like `facet pointfold`.

  mesh: a triangle mesh (input units throughout).
  height: apex height (default None: height_rel = 0.2 times the mean edge length).
  tolerance: allowed deviation from the height (default None: tolerance_rel = 0.02 of the height).
  collision_prevention: CP clipping planes (Section 7.5, default True); False: base-orthogonal.
  centricity: CC radius, apex within it of the normal line through `center` ("incenter" or
      "barycenter"); centricity_rel: the radius relative to the mean edge length (None: CC off).
  isf: (min, max) ISF draw angles in degrees (Section 7.5; None: off); the heights then follow
      the ISF height field.
  memory: resident-set budget ("2G", "500M"), phase I depth and caches (Section 7.3); changes
      the run time only. max_level (15), prism_level (7), phase_one_level (5): octree, parachute
      and breadth-first depths (Section 7.2). search_budget (2000): cells a greedy round visits
      without improvement (0: exhaustive). split_margin (0): sub-prism split margin.
  dissolve (3): dies of at most this many triangles dissolved into others.
  allow_custom: accept custom elements (triangles of empty validity volumes); without it they
      raise SolverError naming them (its `report` attribute holds the report).
  progress: callable(stage, fraction).
Returns a PointFold: apexes, die, die_angles (radians), heights, prescribed_heights, valid,
elements_csv, dies_csv (the CLI's tables) and report (the CLI's --report: input statistics,
options, verification, fabrication, custom_elements, result, timings). Every element is checked
by the independent verification (re-derived from the tables) before it is returned.)doc");
}

}  // namespace facet::python
