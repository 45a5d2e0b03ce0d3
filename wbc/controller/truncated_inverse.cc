#include "wbc/controller/truncated_inverse.h"

namespace wbc {

int TruncatedInverse::Compute(const Matrix& lambda_inv, double threshold) noexcept {
  const Eigen::Index m = lambda_inv.rows();
  L_.setZero(m, m);
  L_pinv_.setZero(m, m);
  P_.setZero(m, m);
  rank_ = 0;
  if (m == 0 || !lambda_inv.allFinite()) return 0;
  eig_.compute(lambda_inv);
  if (eig_.info() != Eigen::Success) return 0;
  const auto& sigma = eig_.eigenvalues();  // ascending
  const auto& U = eig_.eigenvectors();
  const double sigma_max = sigma(m - 1);
  if (!(sigma_max > 0.0)) return 0;
  for (Eigen::Index k = 0; k < m; ++k) {
    if (sigma(k) <= threshold * sigma_max) continue;
    // Rank-one updates u u' / sigma: m <= 26, so this costs less than forming U_r.
    const auto u = U.col(k);
    L_.noalias() += (1.0 / sigma(k)) * u * u.transpose();
    L_pinv_.noalias() += sigma(k) * u * u.transpose();
    P_.noalias() += u * u.transpose();
    ++rank_;
  }
  return rank_;
}

}  // namespace wbc
