#include "facet/planar/report.h"

#include "facet/core/stats.h"
#include "facet/vtpi/report_json.h"

namespace facet::planar {

namespace {
json energies_json(const std::vector<std::pair<std::string, double>>& energies) {
  json j = json::object();
  for (const auto& [name, value] : energies) j[name] = value;
  return j;
}
}  // namespace

json result_json(const PlanarizeResult& r) {
  json j;
  j["quality"] = {{"before", to_json(r.before)},
                  {"after", to_json(r.after)},
                  {"displacement", to_json(r.displacement)}};
  j["solver"] = vtpi::to_json(r.solve);
  j["solver"]["rounds"] = r.rounds;
  j["solver"]["iterations_total"] = r.iterations;
  j["fixed_vertices"] = r.fixed_vertices;
  j["warm_start_sweeps_run"] = r.warm_start_sweeps;
  j["proximal_solves"] = r.proximal_solves;
  j["normalization_scale"] = r.normalization_scale;
  j["energies"] = energies_json(r.energies);
  j["times"] = {{"setup", r.seconds_setup},
                {"optimizer", r.seconds_optimizer},
                {"function_evaluation", r.seconds_function}};
  return j;
}

json result_json(const DualizeResult& r, DualMethod method) {
  json j;
  j["quality"] = {{"after", to_json(r.after)},
                  {"self_intersecting_face_pairs", r.self_intersecting_pairs},
                  {"non_simple_faces", r.non_simple_faces}};
  j["output"] = {{"face_points", r.face_points},
                 {"boundary_edge_points", r.edge_points},
                 {"corner_points", r.corner_points},
                 {"stats", to_json(compute_mesh_stats(r.mesh))}};
  if (method == DualMethod::Tpi) {
    j["tpi"] = {{"singular_faces", r.singular_faces}, {"first_singular_face", r.first_singular_face}};
  } else {
    j["solver"] = vtpi::to_json(r.solve);
    j["solver"]["solves"] = r.solves;
    j["solver"]["iterations_total"] = r.iterations;
    j["solver"]["w_fair_used"] = r.w_fair_used;
    j["solver"]["w_norm_used"] = r.w_norm_used;
    json ipopt = json::object();
    for (const auto& [name, value] : r.ipopt_options) ipopt[name] = value;
    j["solver"]["ipopt_options"] = ipopt;
    if (!r.first_failure.empty()) j["solver"]["first_solve_failed"] = r.first_failure;
    j["energies"] = energies_json(r.energies);
  }
  j["normalization_scale"] = r.normalization_scale;
  j["times"] = {{"setup", r.seconds_setup},
                {"optimizer", r.seconds_optimizer},
                {"function_evaluation", r.seconds_function},
                {"self_intersections", r.seconds_self_intersections}};
  return j;
}

json partition_json(const planar::VsaResult& r) {
  return {{"metric", "L2,1 (CGAL Surface_mesh_approximation)"},
          {"clusters", r.clusters}, {"regions", r.regions}, {"panels", r.mesh.n_faces()},
          {"anchors", r.anchors}, {"non_disk_clusters", r.non_disk_clusters},
          {"clusters_of_several_components", r.components_split},
          {"disk_splits", r.disk_splits}, {"corner_splits", r.corner_splits}, {"repair_splits", r.repair_splits},
          {"repair_merges", r.repair_merges}, {"repair_guards", r.repair_guards}, {"guarded_regions", r.guarded_regions},
          {"convex_splits", r.convex_splits}, {"solves", r.solves},
          {"clusters_with_handles", r.clusters_with_handles},
          {"cluster_genus", r.cluster_genus}, {"cluster_boundary_cycles", r.cluster_boundaries},
          {"panel_region", r.panel_region}, {"region_cluster", r.region_cluster}};
}

json result_json(const VsaResult& r) {
  json j;
  j["partition"] = partition_json(r);
  j["solver"] = vtpi::to_json(r.solve);
  j["energies"] = energies_json(r.energies);
  j["quality"] = {{"planarity_before", to_json(summarize(r.planarity_before))},
                  {"planarity_after", to_json(summarize(r.planarity_after))},
                  {"per_region_planarity", r.planarity_after}};
  j["times"] = {{"partition", r.seconds_partition},
                {"setup", r.seconds_setup},
                {"optimize", r.solve.seconds_total}};
  return j;
}

}  // namespace facet::planar
