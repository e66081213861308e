// `facet planarize` (Chapter 4) and `facet dualize` (Sections 3.1, 3.4): parse, call the VTPI
// library, verify the written file independently, report.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "cli.h"
#include "cli_solver.h"
#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/core/metrics.h"
#include "facet/core/stats.h"
#include "facet/vtpi/report_json.h"
#include "facet/planar/dualize.h"
#include "facet/planar/planarize.h"
#include "facet/planar/report.h"

namespace facet {
namespace {

namespace fs = std::filesystem;

std::vector<int> read_ids(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open");
  std::vector<int> ids;
  std::string tok;
  int line = 1;
  char c;
  std::string cur;
  auto flush = [&] {
    if (cur.empty()) return;
    char* end = nullptr;
    const long v = std::strtol(cur.c_str(), &end, 10);
    if (*end != '\0' || v < 0 || v > 2000000000)
      throw InputError(file + ": not a vertex id: '" + cur + "' (line " + std::to_string(line) + ")");
    ids.push_back(static_cast<int>(v));
    cur.clear();
  };
  bool comment = false;
  while (in.get(c)) {
    if (c == '\n') { flush(); comment = false; ++line; continue; }
    if (comment) continue;
    if (c == '#') { flush(); comment = true; continue; }
    if (std::isspace(static_cast<unsigned char>(c)) || c == ',') { flush(); continue; }
    cur += c;
  }
  flush();
  return ids;
}

std::vector<double> read_numbers(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file + ": cannot open");
  std::vector<double> v;
  std::string tok;
  while (in >> tok) {
    if (tok[0] == '#') { std::getline(in, tok); continue; }
    char* end = nullptr;
    const double d = std::strtod(tok.c_str(), &end);
    if (*end != '\0' || !std::isfinite(d))
      throw InputError(file + ": not a number: '" + tok + "'");
    v.push_back(d);
  }
  return v;
}

// Colour ramp for per-face planarity: log10 from 1e-6 (blue) to 1e-1 (red).
std::array<std::uint8_t, 3> ramp(double value) {
  double t = value > 0 ? (std::log10(value) + 6.0) / 5.0 : 0.0;
  t = std::clamp(std::isfinite(t) ? t : 1.0, 0.0, 1.0);
  const double r = std::clamp(1.5 - std::abs(4 * t - 3), 0.0, 1.0);
  const double g = std::clamp(1.5 - std::abs(4 * t - 2), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::abs(4 * t - 1), 0.0, 1.0);
  return {static_cast<std::uint8_t>(255 * r), static_cast<std::uint8_t>(255 * g),
          static_cast<std::uint8_t>(255 * b)};
}

json input_json(const std::string& path, const PolyMesh& mesh, const MeshReadInfo& info) {
  json j;
  j["path"] = path;
  j["stats"] = to_json(compute_mesh_stats(mesh));
  j["unused_vertices_dropped"] = info.unused_vertices;
  return j;
}

// ------------------------------------------------------------------------------- planarize

struct PlanarizeCli {
  cli::CommonOptions common;
  std::string input, output, ply, weights = "HLL", normals = "standard", fix_file, weights_file;
  double w_pos = NAN, w_vec = NAN, w_len = NAN, w_norm = 0;
  bool fix_boundary = false, binary = false;
  double w_close = 0;
  int closeness_rounds = 3;
  double planarity_tol = 1e-9;
  int warm_start = planar::PlanarizeOptions{}.warm_start_sweeps;
  int proximal_rounds = planar::PlanarizeOptions{}.proximal_rounds;
  double proximal_weight = planar::PlanarizeOptions{}.proximal_weight;
  cli::SolverCli solver;
};

int run_planarize(PlanarizeCli& c, json& report) {
  cli::check_outputs({c.output, c.ply}, {}, c.input);
  Progress progress = cli::stderr_progress("planarize", c.common);
  c.solver.finish();
  planar::PlanarizeOptions o;
  const auto preset = planar::weight_preset(c.weights);
  if (!preset) throw InputError("--weights: expected a preset like HHH, HLL, LHL, LLH; got '" + c.weights + "'");
  o.weights.pos = std::isnan(c.w_pos) ? preset->pos : c.w_pos;
  o.weights.vec = std::isnan(c.w_vec) ? preset->vec : c.w_vec;
  o.weights.len = std::isnan(c.w_len) ? preset->len : c.w_len;
  if (o.weights.pos < 0 || o.weights.vec < 0 || o.weights.len < 0) throw InputError("weights must be >= 0");
  o.weights.norm = c.w_norm;
  o.normals = c.normals == "midpoint" ? planar::NormalInit::Midpoint : planar::NormalInit::Standard;
  o.fix_boundary = c.fix_boundary;
  if (!c.fix_file.empty()) o.fixed_vertices = read_ids(c.fix_file);
  if (!c.weights_file.empty()) o.vertex_weights = read_numbers(c.weights_file);
  o.w_close = c.w_close;
  o.closeness_rounds = c.closeness_rounds;
  o.planarity_tolerance = c.planarity_tol;
  o.warm_start_sweeps = c.warm_start;
  o.proximal_rounds = c.proximal_rounds;
  o.proximal_weight = c.proximal_weight;
  o.solver = c.solver.solver;

  Stopwatch clock;
  progress("read", -1, c.input);
  MeshReadInfo info;
  PolyMesh mesh = read_mesh(c.input, &info);
  report["input"] = input_json(c.input, mesh, info);
  const double t_read = clock.seconds();
  const json opts = {{"weights", c.weights}, {"w_pos", o.weights.pos}, {"w_vec", o.weights.vec},
                     {"w_len", o.weights.len}, {"weight_high", planar::kWeightHigh},
                     {"weight_low", planar::kWeightLow}, {"w_norm", o.weights.norm},
                     {"normals", c.normals}, {"fix_boundary", o.fix_boundary},
                     {"fix_file", c.fix_file}, {"fixed_ids_given", o.fixed_vertices.size()},
                     {"vertex_weights_file", c.weights_file}, {"closeness", o.w_close},
                     {"closeness_rounds", o.closeness_rounds},
                     {"planarity_tolerance", o.planarity_tolerance},
                     {"warm_start_sweeps", o.warm_start_sweeps},
                     {"proximal_rounds", o.proximal_rounds}, {"proximal_weight", o.proximal_weight},
                     {"solver", c.solver.to_json()}};
  report["options"] = opts;

  planar::PlanarizeResult r = planar::planarize(mesh, o, progress);

  // Local objects, stored into the report at the end: references into an ordered_json would
  // dangle when the report grows.
  // The result's figures as the library states them (the Python API's report holds the same).
  const json figures = planar::result_json(r);
  json q = figures["quality"], t = {{"read", t_read}};
  t.update(figures["times"]);
  for (const char* key : {"solver", "fixed_vertices", "warm_start_sweeps_run", "proximal_solves",
                          "normalization_scale", "energies"})
    report[key] = figures[key];

  WriteOptions wo;
  wo.binary = c.binary;
  wo.attributes.face_scalars.push_back({"planarity_before", r.face_planarity_before});
  wo.attributes.face_scalars.push_back({"planarity_after", r.face_planarity_after});
  for (double v : r.face_planarity_before) wo.attributes.face_colors.push_back(ramp(v));

  auto store = [&] {
    report["quality"] = q;
    report["times"] = t;
  };
  store();
  if (!r.success)
    cli::fail_keeping_partial(c.solver, cli::partial_path(c.output),
                              [&](const fs::path& p) { write_mesh(p, r.mesh, wo); }, report,
                              "planarize: " + r.status);

  clock.restart();
  progress("write", -1, c.output);
  write_mesh(c.output, r.mesh, wo);
  cli::record_output(report, c.output);
  std::string ply = c.ply;
  if (ply.empty() && format_from_path(c.output) != MeshFormat::Ply) {
    fs::path p = c.output;
    p.replace_filename(p.stem().string() + ".planarity.ply");
    ply = p.string();
  }
  if (!ply.empty() && ply != "none" && ply != c.output) {
    write_mesh(ply, r.mesh, wo);
    cli::record_output(report, ply);
  }
  t["write"] = clock.seconds();

  // Independent check: planarity from the written file's coordinates.
  clock.restart();
  progress("verify", -1, "planarity of " + c.output + ", surface distance to the input");
  const PolyMesh written = read_mesh(c.output);
  const PlanarityReport check = planarity(written);
  q["verified_from_file"] = to_json(check);
  const SurfaceDistance distance = surface_distance(written, mesh);
  q["surface_distance_to_input"] = to_json(distance);
  t["verify"] = clock.seconds();
  const double worst = planar::worst_planarity(check);
  q["verified_max_planarity"] = worst;
  store();
  if (!(worst <= o.planarity_tolerance)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "planarize: %s fails its planarity check (%.3g > %.3g)",
                  c.output.c_str(), worst, o.planarity_tolerance);
    throw SolverError(buf);
  }
  char line[400];
  std::snprintf(line, sizeof line,
                "planarized %zu faces: planarity %.3g -> %.3g, mean / max displacement %.3g%% / "
                "%.3g%%, Hausdorff / RMS distance to the input %.3g%% / %.3g%% of the diagonal, "
                "%d iterations, %.2f s",
                mesh.n_faces(), planar::worst_planarity(r.before), worst, 100 * r.displacement.mean,
                100 * r.displacement.max, 100 * distance.hausdorff, 100 * distance.rms, r.iterations,
                r.seconds_optimizer + r.seconds_function);
  cli::say(c.common, line);
  return 0;
}

void register_planarize(CLI::App& app) {
  auto c = std::make_shared<PlanarizeCli>();
  auto* sub = app.add_subcommand(
      "planarize",
      "Planarize a polygon mesh by VTPI (Chapter 4): same connectivity, every face planar");
  sub->add_option("input", c->input, "Input mesh (OBJ/OFF/PLY/STL)")->required();
  sub->add_option("-o,--output", c->output, "Output mesh")->required();
  sub->add_option("--weights", c->weights,
                  "Preset of (w_pos, w_vec, w_len): HLL, LHL, LLH or HHH (H = 1, L = 0.01)")
      ->capture_default_str();
  sub->add_option("--w-pos", c->w_pos, "Weight of E_pos (overrides the preset)");
  sub->add_option("--w-vec", c->w_vec, "Weight of E_vec (overrides the preset)");
  sub->add_option("--w-len", c->w_len, "Weight of E_len (overrides the preset)");
  sub->add_option("--w-norm", c->w_norm,
                  "Weight of E_norm towards the initial normals (not in Chapter 4; default 0)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--normals", c->normals, "Initial plane normals (Table 4.1)")
      ->capture_default_str()->check(CLI::IsMember({"standard", "midpoint"}));
  sub->add_flag("--fix-boundary", c->fix_boundary, "Keep boundary vertices in place");
  sub->add_option("--fix", c->fix_file, "File of vertex ids (0-based) to keep in place");
  sub->add_option("--vertex-weights", c->weights_file,
                  "File with one E_pos weight per vertex (in vertex order)");
  sub->add_option("--closeness", c->w_close,
                  "Weight of the closeness-to-input-surface term (0: off)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--closeness-rounds", c->closeness_rounds,
                  "Solves with the closeness term re-linearized in between")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--planarity-tol", c->planarity_tol,
                  "Largest planarity (delta_PQ,n / k-gon measure) accepted in the output")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--warm-start", c->warm_start,
                  "Sweeps of alternating plane fits before Ipopt (0: the dissertation's start)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--proximal", c->proximal_rounds,
                  "Experimental: proximal continuation solves on the normals before the exact one")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--proximal-weight", c->proximal_weight, "Initial weight of the proximal term")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--ply", c->ply,
                  "PLY copy with per-face planarity before/after (default: OUT.planarity.ply "
                  "unless OUT is PLY; 'none' to skip)");
  sub->add_flag("--binary", c->binary, "Binary PLY/STL output");
  c->solver.add(*sub);
  cli::add_common_options(*sub, c->common);
  sub->callback([c] {
    cli::run("planarize", c->common, [c](json& report) { return run_planarize(*c, report); });
  });
}

// -------------------------------------------------------------------------------- dualize

struct DualizeCli {
  cli::CommonOptions common;
  std::string input, output, ply, method = "vtpi";
  planar::DualizeOptions o;
  bool no_self_intersections = false, binary = false, allow_self_intersections = false;
  cli::SolverCli solver;
};

/// The dualize repair rounds and the fabrication section for the report.
json dualize_fabrication_json(const planar::DualizeResult& r) {
  json j = r.fabrication.to_json();
  json rounds = json::array();
  for (const auto& x : r.repair)
    rounds.push_back({{"offending_faces", x.faces}, {"raised_faces", x.region_faces},
                      {"local_w_fair", x.local_fairing}, {"local_w_norm", x.local_normals},
                      {"iterations", x.iterations}, {"status", x.status},
                      {"non_simple_faces_after", x.non_simple_after},
                      {"self_intersecting_pairs_after", x.pairs_after}, {"kept", x.kept}});
  const auto& by = r.offending_by_ring;
  j["repair"] = {{"rounds", rounds},
                 {"non_simple_faces_before", r.non_simple_before},
                 {"self_intersecting_pairs_before", r.pairs_before},
                 {"offending_by_ring", {{"flat", by.flat}, {"crease", by.crease}, {"smooth", by.smooth},
                                        {"flat_degrees", planar::DualizeResult::kFlatRingDegrees},
                                        {"crease_degrees", planar::DualizeResult::kCreaseRingDegrees}}}};
  return j;
}

/// "; offending faces by their vertex's 1-ring: 12 flat (...: 4, 9, ...), ..." for the error.
std::string offending_by_ring_text(const planar::DualizeResult& r) {
  const auto& by = r.offending_by_ring;
  auto ids = [](const std::vector<long>& v) {
    std::string s;
    for (std::size_t k = 0; k < std::min<std::size_t>(v.size(), 6); ++k) s += (k ? ", " : ": ") + std::to_string(v[k]);
    return v.size() > 6 ? s + ", ..." : s;
  };
  char flat[160], crease[160];
  std::snprintf(flat, sizeof flat,
                " flat (every face normal within %g deg of the vertex normal: the neighbouring "
                "tangent planes nearly coincide and do not fix the dual corners)",
                planar::DualizeResult::kFlatRingDegrees);
  std::snprintf(crease, sizeof crease, " at a crease (a face normal more than %g deg off)",
                planar::DualizeResult::kCreaseRingDegrees);
  return "; offending dual faces by their input vertex's 1-ring: " + std::to_string(by.flat.size()) + flat +
         ids(by.flat) + "; " + std::to_string(by.crease.size()) + crease + ids(by.crease) + "; " +
         std::to_string(by.smooth.size()) + " smooth" + ids(by.smooth);
}

/// Marks the defects the user accepted with --allow-self-intersections.
void allow_dual_defects(FabricationReport& f, bool allow) {
  for (auto& cond : f.conditions)
    if (cond.name == "simple_faces" || cond.name == "no_self_intersections") cond.allowed = allow;
}

json dualize_options_json(const DualizeCli& c, const planar::DualizeOptions& o) {
  json opts = {{"method", c.method}};
  opts.update(vtpi::to_json(o.weights));
  opts.update(json{{"offset", o.offset},
                   {"retry_fairing", o.retry_fairing},
                   {"retry_normals", o.retry_normals},
                   {"planarity_tolerance", o.planarity_tolerance},
                   {"tpi_singular_ratio", o.tpi_singular_ratio},
                   {"count_self_intersections", o.count_self_intersections},
                   {"repair_rounds", o.repair_rounds},
                   {"repair_star_margin", o.repair_star_margin},
                   {"repair_star_step", o.repair_star_step},
                   {"repair_fairing", o.repair_fairing},
                   {"repair_normals", o.repair_normals},
                   {"repair_growth", o.repair_growth},
                   {"repair_rings", o.repair_rings},
                   {"repair_warm_start", o.repair_warm_start},
                   {"allow_self_intersections", c.allow_self_intersections},
                   {"boundary", "closed by boundary-edge points and corner points (docs/planar.md)"}});
  if (o.method == planar::DualMethod::Vtpi) opts["solver"] = c.solver.to_json();
  return opts;
}

int run_dualize(DualizeCli& c, json& report) {
  cli::check_outputs({c.output, c.ply}, {}, c.input);
  Progress progress = cli::stderr_progress("dualize", c.common);
  c.solver.finish();
  planar::DualizeOptions o = c.o;
  o.method = c.method == "tpi" ? planar::DualMethod::Tpi : planar::DualMethod::Vtpi;
  o.count_self_intersections = !c.no_self_intersections;
  o.solver = c.solver.solver;
  for (double w : {o.weights.pos, o.weights.norm, o.weights.off, o.weights.fair, o.weights.smo, o.weights.vec, o.weights.len})
    if (!(w >= 0)) throw InputError("dualize: weights must be >= 0");

  Stopwatch clock;
  progress("read", -1, c.input);
  MeshReadInfo info;
  PolyMesh mesh = read_mesh(c.input, &info);
  report["input"] = input_json(c.input, mesh, info);
  report["options"] = dualize_options_json(c, o);
  json t;
  t["read"] = clock.seconds();

  planar::DualizeResult r = planar::dualize(mesh, o, progress);
  allow_dual_defects(r.fabrication, c.allow_self_intersections);
  if (o.count_self_intersections) report["fabrication"] = dualize_fabrication_json(r);
  // The result's figures as the library states them (the Python API's report holds the same).
  const json figures = planar::result_json(r, o.method);
  json q = figures["quality"];
  t.update(figures["times"]);
  for (const char* key : {"output", "tpi", "solver", "energies", "normalization_scale"})
    if (figures.contains(key)) report[key] = figures[key];
  auto store = [&] {
    report["quality"] = q;
    report["times"] = t;
  };
  store();

  WriteOptions wo;
  wo.binary = c.binary;
  wo.attributes.face_scalars.push_back({"planarity", r.face_planarity});
  if (!r.success)
    cli::fail_keeping_partial(c.solver, cli::partial_path(c.output),
                              [&](const fs::path& p) { write_mesh(p, r.mesh, wo); }, report,
                              "dualize: " + r.status);
  if (!r.fabrication.buildable())
    cli::fail_keeping_partial(c.solver, cli::partial_path(c.output),
                              [&](const fs::path& p) { write_mesh(p, r.mesh, wo); }, report,
                              "dualize: " + r.fabrication.summary() + " (after " +
                                  std::to_string(r.repair.size()) +
                                  " repair rounds; --allow-self-intersections accepts them)" +
                                  offending_by_ring_text(r));
  clock.restart();
  progress("write", -1, c.output);
  write_mesh(c.output, r.mesh, wo);
  cli::record_output(report, c.output);
  if (!c.ply.empty() && c.ply != "none" && c.ply != c.output) {
    write_mesh(c.ply, r.mesh, wo);
    cli::record_output(report, c.ply);
  }
  t["write"] = clock.seconds();

  clock.restart();
  progress("verify", -1, "planarity of " + c.output + ", surface distance to the input");
  const PolyMesh written = read_mesh(c.output);
  const PlanarityReport check = planarity(written);
  const MeshStats in_stats = compute_mesh_stats(mesh), out_stats = compute_mesh_stats(written);
  q["verified_from_file"] = to_json(check);
  const double worst = planar::worst_planarity(check);
  q["verified_max_planarity"] = worst;
  q["euler_characteristic_kept"] = in_stats.euler_characteristic == out_stats.euler_characteristic;
  q["surface_distance_to_input"] = to_json(surface_distance(written, mesh));
  // The fabrication conditions again, on the coordinates as written.
  FabricationReport written_fab;
  if (o.count_self_intersections) {
    written_fab = planar::verify_dual(written, o.planarity_tolerance);
    allow_dual_defects(written_fab, c.allow_self_intersections);
    report["fabrication"]["verified_from_file"] = written_fab.to_json();
  }
  t["verify"] = clock.seconds();
  store();
  if (!written_fab.buildable()) {
    std::error_code ec;
    fs::remove(c.output, ec);
    if (!c.ply.empty() && c.ply != "none" && c.ply != c.output) fs::remove(c.ply, ec);
    report["files_written"] = json::array();
    throw SolverError("dualize: " + c.output + " as written: " + written_fab.summary());
  }
  if (!(worst <= o.planarity_tolerance)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "dualize: %s fails its planarity check (%.3g > %.3g)",
                  c.output.c_str(), worst, o.planarity_tolerance);
    throw SolverError(buf);
  }
  char line[300];
  std::snprintf(line, sizeof line,
                "dual of %zu vertices / %zu faces: %zu faces, planarity %.3g, %ld self-intersecting "
                "face pairs, %ld non-simple faces%s, %zu repair rounds, %d iterations, %.2f s",
                mesh.n_vertices(), mesh.n_faces(), written.n_faces(), worst,
                r.self_intersecting_pairs, r.non_simple_faces,
                r.self_intersecting_pairs + r.non_simple_faces > 0 ? " (accepted: --allow-self-intersections)" : "",
                r.repair.size(), r.iterations, r.seconds_optimizer + r.seconds_function);
  cli::say(c.common, line);
  return 0;
}

void register_dualize(CLI::App& app) {
  auto c = std::make_shared<DualizeCli>();
  auto* sub = app.add_subcommand(
      "dualize",
      "Planar dual mesh by VTPI (Sections 3.1, 3.4): one planar face per input vertex");
  sub->add_option("input", c->input, "Input mesh (OBJ/OFF/PLY/STL)")->required();
  sub->add_option("-o,--output", c->output, "Output mesh")->required();
  sub->add_option("--method", c->method, "vtpi (variational) or tpi (classic, Section 3.1)")
      ->capture_default_str()->check(CLI::IsMember({"vtpi", "tpi"}));
  sub->add_option("--w-pos", c->o.weights.pos, "E_pos weight (preferred: face barycenters)")->capture_default_str();
  sub->add_option("--w-norm", c->o.weights.norm, "E_norm weight (preferred: input vertex normals)")->capture_default_str();
  sub->add_option("--w-off", c->o.weights.off, "E_off weight (preferred offset: --offset)")->capture_default_str();
  sub->add_option("--offset", c->o.offset, "Preferred plane offset h in input units (parallel structure)")->capture_default_str();
  sub->add_option("--w-fair", c->o.weights.fair, "E_fair weight (points towards their dual neighbours' mean)")->capture_default_str();
  sub->add_option("--w-smo", c->o.weights.smo, "E_smo weight (normal variation over the 1-ring)")->capture_default_str();
  sub->add_option("--w-vec", c->o.weights.vec, "E_vec weight over dual edges")->capture_default_str();
  sub->add_option("--w-len", c->o.weights.len, "E_len weight over dual edges")->capture_default_str();
  // Non-negative options shown with their defaults.
  const auto non_negative = [sub](const char* name, auto& value, const char* help) {
    sub->add_option(name, value, help)->capture_default_str()->check(CLI::NonNegativeNumber);
  };
  const auto positive = [sub](const char* name, auto& value, const char* help) {
    sub->add_option(name, value, help)->capture_default_str()->check(CLI::PositiveNumber);
  };
  non_negative("--retry-fairing", c->o.retry_fairing,
               "If Ipopt fails (not by a cap), solve again with this w_fair (0: no retry)");
  non_negative("--retry-normals", c->o.retry_normals, "If that fails too, solve again with this w_norm (0: no retry)");
  positive("--planarity-tol", c->o.planarity_tolerance, "Largest k-gon planarity accepted");
  positive("--tpi-singular", c->o.tpi_singular_ratio, "TPI: sigma_min/sigma_max of N below which a face is singular");
  sub->add_flag("--no-self-intersections", c->no_self_intersections,
                "Skip the self-intersection test (and so the repair and the fabrication check)");
  non_negative("--repair-rounds", c->o.repair_rounds,
               "Re-solves with E_fair/E_norm raised around non-simple or intersecting dual faces (0: off)");
  non_negative("--repair-star-margin", c->o.repair_star_margin,
               "Repair: each fan triangle of a repaired face keeps at least this fraction of its preferred area");
  non_negative("--repair-star-step", c->o.repair_star_step,
               "Repair: star margin added per round after the first");
  non_negative("--repair-fairing", c->o.repair_fairing,
               "Local E_fair weight added in the first repair round (x --repair-growth per round)");
  non_negative("--repair-normals", c->o.repair_normals,
               "Local E_norm weight added in the first repair round (x --repair-growth per round)");
  positive("--repair-growth", c->o.repair_growth, "Factor on the local weights per repair round");
  non_negative("--repair-rings", c->o.repair_rings,
               "Rings of input vertices around an offending dual face whose weights are raised");
  sub->add_flag("!--repair-cold", c->o.repair_warm_start,
                "Repair re-solves without the last solve's multipliers (cold Ipopt start)");
  sub->add_flag("--allow-self-intersections", c->allow_self_intersections,
                "Accept non-simple and intersecting dual faces knowingly (exit 0, counted in the summary)");
  sub->add_option("--ply", c->ply, "Also write a PLY with per-face planarity");
  sub->add_flag("--binary", c->binary, "Binary PLY/STL output");
  c->solver.method = "sqp";  // dualize's default (see DualizeOptions::solver)
  c->solver.add(*sub);
  cli::add_common_options(*sub, c->common);
  sub->callback([c] {
    cli::run("dualize", c->common, [c](json& report) { return run_dualize(*c, report); });
  });
}

}  // namespace

void register_vtpi(CLI::App& app) {
  register_planarize(app);
  register_dualize(app);
}

}  // namespace facet

static facet::cli::CommandRegistrar reg(30, &facet::register_vtpi);
