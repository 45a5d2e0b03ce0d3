#pragma once
// The branch-induced sparse factorization of the joint-space inertia, M = L' L (Featherstone,
// RBDA 2008, sec. 6.5, Table 6.3 "LTL"), and inv(M) from it (docs/dynamics.md, "The sparse
// factorization of M").
//
// Velocity coordinates form a tree: a joint's coordinate has its parent body's coordinate as
// parent, the base's six form a chain (0 <- 1 <- ... <- 5), and a parent always has the lower
// index. M(i, j) is zero unless one of i, j is an ancestor of the other, and factoring from the
// last coordinate up keeps that pattern: L(i, j) != 0 only for j an ancestor of i (or i itself),
// no fill-in. L^-1 has the same pattern, and inv(M) = L^-1 L^-T sums over common ancestors only.
// For TowrISIR (28 coordinates, no chain deeper than 12) this is a few thousand multiply-adds
// against about 7 300 for a dense Cholesky factor and its inverse.

#include <Eigen/Core>

#include "wbc/dynamics/workspace.h"

namespace wbc {

/// M = L' L into ws->M_ltl (L in its lower triangle; the strict upper triangle is left as M's).
/// ws->M must be current (CrbaAtPlacements). Returns false if M is not positive definite.
bool FactorizeMassMatrixLtl(Workspace* ws) noexcept;

/// inv(M) = L^-1 L^-T from ws->M_ltl (FactorizeMassMatrixLtl), into `inv` (nv x nv, symmetric).
/// `L_inv` is scratch (nv x nv, its lower triangle becomes L^-1). Both must be sized nv x nv.
void MassMatrixInverseLtl(const Workspace& ws, Eigen::Ref<Eigen::MatrixXd> L_inv,
                          Eigen::Ref<Eigen::MatrixXd> inv) noexcept;

}  // namespace wbc
