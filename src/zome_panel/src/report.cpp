// `facet zome panel`'s options, verification and report (report.h).
#include "facet/zome_panel/report.h"

#include <map>

#include "facet/core/errors.h"
#include "facet/zome/system.h"
#include "facet/zome_panel/check.h"

namespace facet::zome_panel {

namespace {

zome::GVec plane_normal_in_zome_frame(int type) {
  for (const auto& pl : zome::zome_system().planes())
    if (pl.type == type) return pl.normal;
  throw InputError("zome panel: no plane of type " + std::to_string(type));
}

}  // namespace

void set_mode(PanelOptions& p, const std::string& mode, const std::vector<double>& plane, int plane_type,
              const std::vector<double>& start) {
  if (mode == "symmetry") {
    p.mode = Mode::Symmetry;
    if (plane.size() != 6) throw InputError("zome panel: symmetry mode needs --plane x,y,z,nx,ny,nz");
    p.plane_point = {plane[0], plane[1], plane[2]};
    p.plane_normal = {plane[3], plane[4], plane[5]};
    p.plane_type = plane_type;
  } else if (mode == "free") {
    p.mode = Mode::Free;
  } else {
    throw InputError("zome panel: --mode must be free or symmetry");
  }
  p.has_start = !start.empty();
  if (p.has_start) {
    if (start.size() != 3) throw InputError("zome panel: --start needs x,y,z");
    p.start = {start[0], start[1], start[2]};
  }
}

PanelVerification verify_paneling(const PanelResult& r, const PanelOptions& p) {
  PanelVerification v;
  const PanelingCheck c = check_paneling(r.model);
  v.report["paneling"] = c.to_json();
  zome::ZomeModel copy = r.model;  // check_model may add recovered faces
  const zome::CheckResult mc = zome::check_model(copy);
  v.report["zome_check"] = {{"valid", mc.valid}, {"issues", mc.issues.size()}};
  if (p.mode == Mode::Symmetry) {
    const bool sym = is_mirror_symmetric(r.model, plane_normal_in_zome_frame(p.plane_type));
    v.report["mirror_symmetric"] = sym;
    if (!sym) v.failure = "zome panel: the result is not exactly mirror-symmetric";
  }
  if (v.failure.empty() && (!c.valid || !mc.valid))
    v.failure = "zome panel: the paneling failed the independent check" +
                (!c.issues.empty()    ? " (" + c.issues.front() + ")"
                 : !mc.issues.empty() ? " (zome check: " + mc.issues.front().message + ")"
                                      : std::string());
  return v;
}

json report_json(const PanelResult& r, const PanelOptions& p) {
  json report;
  report["options"] = {{"b1", p.b1 > 0 ? json(p.b1) : json(nullptr)},
                       {"faces", p.target_faces},
                       {"b1_used", r.model.transform.scale * zome::kPhi},
                       {"mode", p.mode == Mode::Symmetry ? "symmetry" : "free"},
                       {"plane_type", p.mode == Mode::Symmetry ? json(p.plane_type) : json(nullptr)},
                       {"alpha", p.alpha},
                       {"max_depth", p.max_depth},
                       {"branching", p.branching},
                       {"fill_budget", p.fill_budget},
                       {"repair_radius", p.repair_radius},
                       {"repair_radius_steps", p.repair_radius_steps},
                       {"repair_band", p.repair_band},
                       {"repair_tabu", p.repair_tabu},
                       {"max_repairs_per_place", p.max_repairs_per_place},
                       {"repair_shuffle", p.repair_shuffle},
                       {"repair_lead", p.repair_lead},
                       {"seed", p.seed},
                       {"min_coverage", p.min_coverage},
                       {"time_limit", p.time_limit}};
  report["result"] = r.to_json();
  std::string mode_table = p.has_start ? "U/" : "A/";  // Table 10.1's A/F, U/S1, ...
  if (p.mode == Mode::Free) mode_table += 'F';
  else mode_table += 'S' + std::to_string(p.plane_type);
  report["mode_table_10_1"] = mode_table;
  // Panels by type (stable codes T01..T29, Q001..Q118).
  std::map<std::string, int> by_type;
  const auto types = zome::zome_system().panel_types();
  for (int t : r.face_panel_type) by_type[t >= 0 ? types[t].code : "none"] += 1;
  report["panels_by_type"] = by_type;
  report["status"] = r.status;
  return report;
}

}  // namespace facet::zome_panel
