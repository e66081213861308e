// `facet spaceframe` (Chapter 5): dual-layer space frame with planar faces. Parse, call the
// library, write the layers, struts and cutting lists, verify from the written files, report.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include "cli.h"
#include "cli_solver.h"
#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/core/metrics.h"
#include "facet/core/stats.h"
#include "facet/spaceframe/output.h"
#include "facet/spaceframe/report.h"
#include "facet/spaceframe/spaceframe.h"

namespace facet {
namespace {

namespace fs = std::filesystem;

struct SpaceFrameCli {
  cli::CommonOptions common;
  std::string input, outdir;
  spaceframe::SpaceFrameOptions o;
  cli::SolverCli solver;
  std::string boundary = "closed";
  spaceframe::CuttingOptions cut;
  double min_strut_fraction = spaceframe::FabricationLimits{}.min_strut_fraction;
  bool no_warm_start = false, no_vertex = false, no_face = false, no_edge = false,
       all_edge_rows = false, no_merge = false, allow_self_intersections = false,
       allow_close_nodes = false, allow_short_struts = false, no_dual_repair = false;
};

/// The library's options from the parsed flags.
spaceframe::SpaceFrameOptions library_options(SpaceFrameCli& c) {
  spaceframe::SpaceFrameOptions o = c.o;
  c.solver.finish();
  o.solver = c.solver.solver;
  o.vertex_constraints = !c.no_vertex;
  o.face_constraints = !c.no_face;
  o.edge_constraints = !c.no_edge;
  o.edge_active_set = !c.all_edge_rows;
  o.warm_start = !c.no_warm_start;
  o.merge = !c.no_merge;
  o.repair_dual_faces = !c.no_dual_repair;
  o.boundary = c.boundary == "open" ? spaceframe::BoundaryMode::Open : spaceframe::BoundaryMode::Closed;
  return o;
}

/// The library's options and the verification's (the CLI's alone).
json options_json(const SpaceFrameCli& c, const spaceframe::SpaceFrameOptions& o) {
  json opts = spaceframe::options_json(o, c.cut);
  opts["min_strut_fraction"] = c.min_strut_fraction;
  opts["allow_self_intersections"] = c.allow_self_intersections;
  opts["allow_close_nodes"] = c.allow_close_nodes;
  opts["allow_short_struts"] = c.allow_short_struts;
  opts["ipopt"] = c.solver.ipopt;
  return opts;
}

/// Independent verification from the written files; a failed check removes the files (or, with
/// --keep-partial, keeps them under "rejected." names) and throws SolverError.
spaceframe::FileVerification verify_files(const SpaceFrameCli& c, const spaceframe::SpaceFrameOptions& o,
                                          const spaceframe::SpaceFrameResult& r,
                                          const spaceframe::SpaceFrameFiles& files, json& q,
                                          json& report) {
  std::vector<std::string> allowed;
  if (c.allow_self_intersections) allowed.insert(allowed.end(), {"simple_dual_faces", "no_dual_self_intersections"});
  if (c.allow_close_nodes) allowed.push_back("distinct_nodes");
  if (c.allow_short_struts) allowed.push_back("strut_length");
  spaceframe::FabricationLimits lim;
  lim.min_node_distance = std::max(r.merge_distance_used, c.cut.node_diameter);
  lim.min_strut_fraction = c.min_strut_fraction;
  lim.planarity_tolerance = o.planarity_tolerance;
  spaceframe::FileVerification v = spaceframe::verify_space_frame_files(
      files, o.boundary, o.solver.constraint_tolerance, lim, allowed);
  q["verification_from_files"] = {{"dual_face_planarity", to_json(v.dual_face_planarity)},
                                  {"inequalities", spaceframe::inequalities_json(v.inequalities)}};
  report["fabrication"] = v.fabrication.to_json();
  report["fabrication"]["min_node_distance"] = lim.min_node_distance;
  report["fabrication"]["min_strut_fraction"] = lim.min_strut_fraction;
  return v;
}

/// A result that fails its check is not a result: remove what was written, or, with
/// --keep-partial, keep it under clearly named "rejected." names for inspection.
[[noreturn]] void reject_files(const SpaceFrameCli& c, const spaceframe::SpaceFrameFiles& files,
                               const std::string& problem, json& report) {
  json kept = json::array();
  for (const fs::path& p : files.all()) {
    std::error_code ec;
    if (c.solver.keep_partial) {
      const fs::path rejected = fs::path(c.outdir) / ("rejected." + p.filename().string());
      fs::rename(p, rejected, ec);
      if (!ec) kept.push_back(rejected.string());
    } else {
      fs::remove(p, ec);
    }
  }
  report["files_written"] = kept;
  throw SolverError("spaceframe: " + problem);
}

int run_spaceframe(SpaceFrameCli& c, json& report) {
  cli::check_outputs({}, {c.outdir}, c.input);
  Progress progress = cli::stderr_progress("spaceframe", c.common);
  const spaceframe::SpaceFrameOptions o = library_options(c);

  Stopwatch clock;
  progress("read", -1, c.input);
  MeshReadInfo info;
  const PolyMesh mesh = read_mesh(c.input, &info);
  report["input"] = {{"path", c.input},
                     {"stats", to_json(compute_mesh_stats(mesh))},
                     {"unused_vertices_dropped", info.unused_vertices}};
  json t = {{"read", clock.seconds()}};
  report["options"] = options_json(c, o);

  spaceframe::SpaceFrameResult r = spaceframe::build_space_frame(mesh, o, progress);
  // The cutting list first: bad part sizes are input errors, found before anything is written.
  const spaceframe::CuttingList cuts =
      r.success ? spaceframe::cutting_list(mesh, r.dual.points, r.dual.faces, r.struts, c.cut)
                : spaceframe::CuttingList{};
  // The result's figures as the library states them (the Python API's report holds the same).
  json figures = spaceframe::report_json(r, o, c.cut, cuts);
  json q = figures["quality"], frame = figures.contains("frame") ? figures["frame"] : json();
  t.update(figures["times"]);
  for (const char* key : {"solver", "solver_after_merge", "energies", "normalization_scale", "separation",
                          "solver_accepted_without_optimality", "polish"})
    if (figures.contains(key)) report[key] = figures[key];
  auto store = [&] {
    report["quality"] = q;
    report["times"] = t;
  };
  store();
  {
    std::error_code ec;
    fs::create_directories(c.outdir, ec);
    if (ec || !fs::is_directory(c.outdir))
      throw IoError(c.outdir + ": cannot create the output folder (" + ec.message() + ")");
  }
  const fs::path dir = c.outdir;
  const spaceframe::SpaceFrameFiles files(dir);
  if (!r.success)
    cli::fail_keeping_partial(c.solver, dir / "dual.partial.obj",
                              [&](const fs::path& p) { write_polygon_soup(p, r.dual); }, report,
                              "spaceframe: " + r.status);

  clock.restart();
  progress("write", -1, c.outdir);
  spaceframe::write_space_frame(files, mesh, r, o.boundary, cuts);
  for (const auto& p : files.all()) cli::record_output(report, p);
  t["write"] = clock.seconds();
  report["frame"] = frame;

  clock.restart();
  progress("verify", -1, "planarity, inequalities and fabrication conditions from " + c.outdir);
  const spaceframe::FileVerification v = verify_files(c, o, r, files, q, report);
  t["verify"] = clock.seconds();
  store();
  if (!v.problem.empty()) reject_files(c, files, v.problem, report);
  long accepted = 0;
  for (const auto& cond : v.fabrication.conditions) accepted += cond.allowed ? cond.count : 0;
  char line[400];
  std::snprintf(line, sizeof line,
                "space frame of %zu triangles: %zu planar dual faces (planarity %.2g), %zu struts in "
                "%zu length classes, %zu close node pairs, %d merged, %ld accepted defects, %d+%d "
                "iterations, %.2f s",
                mesh.n_faces(), r.dual.faces.size(), v.dual_face_planarity.max, r.struts.size(),
                cuts.classes.size(), r.close_pairs.size(), r.merged_nodes, accepted,
                r.solve.iterations, r.solve_merged.iterations,
                r.solve.seconds_total + r.solve_merged.seconds_total);
  cli::say(c.common, line);
  return 0;
}

void register_spaceframe(CLI::App& app) {
  auto c = std::make_shared<SpaceFrameCli>();
  auto* sub = app.add_subcommand(
      "spaceframe",
      "Dual-layer space frame with planar faces (Chapter 5): planar dual layer at an offset, "
      "struts, cutting lists, no inter-layer intersections");
  sub->add_option("input", c->input, "Primal layer: triangle mesh (OBJ/OFF/PLY/STL)")->required();
  sub->add_option("-o,--output", c->outdir, "Output folder")->required();
  sub->add_option("--offset", c->o.offset, "Preferred layer offset H (input units, > 0)")->required();
  sub->add_option("--w-pos", c->o.weights.pos, "E_pos weight (nodes towards centroids + H * normal)")->capture_default_str();
  sub->add_option("--w-norm", c->o.weights.norm, "E_norm weight (plane normals towards vertex normals)")->capture_default_str();
  sub->add_option("--w-off", c->o.weights.off, "E_off weight (plane offsets towards H)")->capture_default_str();
  sub->add_option("--w-fair", c->o.weights.fair, "E_fair weight over the dual edges")->capture_default_str();
  sub->add_option("--w-smo", c->o.weights.smo, "E_smo weight over the primal 1-rings")->capture_default_str();
  sub->add_option("--clearance", c->o.clearance,
                  "Lower bound of the vertex/face inequalities (input units; 0 as in Section 5.1)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--close", c->o.close_distance,
                  "Report adjacent dual nodes closer than this (input units; 0: 0.1 x mean edge)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--merge-close", c->o.merge_distance,
                  "Merge adjacent dual nodes closer than D into one node and re-solve (0: --merge-fraction)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--merge-fraction", c->o.merge_fraction,
                  "Merge threshold as a fraction of the mean primal edge (when --merge-close is 0)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--merge-passes", c->o.merge_passes,
                  "Re-solves after merging: nodes a re-solve brings closer than the threshold are merged too")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-merge", c->no_merge, "Do not merge close nodes (Section 5.2); they then fail distinct_nodes");
  sub->add_option("--node-diameter", c->cut.node_diameter,
                  "Ball node diameter (input units): cut lengths lose sqrt(R^2 - r^2) per end (0: none)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--strut-diameter", c->cut.strut_diameter, "Round strut diameter (input units, < node diameter)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--length-tolerance", c->cut.length_tolerance,
                  "Cut lengths rounded to multiples of this for the length classes (0: exact)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--min-strut-fraction", c->min_strut_fraction,
                  "No strut shorter than this fraction of the mean strut length")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_flag("--allow-self-intersections", c->allow_self_intersections,
                "Accept non-simple (bow-tie) and intersecting dual faces knowingly");
  sub->add_flag("--allow-close-nodes", c->allow_close_nodes, "Accept adjacent dual nodes closer than the minimum distance");
  sub->add_flag("--allow-short-struts", c->allow_short_struts, "Accept struts shorter than --min-strut-fraction of the mean");
  sub->add_option("--separation-rounds", c->o.separation_rounds,
                  "Re-solves with separation rows for the pairs the exact intersection test finds (0: off)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-dual-repair", c->no_dual_repair,
                "Do not repair non-simple and intersecting dual faces (star-shape rows and re-solves)");
  sub->add_option("--star-margin", c->o.star_margin,
                  "Star-shape rows of a repaired dual face: fan triangles at least this fraction of "
                  "their value at the preferred positions")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--star-margin-step", c->o.star_margin_step,
                  "Added to a face's star margin each time it offends again")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--repair-fairing", c->o.repair_fairing,
                  "Local E_fair weight on the nodes of non-simple and intersecting dual faces (0: none)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--repair-growth", c->o.repair_growth,
                  "Factor on a node's local E_fair each time its face offends again")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--separation-margin", c->o.separation_margin,
                  "Margin of the separation rows, as a fraction of the offset")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--boundary", c->boundary,
                  "closed: dual faces of the boundary vertices too, closed by boundary edge and "
                  "corner nodes (the layer reaches the border); open: interior vertices only "
                  "(the dissertation's layer)")
      ->capture_default_str()->check(CLI::IsMember({"closed", "open"}));
  sub->add_flag("--no-warm-start", c->no_warm_start,
                "Start each lazy edge round / separation re-solve afresh (default: warm start with "
                "the last solution's point and multipliers)");
  sub->add_flag("--all-edge-rows", c->all_edge_rows,
                "Give Ipopt every edge inequality from the start (default: added lazily)");
  sub->add_flag("--no-vertex-constraints", c->no_vertex, "Experiment: drop m_j^T(x_j - v_j) >= 0");
  sub->add_flag("--no-face-constraints", c->no_face, "Experiment: drop h_i >= 0");
  sub->add_flag("--no-edge-constraints", c->no_edge, "Experiment: drop the edge inequalities");
  sub->add_option("--planarity-tol", c->o.planarity_tolerance, "Largest dual face planarity accepted")
      ->capture_default_str()->check(CLI::PositiveNumber);
  c->solver.solver = c->o.solver;
  c->solver.add(*sub, {.method = false,
                       .trace = false,
                       .mu_strategy = false,
                       .tol_help = "Ipopt's NLP tolerance",
                       .max_iter_help = "Ipopt iteration cap",
                       .time_limit_help = "Wall-clock cap per solve in seconds (0: none)",
                       .gauss_newton_help = "Experimental: omit the constraints' Hessians (no inertia corrections)",
                       .keep_partial_help = "On solver failure, write OUTDIR/dual.partial.obj; on a failed "
                                            "verification keep the outputs as OUTDIR/rejected.*"});
  cli::add_common_options(*sub, c->common);
  c->common.output_dir = &c->outdir;
  sub->callback([c] {
    if (c->common.report_path.empty()) {
      std::error_code ec;
      fs::create_directories(c->outdir, ec);
      c->common.report_path = (fs::path(c->outdir) / "report.json").string();
    }
    cli::run("spaceframe", c->common, [c](json& report) { return run_spaceframe(*c, report); });
  });
}

}  // namespace
}  // namespace facet

static facet::cli::CommandRegistrar reg(50, &facet::register_spaceframe);
