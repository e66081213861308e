#pragma once
// Making a disk-topology patch out of an input that is almost one (Section 10.5, "cut it
// open"), in this order: non-manifold vertices split into their fans (a boundary touching
// itself at a vertex); `--cut-plane` keeps the faces in front of a plane (a closed mesh or a
// head cut open at the back); `--component largest` keeps the connected component of largest
// area; `--fill-holes` closes every boundary loop but the longest by a fan (holes smaller than
// a panel, such as eye sockets, cannot be grown around); `--cut-seams` cuts a patch with several
// boundary loops open along the shortest edge paths between its loops.
#include <array>
#include <string>
#include <vector>

#include "facet/core/mesh.h"
#include "facet/core/report.h"

namespace facet::zome_panel {

struct PatchPreparation {
  bool has_cut_plane = false;
  std::array<double, 6> cut_plane{};  ///< point, normal: faces with centroid in front are kept
  bool largest_component = false;     ///< keep the component of largest area
  bool fill_holes = false;            ///< fan every boundary loop but the longest
  bool cut_seams = false;             ///< join the boundary loops by seams (shortest paths)
  bool any() const { return has_cut_plane || largest_component || fill_holes || cut_seams; }
};

struct PreparedPatch {
  PolyMesh mesh;
  int split_vertices = 0;     ///< non-manifold vertices split into their fans
  int components = 1;         ///< components after the split
  int cut_faces = 0;          ///< faces behind the cut plane
  int dropped_faces = 0;      ///< faces of the other components
  double kept_area_fraction = 1;
  int boundary_loops = 0;     ///< of the kept part, before filling and cutting
  int filled_holes = 0;
  int seams = 0;              ///< shortest paths cut open
  int seam_edges = 0;
  double seam_length = 0;     ///< input units
  json to_json() const;
};

/// The preparation from the CLI's options as given (shared with the Python API): `component`
/// "" or "largest", `cut_plane` empty or {x, y, z, nx, ny, nz}. Throws InputError with the
/// CLI's message otherwise.
PatchPreparation preparation_from(const std::string& component, const std::vector<double>& cut_plane,
                                  bool fill_holes, bool cut_seams);

/// Applies the preparation; the result still has to pass require_disk (a component of genus
/// > 0 does not become a disk by seams between its loops). Vertex positions are unchanged; seam
/// vertices appear twice (once per side).
PreparedPatch prepare_patch(const PolyMesh& mesh, const PatchPreparation& preparation);

}  // namespace facet::zome_panel
