// facet panels: the panel schedule of a planar-panel mesh (flat outlines, stock rectangles,
// corner angles, fold angles) for ordering and cutting glass, sheet or timber panels.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli.h"
#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/core/panels.h"

namespace facet::cli {
namespace {

namespace fs = std::filesystem;

struct PanelsOptions {
  std::string input, csv, edges, outlines;
  double spacing = -1, sheet_width = 0;
  double planarity_tol = 1e-8;
  CommonOptions common;
};

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return e;
}

std::string fmt(double x, const char* f = "%.6g") {
  char buf[40];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

int run_panels(const PanelsOptions& o, json& report) {
  Progress progress = stderr_progress("panels", o.common);
  if (!o.outlines.empty()) {
    const std::string e = lower_extension(o.outlines);
    if (e != ".svg" && e != ".dxf" && e != ".csv")
      throw InputError(o.outlines + ": --outlines must end in .svg, .dxf or .csv");
  }
  const PolyMesh mesh = read_mesh(o.input);
  progress("flatten", -1, std::to_string(mesh.n_faces()) + " faces");
  const PanelSchedule s = panel_schedule(mesh);
  const double diag = std::max(s.bbox_diagonal, 1e-300);

  // A schedule of faces that are not planar would describe panels that cannot be built.
  int worst = 0;
  for (std::size_t i = 0; i < s.panels.size(); ++i)
    if (s.panels[i].deviation > s.panels[worst].deviation) worst = static_cast<int>(i);
  const double rel = s.panels[worst].deviation / diag;
  if (rel > o.planarity_tol)
    throw InputError(o.input + ": face " + std::to_string(s.panels[worst].face) +
                     " is not planar (a corner is " + fmt(rel, "%.3g") +
                     " of the bounding-box diagonal off its plane, --planarity-tol " +
                     fmt(o.planarity_tol, "%.3g") + "); planarize the mesh first (facet planarize)");

  double min_angle = HUGE_VAL, max_angle = 0, min_edge = HUGE_VAL, max_edge = 0, min_area = HUGE_VAL,
         max_area = 0, max_w = 0, max_h = 0, mean_h = 0, max_fold = 0;
  for (const FlatPanel& p : s.panels) {
    min_angle = std::min(min_angle, p.min_angle_deg), max_angle = std::max(max_angle, p.max_angle_deg);
    min_edge = std::min(min_edge, p.min_edge), max_edge = std::max(max_edge, p.max_edge);
    min_area = std::min(min_area, p.area), max_area = std::max(max_area, p.area);
    max_w = std::max(max_w, p.rect_width), max_h = std::max(max_h, p.rect_height);
    mean_h += p.rect_height / static_cast<double>(s.panels.size());
  }
  int boundary_edges = 0;
  for (const PanelEdge& e : s.edges) {
    if (e.face1 < 0) ++boundary_edges;
    max_fold = std::max(max_fold, std::abs(e.fold_angle_deg));
  }

  report["input"] = o.input;
  report["panels"] = s.panels.size();
  report["edges"] = s.edges.size();
  report["boundary_edges"] = boundary_edges;
  report["planarity_tolerance"] = o.planarity_tol;
  report["max_deviation"] = s.max_deviation;
  report["max_deviation_relative"] = s.max_deviation / diag;
  report["worst_face"] = s.panels[worst].face;
  report["total_area"] = s.total_area;
  report["total_rect_area"] = s.total_rect_area;
  report["utilization"] = s.total_rect_area > 0 ? s.total_area / s.total_rect_area : 0.0;
  report["nonconvex_panels"] = s.nonconvex_panels;
  report["area"] = {{"min", min_area}, {"max", max_area}};
  report["edge_length"] = {{"min", min_edge}, {"max", max_edge}};
  report["corner_angle_deg"] = {{"min", min_angle}, {"max", max_angle}};
  report["largest_rect"] = {{"width", max_w}, {"height", max_h}};
  report["max_abs_fold_angle_deg"] = max_fold;

  // Everything is computed before anything is written; each file is written atomically.
  std::string outlines_text;
  if (!o.outlines.empty()) {
    const double spacing = o.spacing >= 0 ? o.spacing : 0.1 * mean_h;
    const OutlineLayout layout = layout_outlines(s, spacing, o.sheet_width);
    std::ostringstream out;
    const std::string e = lower_extension(o.outlines);
    if (e == ".svg") write_outlines_svg(out, s, layout);
    else if (e == ".dxf") write_outlines_dxf(out, s, layout);
    else write_outlines_csv(out, s);
    outlines_text = out.str();
    if (e != ".csv")
      report["layout"] = {{"width", layout.width}, {"height", layout.height}, {"spacing", spacing},
                          {"row_width", o.sheet_width}};
  }
  auto write = [&](const std::string& path, const std::string& text) {
    write_text(path, text);
    record_output(report, path);
  };
  if (!o.csv.empty()) {
    std::ostringstream out;
    write_panels_csv(out, s);
    write(o.csv, out.str());
  }
  if (!o.edges.empty()) {
    std::ostringstream out;
    write_edges_csv(out, s);
    write(o.edges, out.str());
  }
  if (!o.outlines.empty()) write(o.outlines, outlines_text);

  say(o.common, o.input + ": " + std::to_string(s.panels.size()) + " panels, area " + fmt(s.total_area) +
                    ", stock rectangles " + fmt(s.total_rect_area) + " (" +
                    fmt(100.0 * s.total_area / std::max(s.total_rect_area, 1e-300), "%.1f") + " % used)");
  say(o.common, "  planarity: largest corner-plane distance " + fmt(s.max_deviation, "%.3g") + " (" +
                    fmt(s.max_deviation / diag, "%.3g") + " of the diagonal, face " +
                    std::to_string(s.panels[worst].face) + "); " + std::to_string(s.nonconvex_panels) +
                    " non-convex panels");
  say(o.common, "  corner angles " + fmt(min_angle, "%.2f") + " - " + fmt(max_angle, "%.2f") +
                    " deg, edges " + fmt(min_edge) + " - " + fmt(max_edge) + ", largest rectangle " +
                    fmt(max_w) + " x " + fmt(max_h) + ", largest fold " + fmt(max_fold, "%.2f") + " deg");
  return 0;
}

void register_panels(CLI::App& app) {
  auto o = std::make_shared<PanelsOptions>();
  auto* sub = app.add_subcommand(
      "panels", "Panel schedule of a planar-panel mesh: flat outlines (SVG/DXF), stock rectangles, angles, folds");
  sub->footer(
      "Every face is laid flat in its own plane, seen from the front (the side its normal points\n"
      "to), turned so that its smallest enclosing rectangle (the stock sheet) is axis-aligned.\n"
      "Faces must be planar (--planarity-tol, relative to the bounding-box diagonal).\n"
      "Examples:\n"
      "  facet planarize roof.obj -o roof_planar.obj\n"
      "  facet panels roof_planar.obj --csv panels.csv --edges edges.csv --outlines cut.dxf\n"
      "  facet panels roof_planar.obj --outlines cut.svg --spacing 20 --sheet-width 3000");
  sub->add_option("mesh", o->input, "Mesh with planar faces (OBJ, OFF, PLY, STL)")->required();
  sub->add_option("--csv", o->csv, "Panel schedule: one row per face (area, edges, angles, rectangle, frame)");
  sub->add_option("--edges", o->edges, "Edge schedule: one row per edge (length, faces, fold angle)");
  sub->add_option("--outlines", o->outlines,
                  "Flat outlines, laid out for cutting (.svg, .dxf) or as corner coordinates (.csv)");
  sub->add_option("--spacing", o->spacing,
                  "Gap between laid-out panels in model units (default: 10 % of the mean rectangle height)");
  sub->add_option("--sheet-width", o->sheet_width, "Largest row width of the layout (0: about square)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--planarity-tol", o->planarity_tol,
                  "Largest corner-plane distance accepted, relative to the bounding-box diagonal")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_common_options(*sub, o->common);
  sub->callback([o] { run("panels", o->common, [&](json& report) { return run_panels(*o, report); }); });
}

CommandRegistrar registrar(35, &register_panels);

}  // namespace
}  // namespace facet::cli
