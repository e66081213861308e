// facet panels: the panel schedule of a planar-panel mesh (flat outlines, stock rectangles,
// corner angles, fold angles) for ordering and cutting glass, sheet or timber panels.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>

#include "cli.h"
#include "facet/core/errors.h"
#include "facet/core/io.h"
#include "facet/core/nesting.h"
#include "facet/core/panels.h"

namespace facet::cli {
namespace {

namespace fs = std::filesystem;

struct PanelsOptions {
  std::string input, csv, edges, outlines, sheet, units;
  double spacing = -1, sheet_width = 0, kerf = 0;
  double planarity_tol = 1e-8;
  bool allow_nonplanar = false, allow_oversize = false, keep_partial = false;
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

/// "2500x1250" -> {2500, 1250}.
NestingOptions parse_sheet(const std::string& text, double kerf) {
  NestingOptions n;
  n.kerf = kerf;
  const auto x = text.find_first_of("xX");
  char* end = nullptr;
  if (x != std::string::npos) {
    const std::string w = text.substr(0, x), h = text.substr(x + 1);
    n.sheet_width = std::strtod(w.c_str(), &end);
    const bool w_ok = !w.empty() && *end == '\0';
    n.sheet_height = std::strtod(h.c_str(), &end);
    if (w_ok && !h.empty() && *end == '\0' && n.sheet_width > 0 && n.sheet_height > 0) return n;
  }
  throw InputError("--sheet: expected WIDTHxHEIGHT with positive numbers (e.g. 2500x1250), got '" + text + "'");
}

/// OUT.svg -> OUT-3.svg for sheet index 2.
std::string sheet_file(const std::string& path, int sheet) {
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + "-" + std::to_string(sheet + 1) + p.extension().string())).string();
}

/// The planarity condition: every face's corners within `tol` of the bounding-box diagonal
/// from its plane (panels.h: FlatPanel::deviation).
void add_planarity(const PanelSchedule& s, const PanelsOptions& o, FabricationReport& fab) {
  const double diag = std::max(s.bbox_diagonal, 1e-300);
  std::vector<long> nonplanar;
  for (const FlatPanel& p : s.panels)
    if (p.deviation / diag > o.planarity_tol) nonplanar.push_back(p.face);
  fab.add("planar_faces",
          "every face's corners lie within --planarity-tol (" + fmt(o.planarity_tol, "%.3g") +
              " of the bounding-box diagonal) of its plane",
          "face", nonplanar)
      .allowed = o.allow_nonplanar;
}

void report_figures(const PanelSchedule& s, const PanelsOptions& o, json& report) {
  const double diag = std::max(s.bbox_diagonal, 1e-300);
  double min_angle = HUGE_VAL, max_angle = 0, min_edge = HUGE_VAL, max_edge = 0, min_area = HUGE_VAL,
         max_area = 0, max_w = 0, max_h = 0, max_fold = 0;
  int worst = 0, boundary_edges = 0;
  for (std::size_t i = 0; i < s.panels.size(); ++i) {
    const FlatPanel& p = s.panels[i];
    if (p.deviation > s.panels[worst].deviation) worst = static_cast<int>(i);
    min_angle = std::min(min_angle, p.min_angle_deg), max_angle = std::max(max_angle, p.max_angle_deg);
    min_edge = std::min(min_edge, p.min_edge), max_edge = std::max(max_edge, p.max_edge);
    min_area = std::min(min_area, p.area), max_area = std::max(max_area, p.area);
    max_w = std::max(max_w, p.rect_width), max_h = std::max(max_h, p.rect_height);
  }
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
}

/// The outline files: one per sheet with --sheet, else one layout of all panels.
void add_outline_files(const PanelSchedule& s, const SheetNesting* nesting, const PanelsOptions& o,
                       PendingOutputs& outputs, json& report) {
  const std::string e = lower_extension(o.outlines);
  const LengthUnit unit = parse_length_unit(o.units);
  if (e == ".csv") {
    std::ostringstream out;
    write_outlines_csv(out, s);
    outputs.add(o.outlines, out.str());
  } else if (nesting) {
    for (int k = 0; k < nesting->sheets; ++k) {
      std::ostringstream out;
      if (e == ".svg") write_sheet_svg(out, s, *nesting, k, unit);
      else write_sheet_dxf(out, s, *nesting, k, unit);
      outputs.add(sheet_file(o.outlines, k), out.str());
    }
  } else {
    double mean_h = 0;
    for (const FlatPanel& p : s.panels) mean_h += p.rect_height / static_cast<double>(s.panels.size());
    const double spacing = o.spacing >= 0 ? o.spacing : 0.1 * mean_h;
    const OutlineLayout layout = layout_outlines(s, spacing, o.sheet_width);
    std::ostringstream out;
    if (e == ".svg") write_outlines_svg(out, s, layout);
    else write_outlines_dxf(out, s, layout);
    outputs.add(o.outlines, out.str());
    report["layout"] = {{"width", layout.width}, {"height", layout.height}, {"spacing", spacing},
                        {"row_width", o.sheet_width}};
  }
}

int run_panels(const PanelsOptions& o, json& report) {
  check_outputs({o.csv, o.edges, o.outlines}, {}, o.input);
  Progress progress = stderr_progress("panels", o.common);
  if (!o.outlines.empty()) {
    const std::string e = lower_extension(o.outlines);
    if (e != ".svg" && e != ".dxf" && e != ".csv")
      throw InputError(o.outlines + ": --outlines must end in .svg, .dxf or .csv");
  }
  parse_length_unit(o.units);  // a bad unit is refused before reading
  std::optional<NestingOptions> sheet;
  if (!o.sheet.empty()) sheet = parse_sheet(o.sheet, o.kerf);
  const PolyMesh mesh = read_mesh(o.input);
  progress("flatten", -1, std::to_string(mesh.n_faces()) + " faces");
  const PanelSchedule s = panel_schedule(mesh);
  report_figures(s, o, report);

  FabricationReport fab;
  add_planarity(s, o, fab);
  std::optional<SheetNesting> nesting;
  if (sheet) {
    progress("nest", -1, std::to_string(s.panels.size()) + " panels on " + o.sheet + " sheets");
    nesting = nest_on_sheets(s, *sheet);
    verify_nesting(s, *nesting, fab, 1e-9 * std::max(1.0, std::max(sheet->sheet_width, sheet->sheet_height)));
    for (auto& c : fab.conditions)
      if (c.name == "fits_sheet") c.allowed = o.allow_oversize;
    report["sheets"] = {{"count", nesting->sheets}, {"width", sheet->sheet_width}, {"height", sheet->sheet_height},
                        {"kerf", sheet->kerf}, {"utilization", nesting->utilization},
                        {"oversize_panels", nesting->oversize.size()}};
    say(o.common, "  " + std::to_string(nesting->sheets) + " sheets of " + o.sheet + " (kerf " + fmt(o.kerf) +
                      "), " + fmt(100 * nesting->utilization, "%.1f") + " % of their area used");
  }
  if (!o.units.empty()) report["units"] = o.units;

  // Everything is computed before anything is written; each file is written atomically, and
  // only if the panels can be built (or --keep-partial).
  PendingOutputs outputs;
  const SheetNesting* n = nesting ? &*nesting : nullptr;
  if (!o.csv.empty()) {
    std::ostringstream out;
    write_panels_csv(out, s, n);
    outputs.add(o.csv, out.str());
  }
  if (!o.edges.empty()) {
    std::ostringstream out;
    write_edges_csv(out, s);
    outputs.add(o.edges, out.str());
  }
  if (!o.outlines.empty()) add_outline_files(s, n, o, outputs, report);
  return conclude_fabrication(fab, outputs, o.keep_partial, o.input, o.common, report);
}

constexpr const char* kPanelsFooter =
    "Every face is laid flat in its own plane, seen from the front (the side its normal points\n"
    "to), turned so that its smallest enclosing rectangle (the stock sheet) is axis-aligned.\n"
    "Faces must be planar (--planarity-tol, relative to the bounding-box diagonal; else exit 1 and\n"
    "nothing written, unless --allow-nonplanar or --keep-partial).\n"
    "Examples:\n"
    "  facet planarize roof.obj -o roof_planar.obj\n"
    "  facet panels roof_planar.obj --csv panels.csv --edges edges.csv --outlines cut.dxf\n"
    "  facet panels roof_planar.obj --outlines cut.svg --spacing 20 --sheet-width 3000\n"
    "  facet panels roof_planar.obj --units mm --sheet 2500x1250 --kerf 3 --outlines cut.dxf --csv panels.csv";

void register_panels(CLI::App& app) {
  auto o = std::make_shared<PanelsOptions>();
  auto* sub = app.add_subcommand(
      "panels", "Panel schedule of a planar-panel mesh: flat outlines (SVG/DXF), stock rectangles, angles, folds");
  sub->footer(kPanelsFooter);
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
  sub->add_option("--sheet", o->sheet,
                  "Nest the outlines onto sheets WIDTHxHEIGHT (model units): one --outlines file per sheet, "
                  "OUT-1.svg, OUT-2.svg, ...; --csv says which sheet each panel is on");
  sub->add_option("--kerf", o->kerf, "Gap between nested outlines and to the sheet's edges (model units)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--units", o->units, "What one model unit is, written into the SVG (width/height) and DXF ($INSUNITS)")
      ->check(CLI::IsMember({"mm", "m", "in"}));
  sub->add_flag("--allow-nonplanar", o->allow_nonplanar,
                "Accept faces beyond --planarity-tol (they are laid flat onto their plane)");
  sub->add_flag("--allow-oversize", o->allow_oversize,
                "Accept panels larger than a sheet (left off the sheets, sheet 0 in --csv)");
  sub->add_flag("--keep-partial", o->keep_partial, "Write the outputs even when a fabrication condition fails");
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
