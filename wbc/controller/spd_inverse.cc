#include "wbc/controller/spd_inverse.h"

namespace wbc {

void InverseFromCholesky(const Eigen::Ref<const Eigen::MatrixXd>& L,
                         BoundedMatrix<kMaxDof, kMaxDof>* X_out,
                         BoundedMatrix<kMaxDof, kMaxDof>* inv_out) noexcept {
  auto& X = *X_out;
  auto& inv = *inv_out;
  const Eigen::Index n = L.rows();
  X.setZero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    // Column j of L^-1: solve L x = e_j; x is zero above j.
    X(j, j) = 1.0;
    for (Eigen::Index k = j; k < n; ++k) {
      const double xk = X(k, j) / L(k, k);
      X(k, j) = xk;
      const Eigen::Index tail = n - k - 1;
      if (tail > 0) X.col(j).segment(k + 1, tail).noalias() -= xk * L.col(k).segment(k + 1, tail);
    }
  }
  inv.resize(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) {
      // (X' X)(i, j) = sum over k >= i of X(k, i) X(k, j): X(k, i) = 0 for k < i.
      const double v = X.col(i).tail(n - i).dot(X.col(j).tail(n - i));
      inv(i, j) = v;
      inv(j, i) = v;
    }
  }
}

}  // namespace wbc
