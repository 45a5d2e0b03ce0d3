#include "wbc/dynamics/mass_matrix_ltl.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace wbc {
namespace {

// A(dst, a) -= c A(src, a) for a on j's path to the root, j included: the one row operation of
// the factor and of its inverse. The base's six (a chain, ancestors of every coordinate) go as a
// short row segment, the joints by the tree.
template <typename MatrixT>
void SubtractOnPath(const std::vector<int>& parent, int j, int dst, int src, double c,
                    MatrixT& A) noexcept {
  if (j >= kBaseNv) {
    for (int a = j; a >= kBaseNv; a = parent[static_cast<std::size_t>(a)])
      A(dst, a) -= c * A(src, a);
    A.row(dst).template head<kBaseNv>() -= c * A.row(src).template head<kBaseNv>();
  } else {
    A.row(dst).head(j + 1) -= c * A.row(src).head(j + 1);  // the base chain: 0 .. j
  }
}

}  // namespace

bool FactorizeMassMatrixLtl(Workspace* ws) noexcept {
  Eigen::MatrixXd& H = ws->M_ltl;
  H = ws->M;
  const auto& lambda = ws->v_parent;
  auto up = [&lambda](int i) { return lambda[static_cast<std::size_t>(i)]; };
  // RBDA Table 6.3 on the lower triangle, from the last coordinate up: row k ends as L(k, .),
  // non-zero at k's ancestors.
  for (int k = ws->nv - 1; k >= 0; --k) {
    if (!(H(k, k) > 0.0)) return false;  // also false for NaN
    const double d = std::sqrt(H(k, k));
    H(k, k) = d;
    const int base_cols = std::min(k, kBaseNv);  // k's base ancestors: 0 .. base_cols - 1
    for (int i = up(k); i >= kBaseNv; i = up(i)) H(k, i) /= d;
    H.row(k).head(base_cols) /= d;
    for (int i = up(k); i >= 0; i = up(i)) SubtractOnPath(lambda, i, i, k, H(k, i), H);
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
  auto& X = L_inv;
  X.setZero();
  for (int i = 0; i < n; ++i) {
    for (int j = up(i); j >= 0; j = up(j)) SubtractOnPath(lambda, j, i, j, L(i, j), X);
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
