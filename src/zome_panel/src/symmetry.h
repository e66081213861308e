#pragma once
// Symmetry mode (Section 10.3): node orientation aligned with Sigma, growth on one side,
// exact mirroring.
#include <functional>

#include "facet/core/surface.h"
#include "grow_internal.h"

namespace facet::zome_panel {

/// A point of S close to `near` that lies on Sigma (alternating projections onto Sigma and
/// S; the returned point is exactly on Sigma in floating point).
Vec3 symmetry_start(const PolyMesh& surface, const SurfaceProjector& proj, const PanelOptions& o,
                    const Vec3& near);

struct SymmetricGrowth {
  GrowOutcome outcome;
  zome::ZomeModel model;  ///< both halves
};
/// `frame`'s translation must be on Sigma; its rotation is replaced by the aligned one.
SymmetricGrowth grow_symmetric(const PolyMesh& surface, const SurfaceProjector& proj,
                               const GrowingField& field, zome::Similarity frame,
                               const PanelOptions& o, Progress& progress,
                               const std::function<bool()>& stop);

/// Exact mirror image of every node of `half` in the Zome plane through the origin with normal
/// `plane_normal`, computed strut by strut from a node on the plane through the vector table
/// `mirror_vector` (-1 for vectors without a Zome mirror image). Throws SolverError if no node
/// is on the plane, the model is not connected or the images disagree.
std::vector<zome::ZVec> mirror_nodes(const zome::ZomeModel& half, const std::vector<int>& mirror_vector,
                                     const zome::GVec& plane_normal);

/// Zome vector id of the mirror image of each Zome vector in the plane with this normal, or -1.
std::vector<int> mirror_vector_table(const zome::GVec& plane_normal);

}  // namespace facet::zome_panel
