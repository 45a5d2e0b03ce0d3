#pragma once
// The eigen-truncated inverse of eq. (20). For a task-space inverse inertia
// Lambda_inv = J inv(M) J' = U Sigma U' (symmetric positive semi-definite, m x m), keep the r
// eigenvalues above `threshold * sigma_max` and form
//   L         = U_r inv(Sigma_r) U_r'   the task-space inertia of the feasible directions (20)
//   L_pinv    = U_r Sigma_r U_r'         its pseudo-inverse (used for inv(L) in eq. 15)
//   P         = U_r U_r' = L_pinv L      the projector onto the kept directions
//   K         = U_r Sigma_r^-1/2         a root of L (L = K K', m x r): for Lambda_inv = Y Y',
//                                        the columns of Y' K are orthonormal, a basis of the
//                                        directions the task keeps (ProjectedTaskMaps uses it)
// When the robot lacks the DOF for a task (J rank-deficient), the infeasible directions drop out
// instead of producing huge task forces.

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "wbc/controller/fixed_size.h"

namespace wbc {

class TruncatedInverse {
 public:
  using Matrix = BoundedMatrix<kMaxTaskDim, kMaxTaskDim>;

  TruncatedInverse() = default;

  /// \param lambda_inv symmetric PSD matrix (m x m), m <= kMaxTaskDim
  /// \param threshold  relative eigenvalue threshold in (0, 1)
  /// \param scale      what the threshold is relative to: eigenvalues <= threshold * scale are
  ///                   dropped. Algorithm 1 passes the trace of the task's unprojected
  ///                   J G J', so that a task left with no freedom by the tasks above it gets
  ///                   rank 0 rather than the round-off directions of its projection. A scale
  ///                   <= 0 means the largest eigenvalue of lambda_inv itself.
  /// \return the rank r kept (0 if nothing is above the threshold or the input is not finite)
  int Compute(const Matrix& lambda_inv, double threshold, double scale = 0.0) noexcept;

  /// Only the projector P = U_r U_r' onto the kept directions and the root K (L and L_pinv are
  /// not formed): L_pinv L = P, so a task whose map is all that is needed can use P instead of
  /// the two. Same rank rule as Compute, through LowRankProjector.
  int ComputeProjector(const Matrix& lambda_inv, double threshold, double scale = 0.0) noexcept;

  /// The unit-consistent rule (docs/controller.md, "Eq. (20)'s truncation"): the projected
  /// inverse inertia `lambda_inv` = J|pre G J|pre' is measured against the task's own unprojected
  /// one `lambda0_inv` = J G J' = V S V'. In the task's inertia-whitened coordinates
  /// (W = V S^-1/2, for the eigenvalues of S above kOwnRankTolerance of its largest: the task's
  /// own singular directions are dropped) C = W' lambda_inv W has eigenvalues rho in [0, 1]: the
  /// fraction of the task's inertia-weighted freedom that the higher tasks leave in each
  /// direction, dimensionless and the same whatever units the task's rows have. Directions with
  /// rho <= threshold are truncated; with C = U rho U' and U_r the kept columns,
  ///   L = W U_r rho_r^-1 U_r' W',  L_pinv = W^+' U_r rho_r U_r' W^+,  P = L_pinv L
  /// (W^+ = S^1/2 V'), which is eq. (20) applied to the whitened task and mapped back; with
  /// nothing truncated L = inv(lambda_inv) exactly.
  int ComputeRelative(const Matrix& lambda_inv, const Matrix& lambda0_inv,
                      double threshold) noexcept;
  /// The same rule, only P and the root K = W U_r rho_r^-1/2 (L and L_pinv are not formed).
  int ComputeProjectorRelative(const Matrix& lambda_inv, const Matrix& lambda0_inv,
                               double threshold) noexcept;
  /// Below this fraction of the largest eigenvalue of J G J', a direction is a singularity of the
  /// task itself (round-off of an exactly singular Jacobian is about 1e-16).
  static constexpr double kOwnRankTolerance = 1e-10;

  const Matrix& L() const { return L_; }
  const Matrix& projector() const { return P_; }
  const Matrix& L_pinv() const { return L_pinv_; }
  /// K (m x rank) with L = K K', from the last ComputeProjector or ComputeProjectorRelative.
  const Matrix& root() const { return K_; }
  int rank() const { return rank_; }

 private:
  /// The eigen-decomposition of A into eig_ and eq. (20)'s rank: the eigenvalues above
  /// threshold x scale (scale <= 0: x the largest) are kept; false if nothing is kept.
  bool EigenRank(const Matrix& A, double threshold, double scale) noexcept;
  /// The eigen-decomposition and the rank; false if nothing is kept.
  bool Decompose(const Matrix& lambda_inv, double threshold, double scale) noexcept;
  /// ComputeProjector's P and K, with the same rank rule, from a pivoted Cholesky factor F of
  /// lambda_inv (lambda_inv = F F' to rounding, F m x r, r its numerical rank) and the r x r
  /// Gram matrix C = F' F, whose eigenvalues are those of F F'. When C minus the floor is
  /// positive definite nothing is truncated, and K = F inv(C), P = K F' need one more Cholesky
  /// factor; otherwise C's eigen-decomposition V D V' gives U_r = F V_r D_r^-1/2. Either way no
  /// m x m eigen-decomposition: a task whose projection leaves it few directions costs m^2 r.
  /// False if nothing is kept.
  bool LowRankProjector(const Matrix& lambda_inv, double threshold, double scale) noexcept;
  /// The whitening and the eigen-decomposition of C; false if nothing is kept.
  bool DecomposeRelative(const Matrix& lambda_inv, const Matrix& lambda0_inv,
                         double threshold) noexcept;

  Eigen::SelfAdjointEigenSolver<Matrix> eig_;
  Eigen::SelfAdjointEigenSolver<Matrix> eig0_;
  Matrix W_;     // m x r0, V S^-1/2
  Matrix Winv_;  // m x r0, V S^1/2
  Matrix C_;     // r0 x r0 (LowRankProjector: F' F)
  Matrix WU_;    // m x r, W U_r (LowRankProjector: U_r D_r^1/2)
  Matrix F_;     // m x r, pivoted Cholesky factor (LowRankProjector)
  Eigen::LLT<Matrix> llt_;
  Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxTaskDim, 1> diag_;
  Matrix WinvU_;  // m x r, W^+' U_r
  Matrix L_;
  Matrix L_pinv_;
  Matrix P_;
  Matrix K_;
  int rank_ = 0;
};

}  // namespace wbc
