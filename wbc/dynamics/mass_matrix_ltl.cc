#include "wbc/dynamics/mass_matrix_ltl.h"

#include <algorithm>
#include <cmath>

namespace wbc {

bool FactorizeMassMatrixLtl(Workspace* ws) noexcept {
  Eigen::MatrixXd& H = ws->M_ltl;
  H = ws->M;
  const auto& lambda = ws->v_parent;
  auto up = [&lambda](int i) { return lambda[static_cast<std::size_t>(i)]; };
  // RBDA Table 6.3 on the lower triangle, from the last coordinate up: row k ends as L(k, .),
  // non-zero at k's ancestors. The base's six (a chain, ancestors of every coordinate) go as
  // short row operations, the joints by the tree.
  for (int k = ws->nv - 1; k >= 0; --k) {
    if (!(H(k, k) > 0.0)) return false;  // also false for NaN
    const double d = std::sqrt(H(k, k));
    H(k, k) = d;
    const int base_cols = std::min(k, kBaseNv);  // k's base ancestors: 0 .. base_cols - 1
    for (int i = up(k); i >= kBaseNv; i = up(i)) H(k, i) /= d;
    H.row(k).head(base_cols) /= d;
    for (int i = up(k); i >= 0; i = up(i)) {
      const double hki = H(k, i);
      if (i >= kBaseNv) {
        for (int j = i; j >= kBaseNv; j = up(j)) H(i, j) -= hki * H(k, j);
        H.row(i).head<kBaseNv>() -= hki * H.row(k).head<kBaseNv>();
      } else {
        H.row(i).head(i + 1) -= hki * H.row(k).head(i + 1);  // the base chain: 0 .. i
      }
    }
  }
  return true;
}

void MassMatrixInverseLtl(const Workspace& ws, Eigen::Ref<Eigen::MatrixXd> L_inv,
                          Eigen::Ref<Eigen::MatrixXd> inv) noexcept {
  const Eigen::MatrixXd& L = ws.M_ltl;
  const auto& lambda = ws.v_parent;
  const int n = ws.nv;
  auto up = [&lambda](int i) { return lambda[static_cast<std::size_t>(i)]; };
  // X = L^-1 row by row, ancestors first: L X = I gives, for k an ancestor of i,
  //   X(i, k) = -(1 / L(i, i)) sum over j on the path from k up to i's parent of L(i, j) X(j, k).
  // Every coordinate descends from the base's six, whose chain makes X's first six columns dense
  // below the base block: those go as short row operations, the joints' columns by the tree.
  auto& X = L_inv;
  X.setZero();
  for (int i = 0; i < n; ++i) {
    for (int j = up(i); j >= 0; j = up(j)) {
      const double lij = L(i, j);
      if (j >= kBaseNv) {
        for (int k = j; k >= kBaseNv; k = up(k)) X(i, k) -= lij * X(j, k);
        X.row(i).head<kBaseNv>() -= lij * X.row(j).head<kBaseNv>();
      } else {
        X.row(i).head(j + 1) -= lij * X.row(j).head(j + 1);  // the base chain: 0 .. j
      }
    }
    const double d = 1.0 / L(i, i);
    X(i, i) = d;
    for (int k = up(i); k >= 0; k = up(k)) X(i, k) *= d;
  }
  // inv(M) = X X': the base columns as one symmetric rank-6 update; a joint's column of X is
  // non-zero on the joint's subtree only, so its outer product touches that block alone.
  inv.setZero();
  inv.selfadjointView<Eigen::Lower>().rankUpdate(X.leftCols<kBaseNv>());
  for (int k = kBaseNv; k < n; ++k) {
    const auto begin = static_cast<std::size_t>(ws.v_subtree_begin[static_cast<std::size_t>(k)]);
    const auto end = static_cast<std::size_t>(ws.v_subtree_begin[static_cast<std::size_t>(k) + 1]);
    for (std::size_t p = begin; p < end; ++p) {
      const int a = ws.v_subtree[p];
      const double xa = X(a, k);
      for (std::size_t q = begin; q <= p; ++q) {
        const int b = ws.v_subtree[q];
        inv(a, b) += xa * X(b, k);
      }
    }
  }
  inv.triangularView<Eigen::StrictlyUpper>() = inv.transpose();
}

}  // namespace wbc
