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
  if (!Decompose(lambda_inv, threshold, scale)) return 0;
  const auto U_r = eig_.eigenvectors().rightCols(rank_);
  P_.noalias() = U_r * U_r.transpose();
  return rank_;
}

}  // namespace wbc
