#include "wbc/controller/truncated_inverse.h"

namespace wbc {

bool TruncatedInverse::Decompose(const Matrix& lambda_inv, double threshold,
                                 double scale) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  rank_ = 0;
  if (m == 0 || !lambda_inv.allFinite()) return false;
  eig_.compute(lambda_inv);
  if (eig_.info() != Eigen::Success) return false;
  const auto& sigma = eig_.eigenvalues();  // ascending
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

int TruncatedInverse::ComputeProjector(const Matrix& lambda_inv, double threshold,
                                       double scale) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  P_.setZero(m, m);
  K_.resize(m, 0);
  if (!Decompose(lambda_inv, threshold, scale)) return 0;
  const auto U_r = eig_.eigenvectors().rightCols(rank_);
  P_.noalias() = U_r * U_r.transpose();
  K_.noalias() = U_r * eig_.eigenvalues().tail(rank_).cwiseSqrt().cwiseInverse().asDiagonal();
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
