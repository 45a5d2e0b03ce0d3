#pragma once
// Composite Rigid Body Algorithm (Featherstone, RBDA 2008, ch. 6.2, Table 6.2) for the
// floating-base tree, with the quadruped inertia Mquad of Belhadj et al., eq. (4) as a
// by-product, and the Cholesky factor of M for forward dynamics.

#include <Eigen/Core>

#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

/// M(q) (nv x nv, ws->M) and Mquad(q) (ws->M_quad) at the placements already in the workspace
/// (ForwardKinematics must have been called for q). Only the branch-induced non-zero pattern is
/// visited: for body i, the entries M(i, j) for j on i's path to the root (RBDA sec. 6.2).
/// Mquad = sum_{i in quadruped} J_i' I_i J_i: equal to M in the quadruped rows and columns but
/// with the quadruped-only composite inertia for the bodies whose subtree leaves the set (the
/// base block U Mquad U' is the quadruped's composite inertia), zero in the arm's rows/columns.
/// \return ws->M
const Eigen::MatrixXd& CrbaAtPlacements(const Model& model, Workspace* ws) noexcept;

/// UpdateParentPlacements(q) followed by CrbaAtPlacements (ws->X_WB is not updated).
/// \param q configuration (dim model.nq)
const Eigen::MatrixXd& Crba(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            Workspace* ws) noexcept;

/// Cholesky factorisation of ws->M into ws->M_llt (M must be current). Returns false if M is
/// not positive definite.
bool FactorizeMassMatrix(Workspace* ws) noexcept;

}  // namespace wbc
