#include "wbc/controller/qp_cost.h"

#include <algorithm>
#include <cmath>

#include "wbc/controller/triangular_columns.h"
#include "wbc/errors.h"
#include "wbc/model.h"

namespace wbc {
namespace {

// A' W A is symmetric in exact arithmetic but not bit for bit; the QP checks symmetry. Mirror
// the upper triangle into the lower one.
void Symmetrize(MatrixAA* H) noexcept {
  for (Eigen::Index j = 0; j < H->cols(); ++j) {
    for (Eigen::Index i = j + 1; i < H->rows(); ++i) (*H)(i, j) = (*H)(j, i);
  }
}

// eps ||tau||^2 in the Jacobi-scaled torques (Levenberg-Marquardt): H += eps diag(H). One value
// then suits torques of any effect: a wheel torque moves the wheel's small inertia 1e4 times
// more than a hip torque moves the trunk, so a plain eps I would either swamp the legs' weakest
// task directions or be lost in the wheels' rows.
void Regularize(double eps, MatrixAA* H) noexcept {
  for (Eigen::Index i = 0; i < H->rows(); ++i) {
    const double d = (*H)(i, i);
    (*H)(i, i) = d + eps * (d > 0.0 ? d : 1.0);
  }
}

}  // namespace

void OperationalSpaceCost(const NullspaceTaskMaps::MatrixSA& A_T,
                          const NullspaceTaskMaps::VectorS& B,
                          const NullspaceTaskMaps::VectorS& xdd_ref,
                          const NullspaceTaskMaps::VectorS& w_diag, double eps, MatrixAA* H,
                          VectorA* g, int rows) noexcept {
  const Eigen::Index r = rows < 0 ? A_T.rows() : rows;
  const auto A = A_T.topRows(r);
  // A' W A = (W^1/2 A)' (W^1/2 A) with W diagonal and positive (docs/configuration.md: task
  // weights >= 1e-9): a symmetric rank-r update forms the lower triangle only.
  NullspaceTaskMaps::MatrixSA sqrtW_A = w_diag.head(r).cwiseSqrt().asDiagonal() * A;
  H->setZero(A.cols(), A.cols());
  H->selfadjointView<Eigen::Lower>().rankUpdate(sqrtW_A.transpose());
  H->triangularView<Eigen::StrictlyUpper>() = H->transpose();
  Regularize(eps, H);
  NullspaceTaskMaps::VectorS W_residual = B.head(r) - xdd_ref.head(r);
  W_residual.array() *= w_diag.head(r).array();
  g->noalias() = A.transpose() * W_residual;
}

JointSpaceCost::JointSpaceCost(int nv)
    : nv_(nv),
      A_sel_(kMaxStackDim, nv - kBaseNv),
      L_sel_T_(nv, kMaxStackDim),
      e_sel_(kMaxStackDim) {
  WBC_DEMAND(nv > kBaseNv && nv <= kMaxDof);
}

bool JointSpaceCost::ProjectorFromContactNullspace(
    const BoundedMatrix<kMaxContactRows, kMaxDof>& Jc) noexcept {
  // With Q = [Q1 Q2] the QR basis of Jc' and Pqr = Q2', Pqr S' has full row rank for nc >= 2 and
  //   P = S Q2 inv(Q2' S'S Q2) Q2',   S'S = I - E'E  (E: the base's six rows),
  // so inv(I - U'U) = I + U' inv(I - U U') U with U = E Q2 (push-through) gives, with
  // N = Q2 Q2' = I - Jc' inv(Jc Jc') Jc the projector onto Jc's null space and
  // I - N_bb = Z_b Z_b' (Z = Jc' R^-T, Jc Jc' = R R'):
  //   P = S [N + N_:b inv(Z_b Z_b') N_b:]
  // the same matrix without the nv x nv Q or the (nv - 3nc) x (nv - 3nc) Gram matrix. With
  // N_:b inv(Z_b Z_b') N_b: = Y Y' (Y = N_:b R_b^-T, Z_b Z_b' = R_b R_b'), P = S [I - Z Z' + Y Y']
  // is kept as its factors Z and Y: the tick needs only P times the tasks' rows (Compute).
  const int k = static_cast<int>(Jc.rows());
  BoundedMatrix<kMaxContactRows, kMaxContactRows> JcJcT(k, k);
  JcJcT.noalias() = Jc.lazyProduct(Jc.transpose());
  llt_c_.compute(JcJcT);
  if (llt_c_.info() != Eigen::Success) return false;
  Z_ = Jc.transpose();
  SolveRightLowerTransposed(llt_c_.matrixLLT(), &Z_);
  const Eigen::Matrix<double, 6, 6> base_gram =
      Z_.topRows<kBaseNv>().lazyProduct(Z_.topRows<kBaseNv>().transpose());
  llt_b_.compute(base_gram);
  // Not positive definite, or so ill-conditioned that its inverse would amplify round-off: the
  // QR path, which damps such a Gram matrix.
  if (llt_b_.info() != Eigen::Success) return false;
  const double min_pivot = llt_b_.matrixLLT().diagonal().minCoeff();
  if (!(min_pivot * min_pivot > 1e-10 * base_gram.trace() / kBaseNv)) return false;
  // N_:b = I_:b - Z Z_b'.
  Y_.noalias() = -Z_ * Z_.topRows<kBaseNv>().transpose();
  Y_.topRows<kBaseNv>().diagonal().array() += 1.0;
  SolveRightLowerTransposed(llt_b_.matrixLLT(), &Y_);
  return true;
}

const BoundedMatrix<kMaxActuated, kMaxDof>& JointSpaceCost::projector() const {
  if (factored_) {
    // S [I - Z Z' + Y Y'], formed only when asked (tests, diagnostics; not the tick).
    const int na = nv_ - kBaseNv;
    P_.setZero(na, nv_);
    P_.rightCols(na).setIdentity();
    P_.noalias() -= Z_.bottomRows(na) * Z_.transpose();
    P_.noalias() += Y_.bottomRows(na) * Y_.transpose();
  }
  return P_;
}

bool JointSpaceCost::Compute(const ContactElimination& contacts, const NullspaceTaskMaps& maps,
                             const NullspaceTaskMaps::VectorS& xdd_ref, const int* task_rows,
                             int num_tasks, const double* task_weight, double eps, MatrixAA* H,
                             VectorA* g) noexcept {
  const int n = nv_;
  const int na = n - 6;
  const int k = contacts.contact_rows();
  if (num_tasks < 1 || num_tasks > NullspaceTaskMaps::kMaxTasks) return false;
  factored_ = k >= kBaseNv && ProjectorFromContactNullspace(contacts.Jc());
  if (!factored_) {
    // Pqr: the rows of Q' orthogonal to the range of Jc' (Mistry and Righetti's decomposition):
    // Pqr (Jc' Fc) = 0 removes the contact forces from eq. (2).
    if (k > 0) {
      BoundedMatrix<kMaxDof, kMaxContactRows> Jc_T = contacts.Jc().transpose();
      qr_.compute(Jc_T);
      Q_ = qr_.householderQ();
      Pqr_ = Q_.rightCols(n - k).transpose();
    } else {
      Pqr_.setIdentity(n, n);
    }
    // Pqr S' = the actuated columns of Pqr ((n - k) x na); P = pinv(Pqr S') Pqr. Pqr S' has full
    // rank for any contact set the elimination accepts, but not always full row rank: with fewer
    // than two wheels in contact it has n - k > na rows (28 - 3 nc > 22) and its row Gram matrix
    // is singular. So the pseudo-inverse is taken through the smaller Gram matrix:
    //   n - k <= na:  pinv(A) = A' inv(A A')   (full row rank, nc >= 2)
    //   n - k >  na:  pinv(A) = inv(A' A) A'   (full column rank, nc <= 1)
    // and if that Gram matrix is still not positive definite (a degenerate contact geometry), it
    // is damped by kGramDamping of its mean diagonal entry (Tikhonov; the damped inverse then
    // differs from the pseudo-inverse only in directions with singular values below
    // sqrt(kGramDamping) of the typical one).
    constexpr double kGramDamping = 1e-10;
    Pqr_S_T_ = Pqr_.rightCols(na);
    const bool right_inverse = n - k <= na;
    const int gram_dim = right_inverse ? n - k : na;
    BoundedMatrix<kMaxDof, kMaxDof> gram(gram_dim, gram_dim);
    if (right_inverse) {
      gram.noalias() = Pqr_S_T_ * Pqr_S_T_.transpose();
    } else {
      gram.noalias() = Pqr_S_T_.transpose() * Pqr_S_T_;
    }
    llt_.compute(gram);
    if (llt_.info() != Eigen::Success) {
      const double damping = kGramDamping * (gram.trace() / gram_dim + 1e-300);
      gram.diagonal().array() += damping;
      llt_.compute(gram);
      if (llt_.info() != Eigen::Success) return false;
    }
    if (right_inverse) {
      BoundedMatrix<kMaxDof, kMaxDof> gram_inv_Pqr = Pqr_;
      llt_.solveInPlace(gram_inv_Pqr);
      P_.noalias() = Pqr_S_T_.transpose() * gram_inv_Pqr;
    } else {
      P_.noalias() = Pqr_S_T_.transpose() * Pqr_;
      llt_.solveInPlace(P_);
    }
  }

  // Eq. (23) with D_i = sum_{j<=i} Q_j A_j' and Q_j = P (L_j|pre J_j|pre)' (22): with the rows of
  // the tasks of rank > 0 stacked (r of them; a rank-0 task has L_j|pre J_j|pre = 0), G = P Lambda'
  // (na x r, Lambda those rows of L|pre J|pre), A those rows of A_T (r x na) and E_i the rows of
  // tasks <= i, D_i = G E_i A, so
  //   sum_i w_i D_i' D_i = A' M A,   M = (G'G) o Omega,   Omega_ab = sum_{i >= max(t_a, t_b)} w_i
  //   -sum_i w_i D_i' c_i = -A' M e,  e = xdd* - B on those rows,
  // t_a the task of row a: one r x r matrix in place of a D_i and its product per task.
  const auto& A_T = maps.A_T();
  const auto& B = maps.B();
  int r = 0;
  for (int i = 0; i < num_tasks; ++i) {
    const int row = task_rows[i];
    const int m = task_rows[i + 1] - row;
    if (maps.rank(i) <= 0) continue;
    A_sel_.middleRows(r, m) = A_T.middleRows(row, m);
    L_sel_T_.middleCols(r, m) = maps.L_Jpre().middleRows(row, m).transpose();
    e_sel_.segment(r, m) = xdd_ref.segment(row, m) - B.segment(row, m);
    for (int q = 0; q < m; ++q) row_task_[static_cast<std::size_t>(r + q)] = i;
    r += m;
  }
  // weight_from_[i] = sum_{l >= i} w_l
  double suffix = 0.0;
  for (int i = num_tasks - 1; i >= 0; --i) {
    suffix += task_weight[i];
    weight_from_[static_cast<std::size_t>(i)] = suffix;
  }
  G_.resize(na, r);
  if (factored_) {
    // P Lambda' = S [Lambda' - Z (Z' Lambda') + Y (Y' Lambda')]: products with the k + 6 columns
    // of the factors instead of the nv x nv projector.
    ZtL_.resize(Z_.cols(), r);
    ZtL_.noalias() = Z_.transpose() * L_sel_T_.leftCols(r);
    YtL_.resize(kBaseNv, r);
    YtL_.noalias() = Y_.transpose() * L_sel_T_.leftCols(r);
    G_ = L_sel_T_.block(kBaseNv, 0, na, r);
    G_.noalias() -= Z_.bottomRows(na) * ZtL_;
    G_.noalias() += Y_.bottomRows(na) * YtL_;
  } else {
    G_.noalias() = P_ * L_sel_T_.leftCols(r);
  }
  M_.resize(r, r);
  M_.noalias() = G_.transpose() * G_;
  for (int b = 0; b < r; ++b) {
    const int tb = row_task_[static_cast<std::size_t>(b)];
    for (int a = 0; a < r; ++a) {
      M_(a, b) *= weight_from_[static_cast<std::size_t>(
          std::max(tb, row_task_[static_cast<std::size_t>(a)]))];
    }
  }
  MA_.resize(r, na);
  MA_.noalias() = M_ * A_sel_.topRows(r);
  H->resize(na, na);
  H->noalias() = A_sel_.topRows(r).transpose() * MA_;
  g->resize(na);
  g->noalias() = -(MA_.transpose() * e_sel_.head(r));
  Regularize(eps, H);
  Symmetrize(H);
  return H->allFinite() && g->allFinite();
}

}  // namespace wbc
