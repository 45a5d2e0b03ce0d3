#include "wbc/controller/truncated_inverse.h"

namespace wbc {

int TruncatedInverse::Compute(const Matrix& lambda_inv, double threshold) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  L_.setZero(m, m);
  L_pinv_.setZero(m, m);
  rank_ = 0;
  if (m == 0 || !lambda_inv.allFinite()) return 0;
  eig_.compute(lambda_inv);
  if (eig_.info() != Eigen::Success) return 0;
  const auto& sigma = eig_.eigenvalues();  // ascending
  const auto& U = eig_.eigenvectors();
  const double sigma_max = sigma(m - 1);
  if (!(sigma_max > 0.0)) return 0;
  // Eigenvalues ascend, so the kept ones are the last r: U_r = the last r columns of U.
  Eigen::Index first = m;
  while (first > 0 && sigma(first - 1) > threshold * sigma_max) --first;
  rank_ = static_cast<int>(m - first);
  const auto U_r = U.rightCols(rank_);
  Matrix scaled(m, rank_);
  scaled.noalias() = U_r * sigma.tail(rank_).cwiseInverse().asDiagonal();
  L_.noalias() = scaled * U_r.transpose();
  scaled.noalias() = U_r * sigma.tail(rank_).asDiagonal();
  L_pinv_.noalias() = scaled * U_r.transpose();
  return rank_;
}

}  // namespace wbc
