// facet zome panel: Zometool paneling of a freeform disk patch with the planar convex panels of
// P (Chapter 10). See docs/zome_panel.md.
#include <atomic>
#include <csignal>
#include <iostream>
#include <sstream>

#include "cli.h"
#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/zome/io.h"
#include "facet/zome_panel/panel.h"
#include "facet/zome_panel/prepare.h"
#include "facet/zome_panel/report.h"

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
  std::string component;
  std::vector<double> cut_plane;
  bool fill_holes = false, cut_seams = false;
  bool skip_check = false;
  CommonOptions common;
};

void run_panel(PanelCmdOptions& o) {
  run("zome panel", o.common, [&](json& report) {
    for (const auto& out : o.outputs) zome::model_format_from_path(out);  // fail early
    PanelOptions p = o.panel;
    p.b1 = o.b1;
    p.target_faces = o.faces;
    set_mode(p, o.mode, o.plane, o.plane_type, o.start);
    p.threads = o.common.threads;
    SigintGuard sigint;
    p.stop = &SigintGuard::flag();
    const PatchPreparation prep = preparation_from(o.component, o.cut_plane, o.fill_holes, o.cut_seams);
    PolyMesh mesh = read_mesh(o.input);
    if (prep.any()) {  // Section 10.5: make the input a disk first
      PreparedPatch pp = prepare_patch(mesh, prep);
      report["preparation"] = pp.to_json();
      mesh = std::move(pp.mesh);
    }
    require_disk(mesh, o.input);  // names the file
    Progress progress = stderr_progress("zome panel", o.common);
    const PanelResult r = panel_surface(mesh, p, progress);
    // One source with the Python API (zome_panel/report.h); the CLI adds the file names.
    report.update(report_json(r, p));
    report["input"] = o.input;
    if (!o.skip_check) {
      const PanelVerification v = verify_paneling(r, p);
      report["verification"] = v.report;
      if (!v.failure.empty()) throw SolverError(v.failure);
    }
    for (const auto& out : o.outputs) {
      const auto extra = zome::write_model(out, r.model);
      record_output(report, out);
      for (const auto& e : extra) record_output(report, e);
    }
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
      "  facet zome panel suzanne.obj -o face.zome.json --faces 100 --cut-plane 0,0,0.3,0,0,1 "
      "--component largest --fill-holes\n"
      "Outputs by extension: .zome.json .vef .mesh.json .obj .ply .off .csv (bill of materials).");
  sp->add_option("input", o->input, "Disk-topology triangle patch (.obj .off .ply .stl)")->required();
  sp->add_option("-o,--output", o->outputs, "Output model(s), repeatable")->required();
  sp->add_option("--b1", o->b1, "World length of the medium blue strut b1 (input units)");
  sp->add_option("--faces", o->faces, "Target panel count (sets b1 when --b1 is not given)");
  sp->add_option("--mode", o->mode, "free (default) or symmetry (Section 10.3)");
  sp->add_option("--plane", o->plane, "Symmetry plane x,y,z,nx,ny,nz")->delimiter(',')->expected(6);
  sp->add_option("--plane-type", o->plane_type, "Zome plane type aligned with the plane: 1, 2, 3 (default 1)");
  sp->add_option("--start", o->start, "Start point x,y,z (default: the harmonic centre)")->delimiter(',')->expected(3);
  sp->add_option("--cut-plane", o->cut_plane,
                 "Keep only the faces in front of the plane x,y,z,nx,ny,nz (Section 10.5: cut a "
                 "closed mesh open)")
      ->delimiter(',')
      ->expected(6);
  sp->add_option("--component", o->component,
                 "largest: panel the largest connected component (after splitting non-manifold "
                 "vertices into their fans)");
  sp->add_flag("--fill-holes", o->fill_holes,
               "Close every boundary loop but the longest by a fan (holes smaller than a panel)");
  sp->add_flag("--cut-seams", o->cut_seams,
               "Cut a patch with several boundary loops open along the shortest paths between "
               "its loops (Section 10.5)");
  sp->add_option("--alpha", o->panel.alpha, "Cost weight of E_orient (default 2/3, Section 10.4)");
  sp->add_option("--max-depth", o->panel.max_depth, "Panels per segment filling (default 5)");
  sp->add_option("--branching", o->panel.branching, "Lowest-cost panels tried per active strut (default 24)");
  sp->add_option("--fill-budget", o->panel.fill_budget, "Recursion steps per segment filling (default 3000)");
  sp->add_option("--repair-radius", o->panel.repair_radius,
                 "Deadlock repair: the k-th repair in a place deletes within max(1, k - tabu) x this x b2 (default 1)");
  sp->add_option("--repair-radius-steps", o->panel.repair_radius_steps,
                 "Deadlock repair: the radius stops growing after this many repairs in a place (default 4: never)");
  sp->add_option("--repair-band", o->panel.repair_band,
                 "Deadlock repair: > 0 keeps the panels more than k x this panel depths behind the segment (default 0: none)");
  sp->add_option("--repair-tabu", o->panel.repair_tabu,
                 "Deadlock repair: the 2nd .. (this + 1)-th repair in a place keeps the radius and forbids one more ring of panels around the segment (default 2; 0: the radius grows at every repair)");
  sp->add_option("--max-repairs-per-place", o->panel.max_repairs_per_place,
                 "Deadlock repair: a place is given up (left open) after this + --repair-tabu repairs (default 4)");
  sp->add_option("--min-coverage", o->panel.min_coverage,
                 "Status complete only if Z covers this fraction of the patch's area; else low_coverage (default 0.9)");
  sp->add_option("--repair-shuffle", o->panel.repair_shuffle,
                 "Deadlock repair: the re-fill near the failed place is queued by G + u x this panel depths, u random (default 0: G)");
  sp->add_option("--repair-lead", o->panel.repair_lead,
                 "Deadlock repair: the re-fill near the failed place starts there, queued up to this many panel depths earlier (< 0: later; default 0)");
  sp->add_option("--seed", o->panel.seed, "Seed of --repair-shuffle (default 1; the same seed gives the same result)");
  sp->add_option("--time-limit", o->panel.time_limit, "Seconds; then the partial paneling is written (default 0: none)");
  sp->add_flag("--no-check", o->skip_check, "Skip the independent exact check of the result");
  add_common_options(*sp, o->common);
  sp->callback([o] { run_panel(*o); });
}

static CommandRegistrar reg(62, &register_zome_panel);

}  // namespace
}  // namespace facet::cli
