#include "wbc/controller/projected_task_maps.h"

#include "wbc/errors.h"

namespace wbc {

ProjectedTaskMaps::ProjectedTaskMaps(int nv) : nv_(nv) { WBC_DEMAND(nv > 6 && nv <= kMaxDof); }

bool ProjectedTaskMaps::Compute(const ContactElimination& contacts, const StackProducts& stack,
                                const MatrixSN& J, const VectorS& Jd_qd, const int* task_rows,
                                int num_tasks, bool relative, double threshold) noexcept {
  const int n = nv_;
  const int T = static_cast<int>(J.rows());
  if (num_tasks < 1 || num_tasks > kMaxTasks || task_rows[0] != 0 || task_rows[num_tasks] != T) {
    return false;
  }
  // The exact maps of the constrained dynamics, xdd = J (Aq' tau + Bq) + Jd qd (eq. 11), with
  // Aq' = Phi S' (ContactElimination): a task's J Aq' is the actuated columns of its J Phi,
  // formed below for the tasks that keep a direction.
  stack.Left(J, contacts.Bq(), &B_exact_);
  B_exact_ += Jd_qd;
  // The directions Phi leaves: nv minus the independent contact rows (ContactElimination
  // accepts only contacts with Jc inv(M) Jc' positive definite).
  const int free_dim = n - contacts.contact_rows();
  J_Phi_.resize(T, n);
  G_.resize(T, T);
  A_T_.setZero(T, n - 6);
  B_.setZero(T);
  if (compute_L_Jpre_) L_Jpre_.setZero(T, n);
  C_.setZero(T, n);
  R_.resize(n, n);
  int kept = 0;  // directions kept by the tasks above
  for (int i = 0; i < num_tasks; ++i) {
    const int row = task_rows[i];
    const int m = task_rows[i + 1] - row;
    if (m <= 0 || m > kMaxTaskDim) return false;
    ranks_[static_cast<std::size_t>(i)] = 0;
    if (kept >= free_dim) continue;  // no freedom left: rank 0, a zero map
    // The task's block row of G = J Phi J' up to its diagonal (G is symmetric): only the tasks
    // that reach this point need theirs.
    const auto& Phi = contacts.Phi();
    if (stack.selection(i)) {
      for (int r = row; r < row + m; ++r) J_Phi_.row(r) = Phi.row(stack.columns()[r]);
    } else {
      J_Phi_.middleRows(row, m).noalias() = J.middleRows(row, m) * Phi;
    }
    for (int j = 0; j <= i; ++j) {
      const int col = task_rows[j];
      const int mj = task_rows[j + 1] - col;
      if (stack.selection(j)) {
        for (int c = col; c < col + mj; ++c) {
          G_.block(row, c, m, 1) = J_Phi_.block(row, stack.columns()[c], m, 1);
        }
      } else {
        G_.block(row, col, m, mj).noalias() =
            J_Phi_.middleRows(row, m) * J.middleRows(col, mj).transpose();
      }
    }
    const auto G_ii = G_.block(row, row, m, m);
    // Y_i Q = G_i< C: the task's rows against the kept directions (m x kept).
    BoundedMatrix<kMaxTaskDim, kMaxDof> YQ(m, kept);
    YQ.noalias() = G_.block(row, 0, m, row) * C_.topLeftCorner(row, kept);
    TruncatedInverse::Matrix lambda_inv = G_ii;
    lambda_inv.noalias() -= YQ * YQ.transpose();
    // Eq. (20) gives a non-finite task rank 0; here that is a dynamics error, as in the recursion.
    if (!lambda_inv.allFinite()) return false;
    const int r = relative ? truncated_.ComputeProjectorRelative(lambda_inv, G_ii, threshold)
                           : truncated_.ComputeProjector(lambda_inv, threshold, G_ii.trace());
    ranks_[static_cast<std::size_t>(i)] = r;
    if (r == 0) continue;
    if (kept + r > n) return false;  // more directions than the joint space: not finite input
    const auto& P = truncated_.projector();
    A_T_.middleRows(row, m).noalias() = P * J_Phi_.block(row, 6, m, n - 6);
    B_.segment(row, m).noalias() = P * B_exact_.segment(row, m);
    const bool last = i + 1 == num_tasks;
    if (last && !compute_L_Jpre_) break;
    const auto& K = truncated_.root();  // m x r, L = K K'
    if (compute_L_Jpre_) {
      // J_i|pre = J_i - (Y_i Q) R, R the stacked K_j' J_j|pre of the tasks above; then
      // L_i|pre J_i|pre = K (K' J_i|pre).
      BoundedMatrix<kMaxTaskDim, kMaxDof> J_pre = J.middleRows(row, m);
      J_pre.noalias() -= YQ * R_.topRows(kept);
      R_.middleRows(kept, r).noalias() = K.transpose() * J_pre;
      L_Jpre_.middleRows(row, m).noalias() = K * R_.middleRows(kept, r);
    }
    if (last) break;
    // The new directions Y_i|pre' K, as coefficients on the rows above and on the task's own.
    BoundedMatrix<kMaxDof, kMaxTaskDim> YQ_K(kept, r);
    YQ_K.noalias() = YQ.transpose() * K;
    C_.block(0, kept, row, r).noalias() = -C_.topLeftCorner(row, kept) * YQ_K;
    C_.block(row, kept, m, r) = K;
    kept += r;
  }
  return A_T_.allFinite() && B_.allFinite();
}

}  // namespace wbc
