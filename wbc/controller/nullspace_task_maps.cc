#include "wbc/controller/nullspace_task_maps.h"

#include "wbc/errors.h"

namespace wbc {

NullspaceTaskMaps::NullspaceTaskMaps(int nv) : nv_(nv), projected_(nv) {
  WBC_DEMAND(nv > 6 && nv <= kMaxDof);
}

bool NullspaceTaskMaps::Compute(const MatrixN& M_inv, const VectorN& h,
                                const ContactElimination& contacts, const MatrixSN& J,
                                const VectorS& Jd_qd, const int* task_rows, int num_tasks,
                                double threshold) noexcept {
  projected_active_ = metric_ == NullspaceMetric::kContactConsistent && !always_recursive_;
  if (!projected_active_) {
    return ComputeRecursive(M_inv, h, contacts, J, Jd_qd, task_rows, num_tasks, threshold);
  }
  if (num_tasks < 1 || num_tasks > kMaxTasks || !stack_.Analyze(J, task_rows, num_tasks)) {
    return false;
  }
  return projected_.Compute(contacts, stack_, J, Jd_qd, task_rows, num_tasks,
                            truncation_ == TruncationRule::kTaskInertia, threshold);
}

bool NullspaceTaskMaps::ComputeRecursive(const MatrixN& M_inv, const VectorN& h,
                                         const ContactElimination& contacts, const MatrixSN& J,
                                         const VectorS& Jd_qd, const int* task_rows, int num_tasks,
                                         double threshold) noexcept {
  projected_active_ = false;
  const int n = nv_;
  const int na = n - 6;
  if (num_tasks < 1 || num_tasks > kMaxTasks || task_rows[0] != 0 ||
      task_rows[num_tasks] != J.rows()) {
    return false;
  }
  const auto& force_A = contacts.GeneralizedForce_A();  // Jc' Ac' + S'
  const auto& force_B = contacts.GeneralizedForce_B();  // Jc' Bc
  // The metric of the projections and task inertias: inv(M) as printed, or the contact-consistent
  // Phi = Nc inv(M) (see the header). With Phi, Jbar' Jc' = 0: the contact terms of (16a, 16b)
  // vanish and the contacts' own acceleration -Jcbar Jcd qd enters eta instead.
  const bool consistent = metric_ == NullspaceMetric::kContactConsistent;
  const MatrixN& G = consistent ? contacts.Phi() : M_inv;
  A_T_.setZero(J.rows(), na);
  B_.setZero(J.rows());
  L_Jpre_.setZero(J.rows(), n);
  N_.setIdentity(n, n);
  As_T_.setZero(n, na);
  Bs_.setZero(n);
  for (int i = 0; i < num_tasks; ++i) {
    const int row = task_rows[i];
    const int m = task_rows[i + 1] - row;
    if (m <= 0 || m > kMaxTaskDim) return false;
    const auto Ji = J.middleRows(row, m);
    int columns[kMaxTaskDim];
    const bool selection = StackProducts::IsSelection(Ji, columns);
    if (selection) {
      Jp_.resize(m, n);
      Ji_M_inv_.resize(m, n);
      for (int r = 0; r < m; ++r) {
        Jp_.row(r) = N_.row(columns[r]);
        Ji_M_inv_.row(r) = G.row(columns[r]);
      }
    } else {
      Jp_.noalias() = Ji * N_;
      Ji_M_inv_.noalias() = Ji * G;
    }
    Jp_M_inv_.noalias() = Jp_ * G;
    TruncatedInverse::Matrix lambda_inv(m, m);
    lambda_inv.noalias() = Jp_M_inv_ * Jp_.transpose();
    // Eq. (20)'s threshold is relative to the task's own unprojected inverse inertia
    // J_i G J_i': its trace (kTrace), or, unit-consistent, each direction's share of it
    // (kTaskInertia). Either way a task the higher ones leave no freedom gets rank 0.
    double scale = 0.0;
    const bool relative = truncation_ == TruncationRule::kTaskInertia;
    TruncatedInverse::Matrix lambda0_inv(m, m);
    if (relative) {
      lambda0_inv.noalias() = Ji_M_inv_ * Ji.transpose();
    } else {
      for (int r = 0; r < m; ++r) scale += Ji_M_inv_.row(r).dot(Ji.row(r));
    }
    BoundedVector<kMaxTaskDim> drift = Jd_qd.segment(row, m);
    if (consistent) drift.noalias() += Ji * contacts.ContactAcceleration();
    const bool last = i + 1 == num_tasks;
    if (last && !compute_L_Jpre_) {
      // The last task needs only its map: with P = L_pinv L (TruncatedInverse), (15) becomes
      //   A_i' = P (J_i|pre G force_A + J_i G As'),  B_i = P (J_i|pre G (force_B - h) + drift
      //   + J_i G Bs), which skips the products with L of a large (posture) task.
      ranks_[i] = relative ? truncated_.ComputeProjectorRelative(lambda_inv, lambda0_inv, threshold)
                           : truncated_.ComputeProjector(lambda_inv, threshold, scale);
      const auto& P = truncated_.projector();
      MatrixTA X(m, na);
      X.noalias() = Jp_M_inv_ * force_A;
      X.noalias() += Ji_M_inv_ * As_T_;
      A_T_.middleRows(row, m).noalias() = P * X;
      VectorN force_B_minus_h = force_B - h;
      BoundedVector<kMaxTaskDim> y(m);
      y.noalias() = Jp_M_inv_ * force_B_minus_h;
      y += drift;
      y.noalias() += Ji_M_inv_ * Bs_;
      B_.segment(row, m).noalias() = P * y;
      break;
    }
    ranks_[i] = relative ? truncated_.ComputeRelative(lambda_inv, lambda0_inv, threshold)
                         : truncated_.Compute(lambda_inv, threshold, scale);
    const auto& L = truncated_.L();
    const auto& L_pinv = truncated_.L_pinv();
    if (compute_L_Jpre_) L_Jpre_.middleRows(row, m).noalias() = L * Jp_;
    // Jbar_i|pre' = L J_i|pre G  (m x n)
    Jbar_T_.noalias() = L * Jp_M_inv_;
    AF_T_.noalias() = Jbar_T_ * force_A;  // (16a)
    BF_.noalias() = Jbar_T_ * force_B;    // (16b)
    L_Ji_Minv_.noalias() = L * Ji_M_inv_;
    BoundedVector<kMaxTaskDim> eta(m);
    eta.noalias() = Jbar_T_ * h;
    eta.noalias() -= L * drift;
    // (15) with the couplings (16e), (16f) of the higher tasks.
    MatrixTA sum_A(m, na);
    sum_A = AF_T_;
    sum_A.noalias() += L_Ji_Minv_ * As_T_;
    BoundedVector<kMaxTaskDim> sum_B(m);
    sum_B = BF_ - eta;
    sum_B.noalias() += L_Ji_Minv_ * Bs_;
    A_T_.middleRows(row, m).noalias() = L_pinv * sum_A;
    B_.segment(row, m).noalias() = L_pinv * sum_B;
    if (i + 1 == num_tasks) break;  // nothing below the last task needs its coupling
    // Coupling sums for the tasks below (16c, 16d, with h's share; see the header).
    As_T_.noalias() += Jp_.transpose() * AF_T_;
    BF_.noalias() -= Jbar_T_ * h;
    Bs_.noalias() += Jp_.transpose() * BF_;
    // N_pre(i+1) = N_pre(i) - Jbar_i|pre J_i|pre.
    N_.noalias() -= Jbar_T_.transpose() * Jp_;
  }
  return A_T_.allFinite() && B_.allFinite();
}

}  // namespace wbc
