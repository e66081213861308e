#pragma once
// A specialised Newton (SQP) path for the VTPI problems whose energy depends on the intersection
// points only: planarization (E_pos, E_vec, E_len, closeness; Chapter 4) and pure-position
// duals (E_pos, E_fair, E_vec, E_len; Section 3.4). There the plane normals n_i and offsets h_i
// carry no energy, so they can be eliminated: "x_j lies on plane i for every incidence (i, j)"
// is the same as "the points of plane i are coplanar" (CoplanarityConstraints), which leaves a
// KKT system over 3 unknowns per point plus k - 3 multipliers per k-point plane, about a
// third of the size of the full system of Eq. 3.4/3.5 for quad meshes. After the solve each
// plane is fitted to its (coplanar) points, so the caller gets an iterate of the full problem.
//
// solve_newton() is a Newton/SQP method for any equality-constrained Problem with the exact
// Hessian of the Lagrangian: first a homotopy on the constraint residual (g(x) = s g(x_0), s
// from 1 to 0, one Newton step per s, steps in s adapted from the contraction of the
// simplified Newton correction), then line-search SQP on an l1 merit function with a
// second-order correction and Levenberg-Marquardt-like retries. Where the exact Hessian lacks
// the inertia of a minimizer, each constraint row's curvature is projected onto the PSD cone;
// if that is not enough, Ipopt's inertia correction (Wachter & Biegler 2006, Sec. 3.1); where
// the filter line search fails, a Gauss-Newton feasibility restoration. The KKT system is
// factorized by MUMPS (symmetric indefinite, threshold pivoting, the inertia from the count of
// negative pivots), the same library Ipopt uses, or, where the problem has per-point structure
// (every point's Hessian block diagonal, its at most 3 intersection rows touching no other
// point: duals of triangle meshes under E_pos), condensed: each point eliminated exactly, then
// the planes' system in the tangent spaces of their unit-normal rows by a sparse 3 x 3-block
// Cholesky (BlockCholesky3) that also tests the inertia (SolverMethod::Sqp,
// SolverOptions::condense_kkt; docs/vtpi.md).
#include <optional>
#include <string>
#include <vector>

#include "facet/vtpi/engine.h"

namespace facet::vtpi {

/// A VTPI problem with its planes eliminated.
struct PointsOnlyProblem {
  Problem problem;                               ///< Layout{points, 0, 0}, same point terms
  std::vector<std::vector<int>> plane_points;    ///< per plane of the full problem
};

/// The points-only form of `full`, or nullopt with the reason when it does not apply: the
/// constraints must be exactly C_int and C_norm, no extra variables, only point variables
/// fixed, and every term one of the point terms (PointLeastSquares, EdgeLengthTerm,
/// TangentPlaneTerm).
std::optional<PointsOnlyProblem> eliminate_planes(const Problem& full, std::string& why);

/// An iterate of `full` from the points of the reduced problem: every plane's normal is the
/// least-squares normal of its points (oriented like its start normal; planes with fewer than
/// three points keep the start normal, made orthogonal to their points' direction), its
/// offset h_i = n_i^T (c_i - v_i) with c_i the points' centroid and v_i the plane's anchor.
std::vector<double> restore_planes(const Problem& full, const PointsOnlyProblem& reduced,
                                   const std::vector<double>& points);

/// SQP (Newton on the KKT conditions) for problems with equality constraints only and
/// variables that are either free or fixed. Stops when max |g| <= constraint_tolerance and
/// the dual residual max |grad E + J^T lambda| <= tolerance * max(1, max |lambda|), or (Ipopt's
/// acceptable level) when max |g| <= constraint_tolerance and the dual residual <= 1e-6 *
/// max(1, max |lambda|) for 15 iterations in a row. SolverMethod::Sqp: returns at once, without
/// iterating, where the problem lacks the per-point structure (see above).
SolveResult solve_newton(const Problem& problem, const SolverOptions& options, Progress& progress);

}  // namespace facet::vtpi
