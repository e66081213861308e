#pragma once
// Private to facet_zome: what the construction of ZomeSystem (system.cpp) and its planes and
// panels (panels.cpp) share.
#include <chrono>
#include <vector>

#include "facet/zome/system.h"

namespace facet::zome {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The panel set P (Section 10.2), built once on first use (panels.cpp).
struct ZomeSystem::Panels {
  std::vector<PanelType> types;
  std::vector<PanelShape> shapes;
  int triangles = 0, quads = 0;
  std::vector<std::vector<PanelLoop>> by_vector;  // Panels(v), v = Zome vector id
  Counts counts;  // the panel part
  double seconds = 0;
};

/// The planes spanned by two slots (Section 8.1), ordered by type 1-6 then by slot list, and
/// `plane_of` (slot pair -> plane index, -1 for parallel slots).
void build_planes(const std::vector<Slot>& slots, const std::vector<SymmetryElement>& symmetry,
                  std::vector<ZomePlane>& planes, std::vector<int>& plane_of);

}  // namespace facet::zome
