#pragma once
// The eigen-truncated inverse of eq. (20). For a task-space inverse inertia
// Lambda_inv = J inv(M) J' = U Sigma U' (symmetric positive semi-definite, m x m), keep the r
// eigenvalues above `threshold * sigma_max` and form
//   L         = U_r inv(Sigma_r) U_r'   the task-space inertia of the feasible directions (20)
//   L_pinv    = U_r Sigma_r U_r'         its pseudo-inverse (used for inv(L) in eq. 15)
// When the robot lacks the DOF for a task (J rank-deficient), the infeasible directions drop out
// instead of producing huge task forces.

#include <Eigen/Eigenvalues>

#include "wbc/controller/fixed_size.h"

namespace wbc {

class TruncatedInverse {
 public:
  using Matrix = BoundedMatrix<kMaxTaskDim, kMaxTaskDim>;

  TruncatedInverse() = default;

  /// \param lambda_inv symmetric PSD matrix (m x m), m <= kMaxTaskDim
  /// \param threshold  relative eigenvalue threshold in (0, 1)
  /// \return the rank r kept (0 if lambda_inv is zero or not finite)
  int Compute(const Matrix& lambda_inv, double threshold) noexcept;

  const Matrix& L() const { return L_; }
  const Matrix& L_pinv() const { return L_pinv_; }
  int rank() const { return rank_; }

 private:
  Eigen::SelfAdjointEigenSolver<Matrix> eig_;
  Matrix L_;
  Matrix L_pinv_;
  int rank_ = 0;
};

}  // namespace wbc
