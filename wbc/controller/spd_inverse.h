#pragma once
// inv(M) of a symmetric positive definite M from its Cholesky factor M = L L' (L lower): the
// controller's explicit inverse mass matrix (docs/controller.md, "The tick", step 2). Every
// product of the tick that needs inv(M) applied to more than nv vectors (contact rows, task rows
// and the actuated columns together) is cheaper through the explicit inverse.
//
// X = L^-1 by forward substitution, column by column as axpys, then inv(M) = X' X, its lower
// triangle as dot products of X's column tails (X is lower triangular), mirrored: n^3 / 3
// multiply-adds. Eigen's LLT::solveInPlace on the identity does n^3 (two triangular solves on n
// right-hand sides: it does not know the right-hand side is triangular, nor the result
// symmetric), about twice the instructions at n = 28 (docs/benchmarks.md, "The controller
// tick").

#include <Eigen/Core>

#include "wbc/controller/fixed_size.h"

namespace wbc {

/// \param L   the Cholesky factor (only its lower triangle is read), n x n, n <= kMaxDof
/// \param X   workspace (receives L^-1)
/// \param inv receives inv(L L'), symmetric
/// No allocation, no exception.
void InverseFromCholesky(const Eigen::Ref<const Eigen::MatrixXd>& L,
                         BoundedMatrix<kMaxDof, kMaxDof>* X,
                         BoundedMatrix<kMaxDof, kMaxDof>* inv) noexcept;

}  // namespace wbc
