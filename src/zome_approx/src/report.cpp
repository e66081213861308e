// The report of `facet zome approx` (report.h).
#include "facet/zome_approx/report.h"

#include "facet/zome/system.h"

namespace facet::zome_approx {

json terms_json(const EnergyTerms& t, const EnergyWeights& w) {
  // The layout of Section 9.6's ROCKERARM table: weighted term and its share of E.
  const double d = w.w_distance * t.distance, o = w.w_orientation * t.orientation,
               f = w.w_fairing * t.fairing, c = w.w_complexity * t.complexity;
  auto share = [&](double x) { return t.total > 0 ? x / t.total : 0.0; };
  return {{"E_distance", {{"weighted", d}, {"share", share(d)}, {"unweighted", t.distance}}},
          {"E_orientation", {{"weighted", o}, {"share", share(o)}, {"unweighted", t.orientation},
                             {"tangential", t.tangential}, {"normal", t.normal}}},
          {"E_fairing", {{"weighted", f}, {"share", share(f)}, {"unweighted", t.fairing}}},
          {"E_complexity", {{"weighted", c}, {"share", share(c)}, {"unweighted", t.complexity}}},
          {"E", t.total}};
}

json model_json(const zome::ZomeModel& m, const zome::CheckResult& c) {
  json struts = json::object();
  for (int col = 0; col < 3; ++col)
    for (int l = 0; l < 3; ++l)
      if (c.struts_by_part[col][l])
        struts[zome::zome_system().vector(zome::ZomeSystem::vector_id(col == 0 ? 0 : col == 1 ? 30 : 50, l)).symbol] =
            c.struts_by_part[col][l];
  int tri = 0, quad = 0;
  for (const auto& f : m.faces) (f.size() == 3 ? tri : quad)++;
  return {{"nodes", m.nodes.size()}, {"struts", m.struts.size()}, {"struts_by_part", struts},
          {"faces", m.faces.size()}, {"triangles", tri}, {"quads", quad},
          {"planar_faces", c.planar_faces}, {"panel_faces", c.panel_faces}};
}

json report_json(const ApproxResult& r, const ApproxOptions& options, const std::string& init) {
  const EnergyWeights& w = options.weights;
  const AnnealOptions& a = options.anneal;
  json report;
  report["options"] = {{"b1", r.b1}, {"nodes", options.nodes}, {"init", init},
                       {"w_d", w.w_distance}, {"w_o", w.w_orientation}, {"w_f", w.w_fairing},
                       {"w_c", w.w_complexity},
                       {"inner_zone", {w.inner.d_min, w.inner.d_max, w.inner.f_max}},
                       {"outer_zone", {w.outer.d_min, w.outer.d_max, w.outer.f_max}},
                       {"n_target", w.n_target > 0 ? w.n_target : double(r.initial.nodes.size())},
                       {"t0", r.anneal.t0}, {"t_min", a.t_min},
                       {"schedule", a.schedule == Schedule::Budget ? "budget" : "accepted"}, {"alpha", a.alpha},
                       {"max_proposals", a.max_proposals}, {"three_step", options.three_step},
                       {"time_limit", a.time_limit}, {"seed", a.seed}, {"threads", a.threads},
                       {"reject_intersections", a.reject_intersections}};
  report["similarity"] = {{"scale_b0", r.model.transform.scale}, {"b1", r.b1},
                          {"translation", r.model.transform.translation},
                          {"rotation", r.model.transform.rotation}};
  report["genus"] = {{"input", r.input_genus}, {"initial", r.initial_genus}, {"output", r.output_genus}};
  if (r.voxels)
    report["voxelization"] = {{"cells", r.voxels->cells}, {"surface_voxels", r.voxels->surface_voxels},
                              {"inside_voxels", r.voxels->inside_voxels},
                              {"removed_simple_voxels", r.voxels->removed_voxels},
                              {"added_simple_voxels", r.voxels->added_voxels},
                              {"nonmanifold_vertices_initial", r.voxels->nonmanifold_initial}};
  zome::ZomeModel initial = r.initial;  // check_model may add recovered faces
  report["initial_model"] = model_json(r.initial, zome::check_model(initial));
  report["model"] = model_json(r.model, r.check);
  report["energy"] = {{"initial", terms_json(r.anneal.start, w)}, {"final", terms_json(r.anneal.end, w)},
                      {"bookkeeping_drift", r.anneal.drift}};
  json series = json::array();
  for (const auto& p : r.anneal.series)
    series.push_back({{"seconds", p.seconds}, {"proposals", p.proposals}, {"accepted", p.accepted},
                      {"temperature", p.temperature}, {"E", p.energy.total},
                      {"E_distance", w.w_distance * p.energy.distance},
                      {"E_orientation", w.w_orientation * p.energy.orientation},
                      {"E_fairing", w.w_fairing * p.energy.fairing},
                      {"E_complexity", w.w_complexity * p.energy.complexity}, {"nodes", p.nodes}});
  report["energy_series"] = series;
  json ops = json::object();
  for (int k = 0; k < kOperatorCount; ++k)
    ops[operator_name(OpKind(k))] = {{"proposed", r.anneal.operators[k].proposed},
                                     {"valid", r.anneal.operators[k].valid},
                                     {"accepted", r.anneal.operators[k].accepted}};
  report["operators"] = ops;
  report["annealing"] = {{"status", r.anneal.status}, {"seconds", r.anneal.seconds},
                         {"proposals", r.anneal.proposals}, {"accepted", r.anneal.accepted},
                         {"t0", r.anneal.t0}, {"t_final", r.anneal.t_final}};
  report["distance"] = {{"initial", to_json(r.distance_initial)}, {"final", to_json(r.distance_final)}};
  report["intersections"] = to_json(r.intersections);
  report["check"] = r.check.to_json(false);
  report["timings"] = {{"initialize", r.seconds_init}, {"anneal", r.seconds_anneal}, {"verify", r.seconds_verify}};
  report["status"] = r.anneal.status;
  if (options.three_step) {
    json steps = json::array();
    for (const StepReport& s : r.steps)
      steps.push_back({{"w_orientation", s.weights.w_orientation}, {"outer_fmax", s.weights.outer.f_max},
                       {"n_target", s.weights.n_target}, {"E_start", terms_json(s.start, s.weights)},
                       {"E_end", terms_json(s.end, s.weights)}, {"nodes", s.nodes},
                       {"proposals", s.proposals}, {"accepted", s.accepted}, {"seconds", s.seconds},
                       {"status", s.status}});
    report["three_step"] = steps;
  }
  return report;
}

}  // namespace facet::zome_approx
