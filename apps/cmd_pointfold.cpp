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
#include "facet/pointfold/rationalize.h"
#include "facet/pointfold/verify.h"

namespace facet::cli {
namespace {

struct PointfoldOptions {
  std::string input, output_dir;
  double height = -1, height_rel = 0.2, tolerance = -1, tolerance_rel = 0.02;
  bool no_cp = false;
  double centricity = -1, centricity_rel = -1;
  std::string center = "incenter";
  std::vector<double> isf;
  std::string memory = "2G";
  int max_level = 15, prism_level = 7, phase_one_level = 5;
  std::uint64_t search_budget = 2000;
  double split_margin = 0;
  int dissolve_max = 3;
  bool allow_custom = false, keep_partial = false;
  CommonOptions common;
};

std::uint64_t parse_memory(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  std::string unit(end ? end : "");
  double scale = 1;
  if (unit == "K" || unit == "k") scale = 1024.0;
  else if (unit == "M" || unit == "m") scale = 1024.0 * 1024;
  else if (unit == "G" || unit == "g") scale = 1024.0 * 1024 * 1024;
  else if (!unit.empty()) throw InputError("--memory: unknown unit '" + unit + "' (use K, M or G)");
  if (!(v > 0)) throw InputError("--memory must be positive");
  return static_cast<std::uint64_t>(v * scale);
}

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

std::string deg(double radians) {
  std::ostringstream s;
  s << std::setprecision(17) << radians * 180 / M_PI;
  return s.str();
}

int run_pointfold(const PointfoldOptions& o, json& report) {
  check_outputs({}, {o.output_dir}, o.input);
  namespace fs = std::filesystem;
  const std::uint64_t memory_budget = parse_memory(o.memory);
  if (!o.isf.empty() && (o.isf.size() != 2 || !(o.isf[0] >= 0 && o.isf[0] < o.isf[1] && o.isf[1] <= 90))) {
    throw InputError("--isf needs MIN,MAX draw angles in degrees with 0 <= MIN < MAX <= 90");
  }
  const PolyMesh mesh = read_mesh(o.input);
  require_no_degeneracies(mesh, o.input);
  const MeshStats stats = compute_mesh_stats(mesh);
  if (stats.face_degrees.size() != 1 || !stats.face_degrees.count(3)) {
    throw TopologyError(o.input + ": point folding needs a triangle mesh");
  }
  if (fs::exists(o.output_dir) && !fs::is_directory(o.output_dir)) {
    throw IoError(o.output_dir + ": exists and is not a folder");
  }
  pointfold::RationalizeOptions ro;
  ro.validity.height = o.height > 0 ? o.height : o.height_rel * stats.mean_edge_length;
  ro.validity.tolerance = o.tolerance >= 0 ? o.tolerance : o.tolerance_rel * ro.validity.height;
  ro.validity.collision_prevention = !o.no_cp;
  ro.validity.centricity_radius = o.centricity_rel >= 0 ? o.centricity_rel * stats.mean_edge_length : o.centricity;
  ro.validity.center = o.center == "barycenter" ? pointfold::TriangleCenter::Barycenter : pointfold::TriangleCenter::Incenter;
  if (!o.isf.empty()) {
    ro.validity.isf = true;
    ro.validity.isf_min_degrees = o.isf[0];
    ro.validity.isf_max_degrees = o.isf[1];
  }
  ro.memory_budget = memory_budget;
  ro.max_level = o.max_level;
  ro.prism_level = o.prism_level;
  ro.phase_one_max_level = o.phase_one_level;
  ro.search_budget = o.search_budget;
  ro.split_margin = o.split_margin;
  ro.dissolve_max = o.dissolve_max;
  report["input"] = {{"file", o.input}, {"statistics", to_json(stats)}};
  report["options"] = {{"height", ro.validity.height},
                       {"tolerance", ro.validity.tolerance},
                       {"collision_prevention", ro.validity.collision_prevention},
                       {"centricity_radius", ro.validity.centricity_radius},
                       {"center", o.center},
                       {"isf", ro.validity.isf ? json{ro.validity.isf_min_degrees, ro.validity.isf_max_degrees} : json(nullptr)},
                       {"memory_budget_bytes", ro.memory_budget},
                       {"max_level", ro.max_level},
                       {"prism_level", ro.prism_level},
                       {"phase_one_max_level", ro.phase_one_max_level},
                       {"search_budget", ro.search_budget},
                       {"split_margin", ro.split_margin},
                       {"dissolve_max", ro.dissolve_max}};

  Progress progress = stderr_progress("pointfold", o.common);
  if (ro.validity.isf) {
    // Section 7.5: heights move (smoothly, as little as possible) to where ISF allows apexes.
    progress("ISF height field");
    const auto field = pointfold::isf_height_field(mesh, ro.validity);
    ro.face_heights = field.heights;
    report["isf_height_field"] = {{"faces_moved", field.moved.size()},
                                  {"max_move", field.max_move},
                                  {"max_move_relative", field.max_move / ro.validity.height},
                                  {"moved_faces", field.moved},
                                  {"infeasible_faces", field.infeasible},
                                  {"smoothness", 1.0},
                                  {"iterations", field.iterations}};
  }
  const auto result = pointfold::rationalize(mesh, ro, progress);

  // The tables as they will be written; the independent check (verify.cpp) reads them back and
  // re-derives every constraint from them and the mesh alone.
  std::ostringstream elements_csv, dies_csv;
  elements_csv << "face,die,apex_x,apex_y,apex_z,height,prescribed_height\n" << std::setprecision(17);
  for (const auto& e : result.elements)
    elements_csv << e.face << ',' << e.die << ',' << e.apex.x() << ',' << e.apex.y() << ',' << e.apex.z() << ',' << e.height
                 << ',' << (ro.face_heights.empty() ? ro.validity.height : ro.face_heights[e.face]) << '\n';
  dies_csv << "die,alpha0_deg,alpha1_deg,alpha2_deg,elements\n";
  for (std::size_t d = 0; d < result.dies.size(); ++d)
    dies_csv << d << ',' << deg(result.dies[d].angles[0]) << ',' << deg(result.dies[d].angles[1]) << ','
             << deg(result.dies[d].angles[2]) << ',' << result.dies[d].elements.size() << '\n';
  progress("verify");
  std::istringstream elements_in(elements_csv.str()), dies_in(dies_csv.str());
  pointfold::VerifyOptions vo;
  vo.validity = ro.validity;
  const auto verification = pointfold::verify_pointfold(mesh, pointfold::read_elements_csv(elements_in),
                                                        pointfold::read_dies_csv(dies_in), vo);
  const FabricationReport fabrication = pointfold::fabrication_report(verification, result.empty_volumes, o.allow_custom);
  report["verification"] = verification.to_json();
  report["fabrication"] = fabrication.to_json();
  json custom_list = json::array();  // the custom elements with the reason and what they violate
  for (const auto& i : verification.invalid)
    if (std::find(result.empty_volumes.begin(), result.empty_volumes.end(), static_cast<int>(i.face)) != result.empty_volumes.end())
      custom_list.push_back({{"face", i.face}, {"reason", "empty validity volume"}, {"violates", i.reasons}});
  report["custom_elements"] = custom_list;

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
    write_text(dir / "elements.csv", elements_csv.str());
    record_output(report, dir / "elements.csv");
    write_text(dir / "dies.csv", dies_csv.str());
    record_output(report, dir / "dies.csv");
  };
  std::size_t custom = 0, singletons = 0, largest = 0;
  for (const auto& d : result.dies) {
    custom += d.custom;
    singletons += d.singleton;
    largest = std::max(largest, d.elements.size());
  }
  report["result"] = {{"elements", result.elements.size()}, {"unique_dies", result.dies.size()},
                      {"singleton_dies", singletons}, {"custom_dies", custom}, {"largest_die", largest},
                      {"rationalization_gain", result.gain}, {"empty_validity_volumes", result.empty_volumes},
                      {"phase_one_levels", result.phase_one_levels},
                      {"deepest_octree_level", result.deepest_level},
                      {"peak_associations", result.peak_associations},
                      {"greedy_rounds", result.greedy_rounds}, {"leftover_dies", result.leftover_dies},
                      {"dissolved_dies", result.dissolved_dies},
                      {"prism_geometries", result.prism_geometries},
                      {"geometry_cache_generations", result.cache_generations},
                      {"geometry_cache_peak_entries", result.peak_cache_entries},
                      {"resident_mib_after_phase_one", result.resident_mib_after_phase_one},
                      {"cells_visited", result.cells_visited}, {"phase_two_expansions", result.expansions},
                      {"octant_tests", result.octant_tests},
                      {"candidate_trihedra", result.candidate_trihedra}, {"p3p_solves", result.p3p_solves}};
  json rounds = json::array();
  for (const auto& r : result.rounds)
    rounds.push_back({{"covered", r.covered}, {"cells_visited", r.cells_visited}, {"expansions", r.expansions},
                      {"octant_tests", r.octant_tests}, {"prism_geometries", r.prism_geometries},
                      {"p3p_solves", r.p3p_solves}, {"seconds", r.seconds}});
  report["result"]["search_rounds"] = rounds;
  report["timings"] = {{"validity_volumes_s", result.seconds_volumes},
                       {"phase_one_s", result.seconds_phase_one},
                       {"phase_two_s", result.seconds_phase_two},
                       {"phase_two_candidates_s", result.seconds_candidates},
                       {"phase_two_expansions_s", result.seconds_expansions},
                       {"leftover_pass_s", result.seconds_leftovers},
                       {"dissolve_s", result.seconds_dissolve}};
  if (!fabrication.buildable()) {
    if (o.keep_partial) write_outputs();
    throw SolverError("pointfold: " + fabrication.summary() +
                      (result.empty_volumes.empty() ? "" : " (custom elements: accept them with --allow-custom)"));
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
  sub->add_option("--height", o->height, "Apex height (absolute)")->check(CLI::PositiveNumber);
  sub->add_option("--height-rel", o->height_rel, "Apex height relative to the mean edge length (default 0.2)")->check(CLI::PositiveNumber);
  sub->add_option("--tolerance", o->tolerance, "Height tolerance (absolute)")->check(CLI::NonNegativeNumber);
  sub->add_option("--tolerance-rel", o->tolerance_rel, "Height tolerance relative to the height (default 0.02)")->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-collision-prevention", o->no_cp, "Plain base-orthogonal side clipping instead of CP");
  auto* cc = sub->add_option("--centricity", o->centricity, "CC: apex within this distance of the centre's normal line")
                 ->check(CLI::NonNegativeNumber);
  sub->add_option("--centricity-rel", o->centricity_rel,
                  "CC radius relative to the mean edge length (e.g. 0.05; Table 7.1 does not state its radius)")
      ->check(CLI::NonNegativeNumber)
      ->excludes(cc);
  sub->add_option("--center", o->center, "CC centre")->check(CLI::IsMember({"incenter", "barycenter"}));
  sub->add_option("--isf", o->isf, "ISF draw-angle range MIN,MAX in degrees (e.g. 20,50)")->delimiter(',')->expected(2);
  sub->add_option("--memory", o->memory, "Budget for the resident set (e.g. 2G, 500M): phase I depth, kept octree nodes, geometry cache");
  sub->add_option("--max-level", o->max_level, "Finest octree level (default 15)")->check(CLI::Range(1, 20));
  sub->add_option("--prism-level", o->prism_level, "Finest parachute refinement (default 7)")->check(CLI::Range(0, 10));
  sub->add_option("--phase-one-level", o->phase_one_level, "Last breadth-first level (default 5)")->check(CLI::Range(0, 20));
  sub->add_option("--search-budget", o->search_budget,
                  "Cells a greedy round visits without improvement before it stops (0: exhaustive; default 2000)");
  sub->add_option("--split-margin", o->split_margin,
                  "Split a sub-prism only where its enclosure's margin exceeds this fraction of the cells "
                  "(0: in step with the octree, as Section 7.2; default 0)")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--dissolve", o->dissolve_max,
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
