// facet pointfold: anti-diversification of triangle-based point-folded elements (Chapter 7).
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <numeric>
#include <sstream>

#include "cli.h"
#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/core/stats.h"
#include "facet/core/fabrication.h"
#include "facet/pointfold/report.h"

namespace facet::cli {
namespace {

struct PointfoldOptions {
  std::string input, output_dir;
  pointfold::PointfoldSettings settings;
  bool no_cp = false;
  bool allow_custom = false, keep_partial = false;
  CommonOptions common;
};

/// Colour of die d (distinct hues; custom dies grey).
std::array<std::uint8_t, 3> die_colour(int d, bool custom) {
  if (custom) return {128, 128, 128};
  const double h = std::fmod(d * 0.61803398875, 1.0) * 6;
  const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0: r = 1; g = x; break;
    case 1: r = x; g = 1; break;
    case 2: g = 1; b = x; break;
    case 3: g = x; b = 1; break;
    case 4: r = x; b = 1; break;
    default: r = 1; b = x; break;
  }
  return {static_cast<std::uint8_t>(40 + 215 * r), static_cast<std::uint8_t>(40 + 215 * g), static_cast<std::uint8_t>(40 + 215 * b)};
}

int run_pointfold(const PointfoldOptions& o, json& report) {
  check_outputs({}, {o.output_dir}, o.input);
  namespace fs = std::filesystem;
  pointfold::PointfoldSettings settings = o.settings;
  settings.collision_prevention = !o.no_cp;
  pointfold::parse_memory(settings.memory);  // a bad budget: exit 2 before reading the mesh
  const PolyMesh mesh = read_mesh(o.input);
  pointfold::require_pointfold_input(mesh, o.input);
  if (fs::exists(o.output_dir) && !fs::is_directory(o.output_dir)) {
    throw IoError(o.output_dir + ": exists and is not a folder");
  }
  const pointfold::RationalizeOptions ro = pointfold::rationalize_options(settings, mesh);

  Progress progress = stderr_progress("pointfold", o.common);
  // The run, its tables, their independent verification and the report: one source with the
  // Python API (pointfold/report.h); the CLI adds the file names and writes the outputs.
  const pointfold::PointfoldRun run = pointfold::run_pointfold(mesh, ro, o.allow_custom, progress);
  const pointfold::RationalizeResult& result = run.result;
  report.update(pointfold::report_json(mesh, run));
  report["input"]["file"] = o.input;

  // Outputs (the folder is created only now, after the result is verified, or with
  // --keep-partial): pyramids (one closed tetrahedron surface per element, grouped per die)
  // and the CSVs.
  auto write_outputs = [&] {
    if (!fs::is_directory(o.output_dir)) {
      std::error_code ec;
      fs::create_directories(o.output_dir, ec);
      if (ec) throw IoError(o.output_dir + ": cannot create the output folder: " + ec.message());
    }
    PolygonSoup soup;
    WriteOptions obj_options, ply_options;
    std::vector<int> order(result.elements.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return result.elements[a].die < result.elements[b].die; });
    for (int f : order) {
      const auto& e = result.elements[f];
      const int first = static_cast<int>(soup.points.size());
      for (const auto& v : face_corners(mesh, mesh.face_handle(e.face))) soup.points.push_back(v);
      soup.points.push_back(e.apex);
      soup.faces.push_back({first, first + 2, first + 1});  // base, facing away from the apex
      for (int k = 0; k < 3; ++k) soup.faces.push_back({first + k, first + (k + 1) % 3, first + 3});
      const auto colour = die_colour(e.die, result.dies[e.die].custom);
      for (int k = 0; k < 4; ++k) {
        obj_options.attributes.face_groups.push_back("die_" + std::to_string(e.die));
        ply_options.attributes.face_colors.push_back(colour);
      }
    }
    const fs::path dir(o.output_dir);
    write_polygon_soup(dir / "pyramids.obj", soup, obj_options);
    record_output(report, dir / "pyramids.obj");
    write_polygon_soup(dir / "pyramids.ply", soup, ply_options);
    record_output(report, dir / "pyramids.ply");
    write_text(dir / "elements.csv", run.elements_csv);
    record_output(report, dir / "elements.csv");
    write_text(dir / "dies.csv", run.dies_csv);
    record_output(report, dir / "dies.csv");
  };
  std::size_t custom = 0, singletons = 0;
  for (const auto& d : result.dies) {
    custom += d.custom;
    singletons += d.singleton;
  }
  if (!run.fabrication.buildable()) {
    if (o.keep_partial) write_outputs();
    throw SolverError(pointfold::failure_message(run));
  }
  write_outputs();

  std::ostringstream line;
  line << "facet pointfold: " << result.elements.size() << " elements, " << result.dies.size() << " dies (" << singletons
       << " of one triangle, " << custom << " custom" << (custom ? " (allowed)" : "") << "), gain " << std::setprecision(3) << 100 * result.gain << "%; wrote " << o.output_dir;
  say(o.common, line.str());
  return 0;
}

void register_pointfold(CLI::App& app) {
  auto o = std::make_shared<PointfoldOptions>();
  auto* sub = app.add_subcommand("pointfold", "Point-folded elements with few distinct dies (Chapter 7)");
  sub->footer(
      "Writes OUTDIR/pyramids.obj (grouped per die), pyramids.ply (coloured per die), elements.csv,\n"
      "dies.csv. Heights default to 20% of the mean edge length, tolerance to 2% of the height.\n"
      "Examples:\n"
      "  facet pointfold roof.obj -o roof_folded\n"
      "  facet pointfold roof.obj -o out --isf 20,50 --report out/report.json\n"
      "  facet pointfold roof.obj -o out --centricity-rel 0.1 --center barycenter");
  sub->add_option("mesh", o->input, "Triangle mesh (the design)")->required();
  sub->add_option("-o,--output", o->output_dir, "Output folder")->required();
  sub->add_option("--height", o->settings.height, "Apex height (absolute)")->check(CLI::PositiveNumber);
  sub->add_option("--height-rel", o->settings.height_rel, "Apex height relative to the mean edge length (default 0.2)")->check(CLI::PositiveNumber);
  sub->add_option("--tolerance", o->settings.tolerance, "Height tolerance (absolute)")->check(CLI::NonNegativeNumber);
  sub->add_option("--tolerance-rel", o->settings.tolerance_rel, "Height tolerance relative to the height (default 0.02)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-collision-prevention", o->no_cp, "Plain base-orthogonal side clipping instead of CP");
  auto* cc = sub->add_option("--centricity", o->settings.centricity, "CC: apex within this distance of the centre's normal line")
                 ->check(CLI::NonNegativeNumber);
  sub->add_option("--centricity-rel", o->settings.centricity_rel,
                  "CC radius relative to the mean edge length (e.g. 0.05; Table 7.1 does not state its radius)")
      ->check(CLI::NonNegativeNumber)
      ->excludes(cc);
  sub->add_option("--center", o->settings.center, "CC centre")->check(CLI::IsMember({"incenter", "barycenter"}));
  sub->add_option("--isf", o->settings.isf, "ISF draw-angle range MIN,MAX in degrees (e.g. 20,50)")->delimiter(',')->expected(2);
  sub->add_option("--memory", o->settings.memory, "Budget for the resident set (e.g. 2G, 500M): phase I depth, kept octree nodes, geometry cache");
  sub->add_option("--max-level", o->settings.max_level, "Finest octree level (default 15)")->check(CLI::Range(1, 20));
  sub->add_option("--prism-level", o->settings.prism_level, "Finest parachute refinement (default 7)")->check(CLI::Range(0, 10));
  sub->add_option("--phase-one-level", o->settings.phase_one_level, "Last breadth-first level (default 5)")->check(CLI::Range(0, 20));
  sub->add_option("--search-budget", o->settings.search_budget,
                  "Cells a greedy round visits without improvement before it stops (0: exhaustive; default 2000)");
  sub->add_option("--split-margin", o->settings.split_margin,
                  "Split a sub-prism only where its enclosure's margin exceeds this fraction of the cells "
                  "(0: in step with the octree, as Section 7.2; default 0)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--dissolve", o->settings.dissolve_max,
                  "After the greedy cover, dissolve dies of at most N triangles whose triangles can all join other "
                  "dies (0: off; default 3)")
      ->check(CLI::Range(0, 1000000));
  sub->add_flag("--allow-custom", o->allow_custom,
                "Accept custom elements (triangles whose validity volume is empty get a pyramid that violates "
                "their constraints); without it they fail the run (exit 1, the triangles named)");
  sub->add_flag("--keep-partial", o->keep_partial, "Write the outputs even when a fabrication condition fails");
  add_common_options(*sub, o->common);
  o->common.output_dir = &o->output_dir;
  sub->callback([o] { run("pointfold", o->common, [&](json& report) { return run_pointfold(*o, report); }); });
}

CommandRegistrar registrar(70, &register_pointfold);

}  // namespace
}  // namespace facet::cli
