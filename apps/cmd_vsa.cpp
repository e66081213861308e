// `facet vsa` (Section 3.4, Figure 3.7): VSA partition with planar panels. Parse, call the
// library, verify the panels as they will be written (facet/planar/panel_check.h), write the
// panels and the coloured partition, report.
#include <cmath>
#include <filesystem>

#include "cli.h"
#include "cli_solver.h"
#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/core/metrics.h"
#include "facet/core/stats.h"
#include "facet/planar/panel_check.h"
#include "facet/planar/report.h"
#include "facet/planar/vsa.h"
#include "facet/vtpi/report_json.h"

namespace facet {
namespace {

namespace fs = std::filesystem;

struct VsaCli {
  cli::CommonOptions common;
  std::string input, output, partition, proxies = "auto";
  planar::VsaOptions o;
  cli::SolverCli solver;
  double check_planarity = 1e-8;
  bool allow_non_simple = false;
};

std::array<std::uint8_t, 3> cluster_colour(int k) {
  // Golden-angle hues: neighbouring ids get distinct colours.
  const double h = std::fmod(k * 137.508, 360.0) / 60.0;
  const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
  double r = 0, g = 0, b = 0;
  if (h < 1) r = 1, g = x; else if (h < 2) r = x, g = 1; else if (h < 3) g = 1, b = x;
  else if (h < 4) g = x, b = 1; else if (h < 5) r = x, b = 1; else r = 1, b = x;
  auto c = [](double v) { return static_cast<std::uint8_t>(40 + 200 * v); };
  return {c(r), c(g), c(b)};
}

int parse_proxies(const std::string& s) {
  if (s == "auto") return 0;
  char* end = nullptr;
  const long k = std::strtol(s.c_str(), &end, 10);
  if (*end != '\0' || k < 1 || k > 100000000)
    throw InputError("--proxies: expected a positive integer or 'auto', got '" + s + "'");
  return static_cast<int>(k);
}

/// Writes the partition PLY (a colour and a scalar per input face: its region).
void write_partition(const VsaCli& c, const PolyMesh& mesh, const planar::VsaResult& r, json& report) {
  std::string part = c.partition;
  if (part.empty()) {
    fs::path p = c.output;
    p.replace_filename(p.stem().string() + ".partition.ply");
    part = p.string();
  }
  WriteOptions wo;
  for (int k : r.face_region) wo.attributes.face_colors.push_back(cluster_colour(k));
  wo.attributes.face_scalars.push_back({"cluster", std::vector<double>(r.face_cluster.begin(), r.face_cluster.end())});
  wo.attributes.face_scalars.push_back({"region", std::vector<double>(r.face_region.begin(), r.face_region.end())});
  write_mesh(part, mesh, wo);
  cli::record_output(report, part);
}

int run_vsa(VsaCli& c, json& report) {
  cli::check_outputs({c.output, c.partition}, {}, c.input);
  Progress progress = cli::stderr_progress("vsa", c.common);
  planar::VsaOptions o = c.o;
  o.proxies = parse_proxies(c.proxies);
  c.solver.finish();
  o.solver = c.solver.solver;
  format_from_path(c.output);  // unknown extension: exit 2 before any work
  Stopwatch clock;
  const PolyMesh mesh = read_mesh(c.input);
  report["input"] = {{"path", c.input}, {"stats", to_json(compute_mesh_stats(mesh))}};
  report["options"] = {{"proxies", c.proxies}, {"error_drop", o.error_drop},
                       {"iterations", o.iterations}, {"relaxations", o.relaxations},
                       {"subdivision_ratio", o.subdivision_ratio}, {"seed", o.seed},
                       {"w_pos", o.weights.pos}, {"w_norm", o.weights.norm},
                       {"planarity_tolerance", o.planarity_tolerance}, {"repair_rounds", o.repair_rounds},
                       {"repair_patience", o.repair_patience},
                       {"repair_margin", o.repair_margin}, {"repair_collapse", o.repair_collapse},
                       {"repair_max_iterations", o.repair_max_iterations}, {"convex", o.convex},
                       {"check_planarity", c.check_planarity},
                       {"allow_non_simple", c.allow_non_simple}, {"solver", c.solver.to_json()}};
  json t;
  t["read"] = clock.seconds();
  planar::VsaResult r = planar::vsa_planar(mesh, o, progress);
  t["partition"] = r.seconds_partition;
  t["setup"] = r.seconds_setup;
  t["optimize"] = r.solve.seconds_total;
  report["partition"] = planar::partition_json(r);
  report["solver"] = vtpi::to_json(r.solve);
  for (const auto& [name, value] : r.energies) report["energies"][name] = value;
  json q;
  q["planarity_before"] = to_json(summarize(r.planarity_before));
  q["planarity_after"] = to_json(summarize(r.planarity_after));
  q["per_region_planarity"] = r.planarity_after;
  report["quality"] = q;
  report["times"] = t;
  const fs::path partial = cli::partial_path(c.output);
  if (!r.success)
    cli::fail_keeping_partial(c.solver, partial, [&](const fs::path& p) { write_mesh(p, r.mesh); }, report,
                              "vsa: " + r.status);

  // The fabrication conditions, checked on the panels as read back from the written file: the
  // file is written under the partial name and renamed to OUT only if it passes.
  clock.restart();
  write_mesh(partial, r.mesh);
  const PolyMesh written = read_mesh(partial);
  const FabricationReport fab =
      planar::check_panels(written, {c.check_planarity, o.convex, c.allow_non_simple});
  report["fabrication"] = fab.to_json();
  report["fabrication"]["pass"] = fab.buildable();
  q["verified_from_file"] = {{"panels", written.n_faces()},
                             {"planarity", to_json(summarize(face_polygon_planarity(written)))}};
  q["surface_distance_to_input"] = to_json(surface_distance(written, mesh));
  report["quality"] = q;
  t["verify"] = clock.seconds();
  report["times"] = t;
  std::error_code ec;
  if (!fab.buildable()) {
    if (c.solver.keep_partial) cli::record_output(report, partial);
    else fs::remove(partial, ec);
    throw SolverError("vsa: " + c.output + ": " + fab.summary());
  }
  fs::rename(partial, c.output, ec);
  if (ec) throw IoError(c.output + ": cannot write (" + ec.message() + ")");
  cli::record_output(report, c.output);
  write_partition(c, mesh, r, report);

  long accepted = 0;
  for (const auto& cond : fab.conditions) accepted += cond.allowed ? cond.count : 0;
  char line[400];
  std::snprintf(line, sizeof line,
                "%zu planar panels from %d clusters (%d disk splits, %d repair splits, %d convex splits%s): "
                "planarity %.3g -> %.3g, Hausdorff %.3g%% of the diagonal, %.2f s",
                written.n_faces(), r.clusters, r.disk_splits + r.components_split, r.repair_splits,
                r.convex_splits, accepted ? (", " + std::to_string(accepted) + " non-simple panels accepted").c_str() : "",
                summarize(r.planarity_before).max, summarize(face_polygon_planarity(written)).max,
                100 * surface_distance(written, mesh).hausdorff, r.seconds_partition + r.solve.seconds_total);
  cli::say(c.common, line);
  return 0;
}

void register_vsa(CLI::App& app) {
  auto c = std::make_shared<VsaCli>();
  auto* sub = app.add_subcommand(
      "vsa", "Variational Shape Approximation with exactly planar panels (Section 3.4, Figure 3.7)");
  sub->add_option("input", c->input, "Triangle mesh (OBJ/OFF/PLY/STL)")->required();
  sub->add_option("-o,--output", c->output, "Planar polygon mesh (one panel per disk region)")->required();
  sub->add_option("--proxies", c->proxies, "Number of clusters K, or 'auto' (see --error)")->capture_default_str();
  sub->add_option("--error", c->o.error_drop,
                  "With --proxies auto: seed until the fitting error dropped to this fraction")
      ->capture_default_str();
  sub->add_option("--iterations", c->o.iterations, "Lloyd iterations")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--relaxations", c->o.relaxations, "Relaxations while seeding")->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--subdivision-ratio", c->o.subdivision_ratio, "CGAL's chord subdivision ratio (anchors)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--seed", c->o.seed, "Seed of the partition's randomness")->capture_default_str();
  sub->add_option("--w-pos", c->o.weights.pos, "E_pos weight (points towards the anchors)")->capture_default_str();
  sub->add_option("--w-norm", c->o.weights.norm, "E_norm weight (plane normals towards the proxy normals)")->capture_default_str();
  sub->add_option("--partition", c->partition, "Partition PLY with a colour per region (default OUT.partition.ply)");
  sub->add_option("--planarity-tol", c->o.planarity_tolerance, "Largest panel planarity (k-gon measure) accepted from the solve")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--check-planarity", c->check_planarity,
                  "Fabrication check: largest corner distance to its panel's plane, times the bounding box diagonal")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--repair-rounds", c->o.repair_rounds,
                  "Re-solves after guarding or splitting the regions of panels that are not simple (0: off)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--repair-patience", c->o.repair_patience,
                  "Repair: stop when the fewest non-simple panels has not fallen for this many rounds (0: off)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--repair-margin", c->o.repair_margin,
                  "Repair: a guarded region's start triangles keep this fraction of their area along its normal "
                  "(negative: no guarding, split at once)")
      ->capture_default_str();
  sub->add_option("--repair-max-iter", c->o.repair_max_iterations,
                  "Repair: iteration cap of each re-solve (a guarded re-solve that reaches it turns guarding off)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--repair-collapse", c->o.repair_collapse,
                  "Repair: a panel edge shorter than this fraction of the panel's median edge has its corners merged (0: never)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_flag("--convex", c->o.convex, "Split non-convex panels into convex ones (along their own diagonals)");
  sub->add_flag("--allow-non-simple", c->allow_non_simple,
                "Accept panels that are not simple polygons (reported, not an error)");
  c->solver.solver = c->o.solver;
  c->solver.add(*sub);
  cli::add_common_options(*sub, c->common);
  sub->callback([c] { cli::run("vsa", c->common, [c](json& report) { return run_vsa(*c, report); }); });
}

}  // namespace
}  // namespace facet

static facet::cli::CommandRegistrar reg(40, &facet::register_vsa);
