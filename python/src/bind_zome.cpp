// facet.zome: Zome models in exact arithmetic (Chapter 8) over facet_zome: read, write, check,
// bill of materials; approx (Chapter 9, facet_zome_approx) and panel (Chapter 10,
// facet_zome_panel) over their library entry functions and report builders.
#include <omp.h>

#include <map>
#include <optional>

#include "common.h"
#include "facet/core/errors.h"
#include "facet/zome/io.h"
#include "facet/zome/model.h"
#include "facet/zome/system.h"
#include "facet/zome_approx/report.h"
#include "facet/zome_panel/prepare.h"
#include "facet/zome_panel/report.h"

namespace facet::python {

namespace {

struct Model {
  zome::ZomeModel model;
};

std::vector<double> doubles(const py::object& o) {
  return o.is_none() ? std::vector<double>{} : o.cast<std::vector<double>>();
}

void bind_approx(py::module_& m);
void bind_panel(py::module_& m);

}  // namespace

void bind_zome(py::module_& m) {
  py::class_<Model>(m, "ZomeModel", "A Zome model: exact nodes, struts (Zome vectors) and faces.")
      .def_property_readonly("nodes", [](const Model& z) {
        py::array_t<double> out({static_cast<py::ssize_t>(z.model.nodes.size()), py::ssize_t(3)});
        auto a = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < z.model.nodes.size(); ++i) {
          const auto w = z.model.transform.apply(z.model.nodes[i]);
          for (int k = 0; k < 3; ++k) a(static_cast<py::ssize_t>(i), k) = w[k];
        }
        return out;
      }, "Node positions in world coordinates (the model's similarity transform applied), float64 (n, 3).")
      .def_property_readonly("nodes_exact", [](const Model& z) {
        py::array_t<long long> out({static_cast<py::ssize_t>(z.model.nodes.size()), py::ssize_t(6)});
        auto a = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < z.model.nodes.size(); ++i) {
          const auto c = z.model.nodes[i].integers();
          for (int k = 0; k < 6; ++k) a(static_cast<py::ssize_t>(i), k) = c[k];
        }
        return out;
      }, "Exact node coordinates in the Zome frame: 6 integers (a0..a5), x = (a0 phi + a1) / 2, ...")
      .def_property_readonly("struts", [](const Model& z) {
        py::array_t<long long> out({static_cast<py::ssize_t>(z.model.struts.size()), py::ssize_t(2)});
        auto a = out.mutable_unchecked<2>();
        for (std::size_t i = 0; i < z.model.struts.size(); ++i) {
          a(static_cast<py::ssize_t>(i), 0) = z.model.struts[i].a;
          a(static_cast<py::ssize_t>(i), 1) = z.model.struts[i].b;
        }
        return out;
      }, "Struts as node index pairs, int64 (k, 2).")
      .def_property_readonly("strut_parts", [](const Model& z) {
        std::vector<std::string> parts;
        const auto& sys = zome::zome_system();
        for (const auto& s : z.model.struts)
          parts.push_back(s.vector < 0 ? "" : sys.vector(s.vector).part_code);
        return parts;
      }, "Zometool part code of each strut (\"B1\", \"Y2\", \"R3\", ...; \"\" if not a Zome vector).")
      .def_property_readonly("faces", [](const Model& z) { return z.model.faces; }, "Faces as node loops.")
      .def("__repr__", [](const Model& z) {
        return "<facet.zome.ZomeModel " + std::to_string(z.model.nodes.size()) + " nodes, " +
               std::to_string(z.model.struts.size()) + " struts, " + std::to_string(z.model.faces.size()) + " faces>";
      });

  m.def("read", [](const std::string& path) {
        py::gil_scoped_release release;
        return Model{zome::read_model(path)};
      }, py::arg("path"), "Reads a Zome model (.zome.json, .vef, .mesh.json); strict and exact.");
  m.def("write", [](const std::string& path, const Model& z) {
        py::gil_scoped_release release;
        zome::write_model(path, z.model);
      }, py::arg("path"), py::arg("model"),
      "Writes a model atomically in the format of the extension (.zome.json, .vef, .mesh.json, .obj, .csv, .ply, .off).");
  m.def("check", [](Model& z, bool recover_faces) {
        zome::CheckOptions o;
        o.recover_faces = recover_faces;
        zome::CheckResult r;
        {
          py::gil_scoped_release release;
          r = zome::check_model(z.model, o);
        }
        return to_python(r.to_json(true));
      }, py::arg("model"), py::arg("faces") = false,
      "The exact check of `facet zome check` as a dict (\"valid\", \"issues\", struts by part, faces, ...). "
      "faces=True recovers triangle and quad faces when the model has none (they are added to the model).");
  m.def("bom", [](const Model& z) {
        py::dict parts;
        std::map<std::string, int> counts;
        const auto& sys = zome::zome_system();
        for (const auto& s : z.model.struts)
          if (s.vector >= 0) ++counts[sys.vector(s.vector).part_code];
        counts[zome::kBallPartCode] = static_cast<int>(z.model.nodes.size());
        for (const auto& [code, n] : counts) parts[py::str(code)] = n;
        return parts;
      }, py::arg("model"), "Bill of materials: Zometool part code -> count (struts by colour and length, and balls).");
  bind_approx(m);
  bind_panel(m);
}

namespace {

void bind_approx(py::module_& m) {
  const zome_approx::ApproxOptions d;  // the defaults, as the CLI's
  m.def(
      "approx",
      [](const Mesh& mesh, const py::object& b1, const py::object& nodes, const py::object& init,
         double time_limit, std::uint64_t seed, int threads, double w_distance, double w_orientation,
         double w_fairing, double w_complexity, double n_target, double inner_dmin, double inner_dmax,
         double inner_fmax, double outer_dmin, double outer_dmax, double outer_fmax, double t0,
         double t_min, double alpha, bool allow_intersections, std::uint64_t max_proposals,
         const py::object& progress) {
        zome_approx::ApproxOptions o;
        if (!b1.is_none() && !nodes.is_none()) throw InputError("zome.approx: give b1 or nodes, not both");
        if (!init.is_none() && !(b1.is_none() && nodes.is_none()))
          throw InputError("zome.approx: init excludes b1 and nodes");
        if (!b1.is_none()) {
          o.b1 = b1.cast<double>();
          if (!(o.b1 > 0)) throw InputError("zome.approx: b1 must be > 0");
        }
        if (!nodes.is_none()) {
          o.nodes = nodes.cast<int>();
          if (o.nodes < 8) throw InputError("zome.approx: nodes must be >= 8");
        }
        if (!init.is_none()) o.init = init.cast<const Model&>().model;
        if (threads < 0) throw InputError("zome.approx: threads must be >= 0");
        o.anneal.time_limit = time_limit;
        o.anneal.seed = seed;
        o.anneal.threads = threads > 0 ? threads : omp_get_max_threads();
        o.weights.w_distance = w_distance;
        o.weights.w_orientation = w_orientation;
        o.weights.w_fairing = w_fairing;
        o.weights.w_complexity = w_complexity;
        o.weights.n_target = n_target;
        o.weights.inner = {inner_dmin, inner_dmax, inner_fmax};
        o.weights.outer = {outer_dmin, outer_dmax, outer_fmax};
        o.anneal.t0 = t0;
        o.anneal.t_min = t_min;
        o.anneal.alpha = alpha;
        o.anneal.reject_intersections = !allow_intersections;
        o.anneal.max_proposals = max_proposals;
        auto r = with_stop(progress, [&](Progress& p, const std::atomic<bool>& stop) {
          o.anneal.stop = &stop;
          if (threads > 0) omp_set_num_threads(threads);  // this worker thread's regions only
          return zome_approx::approximate(mesh.mesh, o, p);
        });
        if (!r.check.valid)
          throw SolverError("internal: the result fails zome check: " +
                            (r.check.issues.empty() ? std::string() : r.check.issues[0].message));
        py::object report = to_python(zome_approx::report_json(r, o, init.is_none() ? "" : "model"));
        return py::make_tuple(Model{std::move(r.model)}, report);
      },
      py::arg("mesh"), py::arg("b1") = py::none(), py::arg("nodes") = py::none(), py::arg("init") = py::none(),
      py::arg("time_limit") = d.anneal.time_limit, py::arg("seed") = d.anneal.seed, py::arg("threads") = 0,
      py::arg("w_distance") = d.weights.w_distance, py::arg("w_orientation") = d.weights.w_orientation,
      py::arg("w_fairing") = d.weights.w_fairing, py::arg("w_complexity") = d.weights.w_complexity,
      py::arg("n_target") = d.weights.n_target, py::arg("inner_dmin") = d.weights.inner.d_min,
      py::arg("inner_dmax") = d.weights.inner.d_max, py::arg("inner_fmax") = d.weights.inner.f_max,
      py::arg("outer_dmin") = d.weights.outer.d_min, py::arg("outer_dmax") = d.weights.outer.d_max,
      py::arg("outer_fmax") = d.weights.outer.f_max, py::arg("t0") = d.anneal.t0,
      py::arg("t_min") = d.anneal.t_min, py::arg("alpha") = d.anneal.alpha,
      py::arg("allow_intersections") = false, py::arg("max_proposals") = d.anneal.max_proposals,
      py::arg("progress") = py::none(),
      R"doc(Zome mesh of the input's genus approximating a closed surface (Chapter 9), like
`facet zome approx`: voxel start (Section 9.2), then the parallel simulated annealing of
Algorithm 9.1 with the Section 9.4 energy and the seven operators of Section 9.5.

  mesh: closed, connected 2-manifold triangle mesh (input units).
  Scale, one of: b1: medium blue strut length in input units (the voxel size, Section 9.2);
      nodes: pick b1 for about this many initial nodes; init: a closed ZomeModel to start from
      instead of the voxelization (its transform places it on the input).
  time_limit: seconds of annealing (default 300; <= 0: until T < t_min; the last tenth is a
      quench at t_min). max_proposals: stop after this many proposals (0: no limit).
  seed (default 1) and threads (0: all cores): with threads=1 and the same seed (and a
      proposal limit rather than the clock ending it) a run is reproducible.
  w_distance (30), w_orientation (100), w_fairing (5), w_complexity (1): the weights w_d, w_o,
      w_f, w_c (Section 9.6's but w_d, which is 10 there); n_target: N_target (0: the initial
      node count).
  inner_dmin, inner_dmax (b0), inner_fmax and outer_*: the forbidden zones inside and outside
      the surface (Section 9.4; defaults 1/3, 1.5, 35 and 1/3, 2.5, 15).
  t0: initial temperature (0: 0.1 Stdev(dE), Section 9.6); t_min (1e-3; Section 9.6: 1e-5);
      alpha (0.999995): cooling factor per accepted move. w_distance=10, t_min=1e-5 give
      Section 9.6's values (the CLI's `--preset dissertation`). allow_intersections: do not
      reject moves whose faces intersect others (Section 9.6 as printed).
  progress: callable(stage, fraction) ("scale", "voxelize", "anneal", "verify").
Returns (ZomeModel, report): the report of `facet zome approx --report` without the file names
(options, similarity, genus, voxelization, initial_model, model, energy, energy_series,
operators, annealing, distance, intersections, check, timings in seconds, status).
Raises TopologyError (not closed, not manifold), InputError, SolverError (no voxel model of
the input's genus at this scale); Ctrl-C stops the annealing and raises KeyboardInterrupt.)doc");
}

void bind_panel(py::module_& m) {
  const zome_panel::PanelOptions d;  // the defaults, as the CLI's
  m.def(
      "panel",
      [](const Mesh& mesh, const py::object& b1, const py::object& faces, const std::string& mode,
         const py::object& plane, int plane_type, const py::object& start, double alpha, int max_depth,
         int branching, int fill_budget, double repair_radius, int repair_radius_steps, double repair_band,
         int repair_tabu, int max_repairs_per_place, double min_coverage, double repair_shuffle, double repair_lead, std::uint64_t seed, const py::object& cut_plane,
         const py::object& component, bool fill_holes, bool cut_seams, double time_limit, bool check,
         int threads, const py::object& progress) {
        zome_panel::PanelOptions p;
        p.b1 = b1.is_none() ? 0 : b1.cast<double>();
        p.target_faces = faces.is_none() ? 0 : faces.cast<int>();
        zome_panel::set_mode(p, mode, doubles(plane), plane_type, doubles(start));
        p.alpha = alpha;
        p.max_depth = max_depth;
        p.branching = branching;
        p.fill_budget = fill_budget;
        p.repair_radius = repair_radius;
        p.repair_radius_steps = repair_radius_steps;
        p.repair_band = repair_band;
        p.repair_tabu = repair_tabu;
        p.max_repairs_per_place = max_repairs_per_place;
        p.min_coverage = min_coverage;
        p.repair_shuffle = repair_shuffle;
        p.repair_lead = repair_lead;
        p.seed = seed;
        p.time_limit = time_limit;
        if (threads < 0) throw InputError("zome.panel: threads must be >= 0");
        p.threads = threads;
        // Section 10.5: make the input a disk first (zome_panel/prepare.h), as the CLI.
        const zome_panel::PatchPreparation prep = zome_panel::preparation_from(
            component.is_none() ? std::string() : component.cast<std::string>(), doubles(cut_plane), fill_holes,
            cut_seams);
        std::optional<zome_panel::PreparedPatch> prepared;
        if (prep.any()) prepared = zome_panel::prepare_patch(mesh.mesh, prep);
        const PolyMesh& patch = prepared ? prepared->mesh : mesh.mesh;
        zome_panel::require_disk(patch, "zome.panel");
        auto r = with_stop(progress, [&](Progress& pr, const std::atomic<bool>& stop) {
          p.stop = &stop;
          if (threads > 0) omp_set_num_threads(threads);  // this worker thread's regions only
          return zome_panel::panel_surface(patch, p, pr);
        });
        json j;
        if (prepared) j["preparation"] = prepared->to_json();
        j.update(zome_panel::report_json(r, p));
        if (check) {
          zome_panel::PanelVerification v;
          {
            py::gil_scoped_release release;
            v = zome_panel::verify_paneling(r, p);
          }
          j["verification"] = v.report;
          if (!v.failure.empty()) raise_solver_error(v.failure, std::move(j));
        }
        return py::make_tuple(Model{std::move(r.model)}, to_python(j));
      },
      py::arg("mesh"), py::arg("b1") = py::none(), py::arg("faces") = py::none(), py::arg("mode") = "free",
      py::arg("plane") = py::none(), py::arg("plane_type") = d.plane_type, py::arg("start") = py::none(),
      py::arg("alpha") = d.alpha, py::arg("max_depth") = d.max_depth, py::arg("branching") = d.branching,
      py::arg("fill_budget") = d.fill_budget, py::arg("repair_radius") = d.repair_radius,
      py::arg("repair_radius_steps") = d.repair_radius_steps, py::arg("repair_band") = d.repair_band,
      py::arg("repair_tabu") = d.repair_tabu, py::arg("max_repairs_per_place") = d.max_repairs_per_place,
      py::arg("min_coverage") = d.min_coverage,
      py::arg("repair_shuffle") = d.repair_shuffle, py::arg("repair_lead") = d.repair_lead, py::arg("seed") = d.seed,
      py::arg("cut_plane") = py::none(), py::arg("component") = py::none(), py::arg("fill_holes") = false,
      py::arg("cut_seams") = false, py::arg("time_limit") = d.time_limit, py::arg("check") = true,
      py::arg("threads") = 0, py::arg("progress") = py::none(),
      R"doc(Panel a disk-topology patch with planar convex Zometool panels (Chapter 10), like
`facet zome panel`: a harmonic field of arrival times orders an advancing front whose segments
are filled optimally (Algorithm 10.1) with panels of P (29 triangles, 118 quads, Section 8.1).

  mesh: a disk-topology triangle patch (one boundary loop; input units).
  Scale, one of: b1: world length of the medium blue strut (input units); faces: target panel
      count (b1 = sqrt(area / (0.3 faces)); the count comes out within about 1.5x of it).
  mode: "free" (default) or "symmetry" (Section 10.3): mirror-symmetric about plane =
      (x, y, z, nx, ny, nz), aligned with a Zome plane of plane_type 1 (blue normal, default),
      2 (red) or 3 (yellow).
  start: (x, y, z) where the growing starts (projected onto the patch; None: the harmonic
      centre, Section 10.2).
  alpha (2/3): Cost = (1 - alpha) E_close + alpha E_orient (Section 10.4); max_depth (5):
      panels per segment filling; branching (24): panels tried per active strut; fill_budget
      (3000): recursion steps per segment filling; repair_radius (1): the k-th deadlock repair
      in a place deletes the panels within min(max(1, k - repair_tabu), repair_radius_steps) x
      this x b2 (repair_radius_steps 4); repair_tabu (2): the 2nd .. (this + 1)-th repair in a
      place keeps the radius and forbids one more ring of panels around the segment (0: the
      radius grows at every repair); max_repairs_per_place (4): a place is given up (left
      open) after this + repair_tabu repairs; min_coverage (0.9): the status is "complete" only
      if Z covers this fraction of the patch's area, else "low_coverage"; repair_band (0: off): panels more than k x this panel
      depths behind the segment are kept; repair_shuffle, repair_lead (0: off) reorder the re-fill
      near a failed place (random under seed, 1; the failed place first, last if negative);
      time_limit: seconds (0: none), then the
      largest valid partial paneling is returned (status "time_limit").
  Input preparation (Section 10.5, as the CLI's options; applied in this order): cut_plane =
      (x, y, z, nx, ny, nz) keeps the faces in front of the plane; component="largest" keeps
      the largest component (after splitting non-manifold vertices into their fans);
      fill_holes closes every boundary loop but the longest by a fan; cut_seams cuts a patch
      with several boundary loops open along the shortest paths between them. The report's
      "preparation" section says what was done.
  check: the independent exact check of the result (check_paneling, zome check, mirror
      symmetry); False skips it (CLI --no-check). threads: OpenMP threads (0: all cores).
      The growing is deterministic (the same seed gives the same result).
  progress: callable(stage, fraction) ("field", "grow", "stats").
Returns (ZomeModel, report): the report of `facet zome panel --report` without the file names
(preparation if any, options, result with Table 10.1's columns and timings, mode_table_10_1, panels_by_type,
verification, status). Raises TopologyError (not a disk), InputError, SolverError (the result
failed the independent check; its `report` attribute holds the report); Ctrl-C stops the growing and raises KeyboardInterrupt.)doc");
}

}  // namespace

}  // namespace facet::python
