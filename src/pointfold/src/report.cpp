// One run of `facet pointfold` and its report (report.h): shared by the CLI and the Python API.
#include "facet/pointfold/report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include "facet/core/errors.h"
#include "facet/core/stats.h"

namespace facet::pointfold {

namespace {

std::string degrees(double radians) {
  std::ostringstream s;
  s << std::setprecision(17) << radians * 180 / M_PI;
  return s.str();
}

json options_json(const RationalizeOptions& ro) {
  const ValidityOptions& v = ro.validity;
  return {{"height", v.height},
          {"tolerance", v.tolerance},
          {"collision_prevention", v.collision_prevention},
          {"centricity_radius", v.centricity_radius},
          {"center", v.center == TriangleCenter::Barycenter ? "barycenter" : "incenter"},
          {"isf", v.isf ? json{v.isf_min_degrees, v.isf_max_degrees} : json(nullptr)},
          {"memory_budget_bytes", ro.memory_budget},
          {"max_level", ro.max_level},
          {"prism_level", ro.prism_level},
          {"phase_one_max_level", ro.phase_one_max_level},
          {"search_budget", ro.search_budget},
          {"split_margin", ro.split_margin},
          {"dissolve_max", ro.dissolve_max}};
}

json result_json(const RationalizeResult& result) {
  std::size_t custom = 0, singletons = 0, largest = 0;
  for (const auto& d : result.dies) {
    custom += d.custom;
    singletons += d.singleton;
    largest = std::max(largest, d.elements.size());
  }
  json j = {{"elements", result.elements.size()},
            {"unique_dies", result.dies.size()},
            {"singleton_dies", singletons},
            {"custom_dies", custom},
            {"largest_die", largest},
            {"rationalization_gain", result.gain},
            {"empty_validity_volumes", result.empty_volumes},
            {"phase_one_levels", result.phase_one_levels},
            {"deepest_octree_level", result.deepest_level},
            {"peak_associations", result.peak_associations},
            {"greedy_rounds", result.greedy_rounds},
            {"leftover_dies", result.leftover_dies},
            {"dissolved_dies", result.dissolved_dies},
            {"prism_geometries", result.prism_geometries},
            {"geometry_cache_generations", result.cache_generations},
            {"geometry_cache_peak_entries", result.peak_cache_entries},
            {"resident_mib_after_phase_one", result.resident_mib_after_phase_one},
            {"cells_visited", result.cells_visited},
            {"phase_two_expansions", result.expansions},
            {"octant_tests", result.octant_tests},
            {"candidate_trihedra", result.candidate_trihedra},
            {"p3p_solves", result.p3p_solves}};
  json rounds = json::array();
  for (const auto& r : result.rounds)
    rounds.push_back({{"covered", r.covered}, {"cells_visited", r.cells_visited}, {"expansions", r.expansions},
                      {"octant_tests", r.octant_tests}, {"prism_geometries", r.prism_geometries},
                      {"p3p_solves", r.p3p_solves}, {"seconds", r.seconds}});
  j["search_rounds"] = rounds;
  return j;
}

}  // namespace

std::uint64_t parse_memory(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  const std::string unit(end ? end : "");
  double scale = 1;
  if (unit == "K" || unit == "k") scale = 1024.0;
  else if (unit == "M" || unit == "m") scale = 1024.0 * 1024;
  else if (unit == "G" || unit == "g") scale = 1024.0 * 1024 * 1024;
  else if (!unit.empty()) throw InputError("--memory: unknown unit '" + unit + "' (use K, M or G)");
  if (!(v > 0)) throw InputError("--memory must be positive");
  return static_cast<std::uint64_t>(v * scale);
}

RationalizeOptions rationalize_options(const PointfoldSettings& o, const PolyMesh& mesh) {
  if (!o.isf.empty() && (o.isf.size() != 2 || !(o.isf[0] >= 0 && o.isf[0] < o.isf[1] && o.isf[1] <= 90)))
    throw InputError("--isf needs MIN,MAX draw angles in degrees with 0 <= MIN < MAX <= 90");
  if (o.center != "incenter" && o.center != "barycenter")
    throw InputError("--center: expected incenter or barycenter, got '" + o.center + "'");
  const double mean_edge = compute_mesh_stats(mesh).mean_edge_length;
  RationalizeOptions ro;
  ro.validity.height = o.height > 0 ? o.height : o.height_rel * mean_edge;
  if (!(ro.validity.height > 0)) throw InputError("--height must be positive");
  ro.validity.tolerance = o.tolerance >= 0 ? o.tolerance : o.tolerance_rel * ro.validity.height;
  ro.validity.collision_prevention = o.collision_prevention;
  ro.validity.centricity_radius = o.centricity_rel >= 0 ? o.centricity_rel * mean_edge : o.centricity;
  ro.validity.center = o.center == "barycenter" ? TriangleCenter::Barycenter : TriangleCenter::Incenter;
  if (!o.isf.empty()) {
    ro.validity.isf = true;
    ro.validity.isf_min_degrees = o.isf[0];
    ro.validity.isf_max_degrees = o.isf[1];
  }
  ro.memory_budget = parse_memory(o.memory);
  ro.max_level = o.max_level;
  ro.prism_level = o.prism_level;
  ro.phase_one_max_level = o.phase_one_level;
  ro.search_budget = o.search_budget;
  ro.split_margin = o.split_margin;
  ro.dissolve_max = o.dissolve_max;
  return ro;
}

void require_pointfold_input(const PolyMesh& mesh, const std::string& source) {
  require_no_degeneracies(mesh, source);
  const MeshStats stats = compute_mesh_stats(mesh);
  if (stats.face_degrees.size() != 1 || !stats.face_degrees.count(3))
    throw TopologyError(source + ": point folding needs a triangle mesh");
}

PointfoldRun run_pointfold(const PolyMesh& mesh, const RationalizeOptions& options, bool allow_custom,
                           Progress& progress) {
  PointfoldRun run;
  run.options = options;
  RationalizeOptions& ro = run.options;
  if (ro.validity.isf) {
    // Section 7.5: heights move (smoothly, as little as possible) to where ISF allows apexes.
    progress("ISF height field");
    run.isf_field = isf_height_field(mesh, ro.validity);
    ro.face_heights = run.isf_field->heights;
  }
  run.result = rationalize(mesh, ro, progress);
  const RationalizeResult& result = run.result;

  // The tables as they are written; the independent check (verify.cpp) reads them back and
  // re-derives every constraint from them and the mesh alone.
  std::ostringstream elements_csv, dies_csv;
  elements_csv << "face,die,apex_x,apex_y,apex_z,height,prescribed_height\n" << std::setprecision(17);
  for (const auto& e : result.elements)
    elements_csv << e.face << ',' << e.die << ',' << e.apex.x() << ',' << e.apex.y() << ',' << e.apex.z() << ','
                 << e.height << ',' << (ro.face_heights.empty() ? ro.validity.height : ro.face_heights[e.face])
                 << '\n';
  dies_csv << "die,alpha0_deg,alpha1_deg,alpha2_deg,elements\n";
  for (std::size_t d = 0; d < result.dies.size(); ++d)
    dies_csv << d << ',' << degrees(result.dies[d].angles[0]) << ',' << degrees(result.dies[d].angles[1]) << ','
             << degrees(result.dies[d].angles[2]) << ',' << result.dies[d].elements.size() << '\n';
  run.elements_csv = elements_csv.str();
  run.dies_csv = dies_csv.str();

  progress("verify");
  std::istringstream elements_in(run.elements_csv), dies_in(run.dies_csv);
  VerifyOptions vo;
  vo.validity = ro.validity;
  run.verification = verify_pointfold(mesh, read_elements_csv(elements_in), read_dies_csv(dies_in), vo);
  run.fabrication = fabrication_report(run.verification, result.empty_volumes, allow_custom);
  return run;
}

json report_json(const PolyMesh& mesh, const PointfoldRun& run) {
  const RationalizeOptions& ro = run.options;
  const RationalizeResult& result = run.result;
  json report;
  report["input"] = {{"statistics", to_json(compute_mesh_stats(mesh))}};
  report["options"] = options_json(ro);
  if (run.isf_field) {
    const HeightField& field = *run.isf_field;
    report["isf_height_field"] = {{"faces_moved", field.moved.size()},
                                  {"max_move", field.max_move},
                                  {"max_move_relative", field.max_move / ro.validity.height},
                                  {"moved_faces", field.moved},
                                  {"infeasible_faces", field.infeasible},
                                  {"smoothness", 1.0},
                                  {"iterations", field.iterations}};
  }
  report["verification"] = run.verification.to_json();
  report["fabrication"] = run.fabrication.to_json();
  json custom_list = json::array();  // the custom elements with the reason and what they violate
  for (const auto& i : run.verification.invalid)
    if (std::find(result.empty_volumes.begin(), result.empty_volumes.end(), static_cast<int>(i.face)) !=
        result.empty_volumes.end())
      custom_list.push_back({{"face", i.face}, {"reason", "empty validity volume"}, {"violates", i.reasons}});
  report["custom_elements"] = custom_list;
  report["result"] = result_json(result);
  report["timings"] = {{"validity_volumes_s", result.seconds_volumes},
                       {"phase_one_s", result.seconds_phase_one},
                       {"phase_two_s", result.seconds_phase_two},
                       {"phase_two_candidates_s", result.seconds_candidates},
                       {"phase_two_expansions_s", result.seconds_expansions},
                       {"leftover_pass_s", result.seconds_leftovers},
                       {"dissolve_s", result.seconds_dissolve}};
  return report;
}

std::string failure_message(const PointfoldRun& run) {
  return "pointfold: " + run.fabrication.summary() +
         (run.result.empty_volumes.empty() ? "" : " (custom elements: accept them with --allow-custom)");
}

}  // namespace facet::pointfold
