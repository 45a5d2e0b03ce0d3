#pragma once
// Right-hand triangular solves on whole columns, X <- X L^-T and X <- X L^-1 for a small lower
// triangular L (k x k) and a tall X (n x k): each step is an axpy on an n-long column. At the
// controller's sizes (k <= 12) this is several times fewer instructions than Eigen's blocked
// triangular solver, whose packing dominates below a few dozen columns.

#include <Eigen/Core>

namespace wbc {

/// X <- X L^-T (solves Y L' = X for Y, column by column from the first). L: lower triangle read.
template <typename LowerT, typename MatrixT>
void SolveRightLowerTransposed(const LowerT& L, MatrixT* X) noexcept {
  auto& x = *X;
  const Eigen::Index k = x.cols();
  for (Eigen::Index j = 0; j < k; ++j) {
    for (Eigen::Index l = 0; l < j; ++l) x.col(j) -= L(j, l) * x.col(l);
    x.col(j) /= L(j, j);
  }
}

/// X <- X L^-1 (solves Y L = X for Y, column by column from the last). L: lower triangle read.
template <typename LowerT, typename MatrixT>
void SolveRightLower(const LowerT& L, MatrixT* X) noexcept {
  auto& x = *X;
  const Eigen::Index k = x.cols();
  for (Eigen::Index j = k - 1; j >= 0; --j) {
    for (Eigen::Index l = j + 1; l < k; ++l) x.col(j) -= L(l, j) * x.col(l);
    x.col(j) /= L(j, j);
  }
}

}  // namespace wbc
