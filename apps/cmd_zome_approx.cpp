// facet zome approx: Zometool shape approximation of a closed surface (Chapter 9). See
// docs/zome_approx.md.
#include <omp.h>

#include <csignal>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli.h"
#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/zome/io.h"
#include "facet/zome/model.h"
#include "facet/zome_approx/approx.h"
#include "facet/zome_approx/report.h"

namespace facet::cli {
namespace {

using namespace facet::zome_approx;

struct ApproxCmdOptions {
  std::string input, output, init, vef, obj, bom;
  std::string schedule = "budget";
  std::string preset = "close";  // the library's defaults (kClosePreset)
  ApproxOptions o;
  CommonOptions common;
};

std::string table(const EnergyTerms& a, const EnergyTerms& b, const EnergyWeights& w) {
  std::ostringstream s;
  s << std::setprecision(4);
  auto row = [&](const char* name, double x, double y) {
    s << "  " << std::left << std::setw(14) << name << std::right << std::setw(11) << x << std::setw(6)
      << int(std::lround(a.total > 0 ? 100 * x / a.total : 0)) << "%" << std::setw(11) << y << std::setw(6)
      << int(std::lround(b.total > 0 ? 100 * y / b.total : 0)) << "%\n";
  };
  s << "                  initial            final\n";
  row("E_distance", w.w_distance * a.distance, w.w_distance * b.distance);
  row("E_orientation", w.w_orientation * a.orientation, w.w_orientation * b.orientation);
  row("E_fairing", w.w_fairing * a.fairing, w.w_fairing * b.fairing);
  row("E_complexity", w.w_complexity * a.complexity, w.w_complexity * b.complexity);
  row("E", a.total, b.total);
  return s.str();
}

int run_approx(ApproxCmdOptions& c, json& report) {
  zome::model_format_from_path(c.output);  // bad extension: exit 2 before any work
  PolyMesh mesh = read_mesh(c.input);
  if (!c.init.empty()) c.o.init = zome::read_model(c.init);
  c.o.anneal.threads = c.common.threads > 0 ? c.common.threads : omp_get_max_threads();
  SigintGuard sigint;
  c.o.anneal.stop = &SigintGuard::flag();
  Progress progress = stderr_progress("zome approx", c.common);
  ApproxResult r;
  try {
    r = approximate(mesh, c.o, progress);
  } catch (const TopologyError& e) {
    throw TopologyError(c.input + ": " + e.what());
  } catch (const InputError& e) {
    throw InputError((c.init.empty() ? c.input : c.init) + ": " + e.what());
  }
  if (!r.check.valid)
    throw SolverError("internal: the result fails zome check: " +
                      (r.check.issues.empty() ? std::string() : r.check.issues[0].message));

  const EnergyWeights& w = c.o.weights;
  // One source with the Python API (zome_approx/report.h); the CLI adds the file names.
  report.update(report_json(r, c.o, c.init));
  report["input"] = c.input;

  write_model(c.output, r.model);
  record_output(report, c.output);
  for (const std::string* extra : {&c.vef, &c.obj, &c.bom})
    if (!extra->empty()) {
      for (const auto& p : write_model(*extra, r.model)) record_output(report, p);
      record_output(report, *extra);
    }
  if (!c.common.quiet) {
    std::ostringstream s;
    s << std::setprecision(4);
    s << c.input << " -> " << c.output << ": " << r.model.nodes.size() << " nodes, " << r.model.struts.size()
      << " struts, " << r.model.faces.size() << " faces; genus " << r.output_genus << " (input "
      << r.input_genus << "); b1 = " << r.b1 << "\n";
    s << table(r.anneal.start, r.anneal.end, w);
    s << "  distance to input (of bbox diagonal): RMS " << 100 * r.distance_final.rms << " %, max "
      << 100 * r.distance_final.max << " % (initial " << 100 * r.distance_initial.rms << " %, "
      << 100 * r.distance_initial.max << " %)\n";
    s << "  intersecting face pairs: " << r.intersections.face_pairs << "; zome check: "
      << (r.check.valid ? "valid" : "INVALID") << "; " << r.anneal.status << " after "
      << r.anneal.seconds << " s, " << r.anneal.accepted << "/" << r.anneal.proposals << " moves accepted";
    std::cout << s.str() << std::endl;
  }
  return 0;
}

void register_zome_approx(CLI::App& app) {
  CLI::App* zome = app.get_subcommand("zome");
  auto c = std::make_shared<ApproxCmdOptions>();
  auto* s = zome->add_subcommand("approx", "Approximate a closed surface by a Zome mesh of the same "
                                           "genus (Chapter 9: voxels + simulated annealing)");
  s->footer("Examples:\n  facet zome approx bunny.obj -o bunny.zome.json --nodes 390 --time-limit 300\n"
            "  facet zome approx torus.obj -o t.zome.json --b1 0.2 --threads 1 --seed 3");
  s->add_option("input", c->input, "Closed 2-manifold triangle mesh (OBJ/OFF/PLY/STL)")->required();
  s->add_option("-o,--output", c->output, "Output model (.zome.json; also .vef, .mesh.json)")->required();
  auto* b1 = s->add_option("--b1", c->o.b1, "Medium blue strut length in input units (voxel size, 9.2)")
                 ->check(CLI::PositiveNumber);
  auto* nodes = s->add_option("--nodes", c->o.nodes, "Pick b1 for about N initial nodes")->check(CLI::Range(8, 10000000));
  b1->excludes(nodes);
  s->add_option("--init", c->init, "Start from this closed Zome mesh instead of the voxelization")
      ->excludes(b1)->excludes(nodes);
  s->add_option("--time-limit", c->o.anneal.time_limit, "Seconds of annealing; <= 0: until T < T_min")
      ->capture_default_str();
  s->add_option("--seed", c->o.anneal.seed, "Random seed")->capture_default_str();
  s->add_option("--vef", c->vef, "Also write a vZome .vef");
  s->add_option("--obj", c->obj, "Also write an .obj (faces and struts)");
  s->add_option("--bom", c->bom, "Also write the bill of materials .csv");
  auto& w = c->o.weights;
  s->add_option("--preset", c->preset,
                "close: w_d 30 and T_min 1e-3 (closer to S at the same budget, see "
                "docs/zome_approx.md); dissertation: Section 9.6's w_d 10 and T_min 1e-5; "
                "explicit --w-distance / --t-min win")
      ->check(CLI::IsMember({"dissertation", "close"}))
      ->capture_default_str();
  auto* w_distance = s->add_option("--w-distance", w.w_distance, "w_d (9.4; default: the preset's, 30 or 10)");
  s->add_option("--w-orientation", w.w_orientation, "w_o")->capture_default_str();
  s->add_option("--w-fairing", w.w_fairing, "w_f")->capture_default_str();
  s->add_option("--w-complexity", w.w_complexity, "w_c")->capture_default_str();
  s->add_option("--n-target", w.n_target, "N_target (0: N0, the initial node count)")->capture_default_str();
  s->add_option("--inner-dmin", c->o.weights.inner.d_min, "Inner forbidden zone d_min (b0)")->capture_default_str();
  s->add_option("--inner-dmax", c->o.weights.inner.d_max, "Inner forbidden zone d_max (b0)")->capture_default_str();
  s->add_option("--inner-fmax", c->o.weights.inner.f_max, "Inner forbidden zone F_max")->capture_default_str();
  s->add_option("--outer-dmin", c->o.weights.outer.d_min, "Outer forbidden zone d_min (b0)")->capture_default_str();
  s->add_option("--outer-dmax", c->o.weights.outer.d_max, "Outer forbidden zone d_max (b0)")->capture_default_str();
  s->add_option("--outer-fmax", c->o.weights.outer.f_max, "Outer forbidden zone F_max")->capture_default_str();
  s->add_option("--t0", c->o.anneal.t0, "Initial temperature (0: 0.1 Stdev(dE), 9.6)")->capture_default_str();
  auto* t_min = s->add_option("--t-min", c->o.anneal.t_min, "T_min (default: the preset's, 1e-3 or 1e-5)");
  auto* alpha = s->add_option("--alpha", c->o.anneal.alpha, "Cooling factor per accepted move (--schedule accepted)")
                    ->capture_default_str();
  auto* schedule =
      s->add_option("--schedule", c->schedule,
                    "budget: T0 -> T_min over the time limit / max proposals; accepted: T0 alpha^cnt "
                    "(Section 9.6; the default when --alpha is given)")
          ->check(CLI::IsMember({"budget", "accepted"}))
          ->capture_default_str();
  s->add_flag("--three-step", c->o.three_step,
              "Section 9.6's 3-step strategy: three runs (budget split), w_o x5, x2.5, x1 while the "
              "outer F_max grows x1, x3, x10, N_target = the previous run's N");
  s->add_flag("!--allow-intersections", c->o.anneal.reject_intersections,
              "Do not reject moves whose faces intersect others (Section 9.6 as printed)");
  s->add_option("--max-proposals", c->o.anneal.max_proposals, "Stop after this many proposals (0: none)");
  add_common_options(*s, c->common);
  s->callback([c, alpha, schedule, w_distance, t_min] {
    const bool accepted = schedule->count() ? c->schedule == "accepted" : alpha->count() > 0;
    c->o.anneal.schedule = accepted ? Schedule::Accepted : Schedule::Budget;
    const Preset& preset = c->preset == "dissertation" ? kDissertationPreset : kClosePreset;
    if (!w_distance->count()) c->o.weights.w_distance = preset.w_distance;
    if (!t_min->count()) c->o.anneal.t_min = preset.t_min;
    run("zome approx", c->common, [&](json& report) { return run_approx(*c, report); });
  });
}

static CommandRegistrar reg(61, &register_zome_approx);

}  // namespace
}  // namespace facet::cli
