#include "wbc/controller/truncated_inverse.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "wbc/controller/triangular_columns.h"

namespace wbc {

bool TruncatedInverse::Decompose(const Matrix& lambda_inv, double threshold,
                                 double scale) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  rank_ = 0;
  if (m == 0 || !lambda_inv.allFinite()) return false;
  return EigenRank(lambda_inv, threshold, scale);
}

bool TruncatedInverse::EigenRank(const Matrix& A, double threshold, double scale) noexcept {
  rank_ = 0;
  eig_.compute(A);
  if (eig_.info() != Eigen::Success) return false;
  const auto& sigma = eig_.eigenvalues();  // ascending
  const Eigen::Index m = A.rows();
  const double sigma_max = sigma(m - 1);
  if (!(sigma_max > 0.0)) return false;
  const double floor = threshold * (scale > 0.0 ? scale : sigma_max);
  // Eigenvalues ascend, so the kept ones are the last r: U_r = the last r columns of U.
  Eigen::Index first = m;
  while (first > 0 && sigma(first - 1) > floor) --first;
  rank_ = static_cast<int>(m - first);
  return rank_ > 0;
}

int TruncatedInverse::Compute(const Matrix& lambda_inv, double threshold, double scale) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  L_.setZero(m, m);
  L_pinv_.setZero(m, m);
  if (!Decompose(lambda_inv, threshold, scale)) return 0;
  const auto& sigma = eig_.eigenvalues();
  const auto U_r = eig_.eigenvectors().rightCols(rank_);
  Matrix scaled(m, rank_);
  scaled.noalias() = U_r * sigma.tail(rank_).cwiseInverse().asDiagonal();
  L_.noalias() = scaled * U_r.transpose();
  scaled.noalias() = U_r * sigma.tail(rank_).asDiagonal();
  L_pinv_.noalias() = scaled * U_r.transpose();
  return rank_;
}

bool TruncatedInverse::LowRankProjector(const Matrix& lambda_inv, double threshold,
                                        double scale) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  rank_ = 0;
  if (m == 0 || !lambda_inv.allFinite()) return false;
  // Pivoted Cholesky, lambda_inv = F F' + E, the largest remaining diagonal first, stopped once
  // it is below m eps of the matrix's size: E (positive semi-definite, trace <= m tol) is then
  // within lambda_inv's own rounding (its entries are m-term sums), and every eigenvalue eq. (20)
  // keeps is far above it (the thresholds accepted are >= 1e-12, docs/configuration.md).
  const double size = std::max(scale, lambda_inv.diagonal().maxCoeff());
  const double tol = static_cast<double>(m) * std::numeric_limits<double>::epsilon() * size;
  diag_ = lambda_inv.diagonal();
  F_.setZero(m, m);
  std::array<bool, kMaxTaskDim> pivoted{};
  Eigen::Index r = 0;
  for (; r < m; ++r) {
    Eigen::Index p = -1;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (!pivoted[static_cast<std::size_t>(i)] && (p < 0 || diag_(i) > diag_(p))) p = i;
    }
    if (!(diag_(p) > tol)) break;
    pivoted[static_cast<std::size_t>(p)] = true;
    const double root = std::sqrt(diag_(p));
    auto f = F_.col(r);
    f = lambda_inv.col(p);
    f.noalias() -= F_.leftCols(r) * F_.row(p).head(r).transpose();
    f /= root;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (pivoted[static_cast<std::size_t>(i)] && i != p) f(i) = 0.0;  // exactly factored rows
    }
    f(p) = root;
    diag_ -= f.cwiseAbs2();
  }
  if (r == 0) return false;
  const auto F = F_.leftCols(r);
  C_.noalias() = F.transpose().lazyProduct(F);
  // The floor of eq. (20); with scale <= 0 it is threshold x C's largest eigenvalue, which
  // trace(C) bounds from above: C - threshold trace(C) I positive definite keeps everything too.
  const double floor_bound = threshold * (scale > 0.0 ? scale : C_.trace());
  Matrix shifted = C_;
  shifted.diagonal().array() -= floor_bound;
  llt_.compute(shifted);
  if (llt_.info() == Eigen::Success) {
    rank_ = static_cast<int>(r);
    llt_.compute(C_);
    if (llt_.info() != Eigen::Success) return false;
    // U_r = F R^-T (C = R R') is an orthonormal basis of the range, and with lambda_inv = F F'
    // its inverse there is U_r R^-1 R^-T U_r': K = U_r R^-1 = F inv(C), P = U_r U_r' = K F'.
    K_ = F;
    SolveRightLowerTransposed(llt_.matrixLLT(), &K_);
    SolveRightLower(llt_.matrixLLT(), &K_);
    P_.noalias() = K_.lazyProduct(F.transpose());
    return true;
  }
  // Something below the floor: C = V D V' and U_r = F V_r D_r^-1/2.
  if (!EigenRank(C_, threshold, scale)) return false;
  const auto& sigma = eig_.eigenvalues();
  WU_.noalias() = F.lazyProduct(eig_.eigenvectors().rightCols(rank_));  // U_r D_r^1/2
  const auto kept = sigma.tail(rank_);
  K_.noalias() = WU_ * kept.cwiseInverse().asDiagonal();  // U_r D_r^-1/2
  P_.noalias() = K_ * WU_.transpose();                    // U_r U_r'
  return true;
}

int TruncatedInverse::ComputeProjector(const Matrix& lambda_inv, double threshold,
                                       double scale) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  P_.setZero(m, m);
  K_.resize(m, 0);
  if (!LowRankProjector(lambda_inv, threshold, scale)) {
    P_.setZero(m, m);
    K_.resize(m, 0);
    return 0;
  }
  return rank_;
}

bool TruncatedInverse::DecomposeRelative(const Matrix& lambda_inv, const Matrix& lambda0_inv,
                                         double threshold) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  rank_ = 0;
  if (m == 0 || lambda0_inv.rows() != m || !lambda_inv.allFinite() || !lambda0_inv.allFinite()) {
    return false;
  }
  eig0_.compute(lambda0_inv);
  if (eig0_.info() != Eigen::Success) return false;
  const auto& s = eig0_.eigenvalues();  // ascending
  if (!(s(m - 1) > 0.0)) return false;
  Eigen::Index first = m;
  while (first > 0 && s(first - 1) > kOwnRankTolerance * s(m - 1)) --first;
  const Eigen::Index r0 = m - first;
  const auto V = eig0_.eigenvectors().rightCols(r0);
  W_.noalias() = V * s.tail(r0).cwiseSqrt().cwiseInverse().asDiagonal();
  Winv_.noalias() = V * s.tail(r0).cwiseSqrt().asDiagonal();
  Matrix lw(m, r0);
  lw.noalias() = lambda_inv * W_;
  C_.noalias() = W_.transpose() * lw;
  eig_.compute(C_);
  if (eig_.info() != Eigen::Success) return false;
  const auto& rho = eig_.eigenvalues();  // ascending, in [0, 1] up to round-off
  Eigen::Index kept = r0;
  while (kept > 0 && rho(kept - 1) > threshold) --kept;
  rank_ = static_cast<int>(r0 - kept);
  if (rank_ == 0) return false;
  const auto U_r = eig_.eigenvectors().rightCols(rank_);
  WU_.noalias() = W_ * U_r;
  WinvU_.noalias() = Winv_ * U_r;
  return true;
}

int TruncatedInverse::ComputeRelative(const Matrix& lambda_inv, const Matrix& lambda0_inv,
                                      double threshold) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  L_.setZero(m, m);
  L_pinv_.setZero(m, m);
  if (!DecomposeRelative(lambda_inv, lambda0_inv, threshold)) return 0;
  const auto rho = eig_.eigenvalues().tail(rank_);
  Matrix scaled(m, rank_);
  scaled.noalias() = WU_ * rho.cwiseInverse().asDiagonal();
  L_.noalias() = scaled * WU_.transpose();
  scaled.noalias() = WinvU_ * rho.asDiagonal();
  L_pinv_.noalias() = scaled * WinvU_.transpose();
  return rank_;
}

int TruncatedInverse::ComputeProjectorRelative(const Matrix& lambda_inv, const Matrix& lambda0_inv,
                                               double threshold) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  P_.setZero(m, m);
  K_.resize(m, 0);
  if (!DecomposeRelative(lambda_inv, lambda0_inv, threshold)) return 0;
  P_.noalias() = WinvU_ * WU_.transpose();
  K_.noalias() = WU_ * eig_.eigenvalues().tail(rank_).cwiseSqrt().cwiseInverse().asDiagonal();
  return rank_;
}

}  // namespace wbc
