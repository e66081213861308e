#include "facet/spaceframe/report.h"

#include <algorithm>
#include <cmath>

#include "facet/vtpi/report_json.h"

namespace facet::spaceframe {

json options_json(const SpaceFrameOptions& o, const CuttingOptions& cut) {
  json j = {{"offset", o.offset}, {"boundary", o.boundary == BoundaryMode::Open ? "open" : "closed"}};
  j.update(vtpi::to_json(o.weights));
  j.update(json{{"vertex_constraints", o.vertex_constraints}, {"face_constraints", o.face_constraints},
                {"edge_constraints", o.edge_constraints}, {"clearance", o.clearance},
                {"edge_active_set", o.edge_active_set}, {"edge_active_margin", o.edge_active_margin},
                {"close_distance", o.close_distance}, {"close_fraction", o.close_fraction},
                {"merge", o.merge}, {"merge_close", o.merge_distance},
                {"merge_fraction", o.merge_fraction}, {"node_diameter", cut.node_diameter},
                {"strut_diameter", cut.strut_diameter}, {"length_tolerance", cut.length_tolerance},
                {"separation_rounds", o.separation_rounds}, {"warm_start", o.warm_start},
                {"separation_margin", o.separation_margin},
                {"repair_dual_faces", o.repair_dual_faces}, {"star_margin", o.star_margin},
                {"merge_passes", o.merge_passes}, {"repair_fairing", o.repair_fairing},
                {"repair_growth", o.repair_growth},
                {"star_margin_step", o.star_margin_step},
                {"planarity_tolerance", o.planarity_tolerance}, {"tolerance", o.solver.tolerance},
                {"constraint_tolerance", o.solver.constraint_tolerance},
                {"max_iterations", o.solver.max_iterations}, {"time_limit", o.solver.time_limit}});
  return j;
}

json inequalities_json(const std::vector<InequalityMinimum>& v) {
  json j = json::object();
  for (const auto& m : v)
    j[m.family] = {{"rows", m.rows}, {"min_value", m.min_value}, {"argmin", m.argmin},
                   {"where", m.where}, {"satisfied", m.satisfied}};
  return j;
}

namespace {

json frame_json(const SpaceFrameResult& r, const SpaceFrameOptions& o, const CuttingList& cuts) {
  double lmin = INFINITY, lmax = 0, lsum = 0;
  for (const auto& s : cuts.struts)
    lmin = std::min(lmin, s.centre_distance), lmax = std::max(lmax, s.centre_distance), lsum += s.centre_distance;
  const bool open = o.boundary == BoundaryMode::Open;
  return {{"primal_nodes", r.plane_normals.size()},
          {"dual_nodes", r.dual.points.size()},
          {"dual_faces", r.dual.faces.size()},
          {"boundary", open ? "open" : "closed"},
          {"boundary_vertices", r.boundary_vertices},
          {"boundary_edge_nodes", r.boundary_edge_nodes},
          {"corner_nodes", r.corner_nodes},
          {"boundary_vertices_without_dual_face", open ? r.boundary_vertices : 0},
          {"struts", r.struts.size()},
          {"struts_to_cut", cuts.distinct},
          {"strut_length",
           {{"min", lmin}, {"mean", lsum / std::max<std::size_t>(1, r.struts.size())}, {"max", lmax}}},
          {"node_allowance", cuts.allowance},
          {"length_classes", cuts.classes.size()}};
}

json quality_json(const SpaceFrameResult& r) {
  json q;
  q["inequalities_solver"] = inequalities_json(r.inequalities);
  json cp = json::array();
  for (const auto& p : r.close_pairs)
    cp.push_back({{"triangles", {p.a, p.b}}, {"distance", p.distance}, {"position", p.position}});
  q["close_node_pairs"] = cp;
  q["close_distance"] = r.close_distance_used;
  q["merged_nodes"] = r.merged_nodes;
  q["merge_passes"] = r.merge_passes;
  q["refused_merges"] = r.refused_merges;
  q["merge_distance"] = r.merge_distance_used;
  double offset_min = INFINITY, offset_max = -INFINITY, offset_mean = 0;
  for (double h : r.plane_offsets)
    offset_min = std::min(offset_min, h), offset_max = std::max(offset_max, h), offset_mean += h;
  offset_mean /= std::max<std::size_t>(1, r.plane_offsets.size());
  q["plane_offsets"] = {{"min", offset_min}, {"mean", offset_mean}, {"max", offset_max}};
  return q;
}

}  // namespace

json report_json(const SpaceFrameResult& r, const SpaceFrameOptions& o, const CuttingOptions& cutting,
                 const CuttingList& cuts) {
  json j;
  j["options"] = options_json(o, cutting);
  j["solver"] = vtpi::to_json(r.solve);
  j["solver"]["active_set_rounds"] = r.rounds;
  j["solver"]["edge_rows_in_last_solve"] = r.edge_rows_used;
  if (r.merged_nodes > 0) j["solver_after_merge"] = vtpi::to_json(r.solve_merged);
  j["energies"] = json::object();
  for (const auto& [name, value] : r.energies) j["energies"][name] = value;
  j["normalization_scale"] = r.normalization_scale;
  j["separation"] = {{"re_solves", r.separation_rounds},
                     {"rows", r.separation_rows},
                     {"intersecting_pairs_after_first_solve", r.separation_pairs_first},
                     {"intersecting_pairs_after_last_solve", r.separation_pairs_last},
                     {"dual_defects_after_first_solve", r.dual_defects_first},
                     {"dual_defects_after_last_solve", r.dual_defects_last},
                     {"star_faces", r.star_faces}};
  j["solver_accepted_without_optimality"] = r.accepted_without_optimality;
  j["polish"] = {{"max_node_move", r.polish_max_move},
                 {"max_constraint_violation_after", r.max_constraint_violation}};
  j["quality"] = quality_json(r);
  if (r.success) j["frame"] = frame_json(r, o, cuts);
  j["times"] = {{"setup", r.seconds_setup},
                {"optimize", r.solve.seconds_total + r.solve_merged.seconds_total}};
  return j;
}

}  // namespace facet::spaceframe
