#pragma once
// The files of a space frame (Chapter 5) and their verification from the files as written:
// primal.obj, dual.obj, struts.obj (both layers' nodes and the struts as OBJ lines), nodes.csv,
// struts.csv (the cutting list) and strut_classes.csv (count per length class).
#include <filesystem>
#include <string>
#include <vector>

#include "facet/core/metrics.h"
#include "facet/spaceframe/fabrication.h"
#include "facet/spaceframe/spaceframe.h"

namespace facet::spaceframe {

struct SpaceFrameFiles {
  std::filesystem::path primal, dual, struts_obj, nodes_csv, struts_csv, classes_csv;
  explicit SpaceFrameFiles(const std::filesystem::path& dir);
  std::vector<std::filesystem::path> all() const;
};

/// Writes every file atomically (IoError on failure). `result` must be a successful
/// build_space_frame() of `primal` with `mode`; `cuts` its cutting_list().
void write_space_frame(const SpaceFrameFiles& files, const PolyMesh& primal,
                       const SpaceFrameResult& result, BoundaryMode mode, const CuttingList& cuts);

/// What the files say, recomputed from them alone.
struct FileVerification {
  Summary dual_face_planarity;
  std::vector<InequalityMinimum> inequalities;  ///< evaluate_inequalities() of the files
  FabricationReport fabrication;                 ///< verify_space_frame() of the files
  std::string problem;  ///< first failed check in words (planarity, inequality, fabrication); "" if none
};
/// Reads primal.obj, dual.obj and struts.csv back; throws SolverError if their element counts
/// do not match dual_layout(primal, mode). Fabrication conditions listed in `allowed` are marked allowed.
FileVerification verify_space_frame_files(const SpaceFrameFiles& files, BoundaryMode mode,
                                          double constraint_tolerance, const FabricationLimits& limits,
                                          const std::vector<std::string>& allowed);

}  // namespace facet::spaceframe
