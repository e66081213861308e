// facet zome panel: Zometool paneling of a freeform disk patch with the planar convex panels of
// P (Chapter 10). See docs/zome_panel.md.
#include <atomic>
#include <csignal>
#include <iostream>
#include <map>
#include <sstream>

#include "cli.h"
#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/zome/io.h"
#include "facet/zome/system.h"
#include "facet/zome_panel/check.h"
#include "facet/zome_panel/panel.h"

namespace facet::cli {
namespace {

using namespace facet::zome_panel;

struct PanelCmdOptions {
  std::string input;
  std::vector<std::string> outputs;
  double b1 = 0;
  int faces = 0;
  std::string mode = "free";
  std::vector<double> plane, start;
  int plane_type = 1;
  PanelOptions panel;
  bool skip_check = false;
  CommonOptions common;
};

zome::GVec plane_normal_in_zome_frame(int type) {
  for (const auto& pl : zome::zome_system().planes())
    if (pl.type == type) return pl.normal;
  throw InputError("zome panel: no plane of type " + std::to_string(type));
}

void run_panel(PanelCmdOptions& o) {
  run("zome panel", o.common, [&](json& report) {
    for (const auto& out : o.outputs) zome::model_format_from_path(out);  // fail early
    PanelOptions p = o.panel;
    p.b1 = o.b1;
    p.target_faces = o.faces;
    if (o.mode == "symmetry") {
      p.mode = Mode::Symmetry;
      if (o.plane.size() != 6) throw InputError("zome panel: symmetry mode needs --plane x,y,z,nx,ny,nz");
      p.plane_point = {o.plane[0], o.plane[1], o.plane[2]};
      p.plane_normal = {o.plane[3], o.plane[4], o.plane[5]};
      p.plane_type = o.plane_type;
    } else if (o.mode != "free") {
      throw InputError("zome panel: --mode must be free or symmetry");
    }
    if (!o.start.empty()) {
      if (o.start.size() != 3) throw InputError("zome panel: --start needs x,y,z");
      p.has_start = true;
      p.start = {o.start[0], o.start[1], o.start[2]};
    }
    p.threads = o.common.threads;
    SigintGuard sigint;
    p.stop = &SigintGuard::flag();
    const PolyMesh mesh = read_mesh(o.input);
    require_disk(mesh, o.input);  // names the file
    Progress progress = stderr_progress("zome panel", o.common);
    const PanelResult r = panel_surface(mesh, p, progress);
    report["input"] = o.input;
    report["options"] = {{"b1", p.b1 > 0 ? json(p.b1) : json(nullptr)},
                         {"faces", o.faces},
                         {"b1_used", r.model.transform.scale * zome::kPhi},
                         {"mode", o.mode},
                         {"plane_type", p.mode == Mode::Symmetry ? json(p.plane_type) : json(nullptr)},
                         {"alpha", p.alpha},
                         {"max_depth", p.max_depth},
                         {"branching", p.branching},
                         {"fill_budget", p.fill_budget},
                         {"time_limit", p.time_limit}};
    report["result"] = r.to_json();
    report["mode_table_10_1"] = std::string(p.has_start ? "U/" : "A/") +
                                (p.mode == Mode::Free ? std::string("F") : "S" + std::to_string(p.plane_type));
    // Panels by type (stable codes T01..T29, Q001..Q118).
    std::map<std::string, int> by_type;
    const auto types = zome::zome_system().panel_types();
    for (int t : r.face_panel_type) by_type[t >= 0 ? types[t].code : "none"] += 1;
    report["panels_by_type"] = by_type;
    // Independent check; also `facet zome check`'s exact model check.
    json verification;
    if (!o.skip_check) {
      const PanelingCheck c = check_paneling(r.model);
      verification["paneling"] = c.to_json();
      zome::ZomeModel copy = r.model;
      const zome::CheckResult mc = zome::check_model(copy);
      verification["zome_check"] = {{"valid", mc.valid}, {"issues", mc.issues.size()}};
      if (p.mode == Mode::Symmetry) {
        const bool sym = is_mirror_symmetric(r.model, plane_normal_in_zome_frame(p.plane_type));
        verification["mirror_symmetric"] = sym;
        if (!sym) throw SolverError("zome panel: the result is not exactly mirror-symmetric");
      }
      report["verification"] = verification;
      if (!c.valid || !mc.valid)
        throw SolverError("zome panel: the paneling failed the independent check" +
                          (!c.issues.empty()    ? " (" + c.issues.front() + ")"
                           : !mc.issues.empty() ? " (zome check: " + mc.issues.front().message + ")"
                                                : std::string()));
    }
    for (const auto& out : o.outputs) {
      const auto extra = zome::write_model(out, r.model);
      record_output(report, out);
      for (const auto& e : extra) record_output(report, e);
    }
    report["status"] = r.status;
    const auto& s = r.stats;
    std::ostringstream line;
    line << o.input << ": " << s.faces << " panels (" << s.quads << " quads, " << s.triangles
         << " triangles, " << s.panel_types_used << " types), red/blue/yellow " << int(100 * s.red + 0.5)
         << "/" << int(100 * s.blue + 0.5) << "/" << int(100 * s.yellow + 0.5) << " %, fixes "
         << r.fixes << ", rms " << s.rms_distance << " of the diagonal, covered "
         << int(1000 * s.covered_area_fraction + 0.5) / 10.0 << " %, " << r.status << ", "
         << r.field_seconds + r.grow_seconds << " s";
    say(o.common, line.str());
    return 0;
  });
}

void register_zome_panel(CLI::App& app) {
  auto* zome = app.get_subcommand("zome");
  auto o = std::make_shared<PanelCmdOptions>();
  auto* sp = zome->add_subcommand(
      "panel", "Panel a disk-topology patch with planar convex Zometool panels (Chapter 10)");
  sp->footer(
      "Examples:\n  facet zome panel patch.off -o patch.zome.json --faces 300\n"
      "  facet zome panel mask.obj -o mask.zome.json -o mask.csv --b1 0.1 --mode symmetry "
      "--plane 0,0,0,1,0,0\n"
      "Outputs by extension: .zome.json .vef .mesh.json .obj .ply .off .csv (bill of materials).");
  sp->add_option("input", o->input, "Disk-topology triangle patch (.obj .off .ply .stl)")->required();
  sp->add_option("-o,--output", o->outputs, "Output model(s), repeatable")->required();
  sp->add_option("--b1", o->b1, "World length of the medium blue strut b1 (input units)");
  sp->add_option("--faces", o->faces, "Target panel count (sets b1 when --b1 is not given)");
  sp->add_option("--mode", o->mode, "free (default) or symmetry (Section 10.3)");
  sp->add_option("--plane", o->plane, "Symmetry plane x,y,z,nx,ny,nz")->delimiter(',')->expected(6);
  sp->add_option("--plane-type", o->plane_type, "Zome plane type aligned with the plane: 1, 2, 3 (default 1)");
  sp->add_option("--start", o->start, "Start point x,y,z (default: the harmonic centre)")->delimiter(',')->expected(3);
  sp->add_option("--alpha", o->panel.alpha, "Cost weight of E_orient (default 2/3, Section 10.4)");
  sp->add_option("--max-depth", o->panel.max_depth, "Panels per segment filling (default 5)");
  sp->add_option("--branching", o->panel.branching, "Lowest-cost panels tried per active strut (default 24)");
  sp->add_option("--fill-budget", o->panel.fill_budget, "Recursion steps per segment filling (default 3000)");
  sp->add_option("--time-limit", o->panel.time_limit, "Seconds; then the partial paneling is written (default 0: none)");
  sp->add_flag("--no-check", o->skip_check, "Skip the independent exact check of the result");
  add_common_options(*sp, o->common);
  sp->callback([o] { run_panel(*o); });
}

static CommandRegistrar reg(62, &register_zome_panel);

}  // namespace
}  // namespace facet::cli
