#pragma once
// One run of `facet pointfold` as the CLI and the Python API both make it (Chapter 7): the ISF
// height field where asked (Section 7.5), the rationalization, the element and die tables, their
// independent verification (verify.h, from the tables alone), the fabrication conditions, and
// the `--report` built from them. The CLI adds only what is about files (input path, files
// written) and writes the outputs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "facet/core/fabrication.h"
#include "facet/core/mesh.h"
#include "facet/core/progress.h"
#include "facet/core/report.h"
#include "facet/pointfold/rationalize.h"
#include "facet/pointfold/verify.h"

namespace facet::pointfold {

/// A memory budget as `--memory` takes it: a positive number with an optional unit K, M or G
/// (binary: 2G = 2 GiB). Throws InputError otherwise.
std::uint64_t parse_memory(const std::string& text);

/// The options of `facet pointfold` as given (the Python API's keyword arguments): absolute
/// values < 0 are unset, and then the relative ones apply.
struct PointfoldSettings {
  double height = -1, height_rel = 0.2;        ///< apex height; relative to the mean edge length
  double tolerance = -1, tolerance_rel = 0.02; ///< height tolerance; relative to the height
  bool collision_prevention = true;            ///< CP (Section 7.5), else base-orthogonal clipping
  double centricity = -1, centricity_rel = -1; ///< CC radius; relative to the mean edge length
  std::string center = "incenter";             ///< CC centre: "incenter" or "barycenter"
  std::vector<double> isf;                     ///< ISF draw angles {min, max} in degrees; empty: off
  std::string memory = "2G";
  int max_level = 15, prism_level = 7, phase_one_level = 5;
  std::uint64_t search_budget = 2000;
  double split_margin = 0;
  int dissolve_max = 3;
};

/// The RationalizeOptions of `settings` on `mesh` (relative values resolved). Throws InputError
/// for a bad ISF range, centre or memory budget.
RationalizeOptions rationalize_options(const PointfoldSettings& settings, const PolyMesh& mesh);

/// Throws TopologyError unless `mesh` is a triangle mesh, InputError for degenerate faces;
/// messages start with `source` (the file name, or the Python function).
void require_pointfold_input(const PolyMesh& mesh, const std::string& source);

struct PointfoldRun {
  RationalizeOptions options;          ///< as run: face_heights set from the ISF height field
  std::optional<HeightField> isf_field;
  RationalizeResult result;
  std::string elements_csv, dies_csv;  ///< the tables as written (17 significant digits)
  PointfoldVerification verification;  ///< re-derived from the two tables and the mesh alone
  FabricationReport fabrication;       ///< custom elements fail unless allow_custom
};

/// Runs the rationalization of `mesh` (a valid input, see require_pointfold_input) and checks
/// its result independently. `options.validity` carries absolute height and tolerance.
PointfoldRun run_pointfold(const PolyMesh& mesh, const RationalizeOptions& options, bool allow_custom,
                           Progress& progress = Progress::none());

/// The report: "input" {"statistics"}, "options", "isf_height_field" (with ISF),
/// "verification", "fabrication", "custom_elements", "result" (counts, gain, work counters,
/// "search_rounds"), "timings" (seconds).
json report_json(const PolyMesh& mesh, const PointfoldRun& run);

/// "pointfold: <the fabrication summary>" (plus the hint to --allow-custom where custom
/// elements fail): the message of the SolverError of a run that is not buildable.
std::string failure_message(const PointfoldRun& run);

}  // namespace facet::pointfold
