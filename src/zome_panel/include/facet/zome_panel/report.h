#pragma once
// `facet zome panel` around panel_surface (Chapter 10), shared by the CLI and the Python API:
// the mode options as given, the independent verification of a result, and the report. The CLI
// adds what is about files (input path, files written, command, version, total time).
#include <string>
#include <vector>

#include "facet/core/report.h"
#include "facet/zome_panel/panel.h"

namespace facet::zome_panel {

/// Sets the mode of `options` from the CLI's values: `mode` "free" or "symmetry" (Section
/// 10.3; then `plane` = {x, y, z, nx, ny, nz} and `plane_type` 1, 2 or 3), `start` = {x, y, z}
/// or empty (the harmonic centre). Throws InputError with the CLI's message otherwise.
void set_mode(PanelOptions& options, const std::string& mode, const std::vector<double>& plane,
              int plane_type, const std::vector<double>& start);

/// The independent check of a result: check_paneling, zome::check_model and, in symmetry mode,
/// exact mirror symmetry. `report` is the "verification" section; `failure` the message of the
/// SolverError to raise ("" when the result passed).
struct PanelVerification {
  json report;
  std::string failure;
};
PanelVerification verify_paneling(const PanelResult& result, const PanelOptions& options);

/// "options", "result", "mode_table_10_1" (A/F, U/S1, ...), "panels_by_type" (T01..T29,
/// Q001..Q118) and "status".
json report_json(const PanelResult& result, const PanelOptions& options);

}  // namespace facet::zome_panel
