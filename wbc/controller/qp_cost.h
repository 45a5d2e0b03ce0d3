#pragma once
// The QP cost of the three formulations, over the actuated torques tau (na):
//
//  operational space (eq. 17-19), for nullspace_opspace (Algorithm 1 maps) and weighted (plain
//  maps J_i Aq', J_i Bq + J_i d qd):
//      min ||xdd* - (A' tau + B)||^2_W + eps ||tau||^2
//      H = A W A' + eps I,   g = A W (B - xdd*)                                        (19)
//  where eps I is taken in the Jacobi-scaled torques: H += eps diag(A W A') (the same for the
//  joint-space cost; see Regularize in qp_cost.cc);
//  (our A_T is the paper's A': rows are task coordinates, columns torques.)
//
//  joint space (eq. 21-23), for nullspace_jointspace: each task's acceleration error becomes a
//  torque through Q_i|pre = P J_i|pre' L_i|pre (22), P = pinv(Pqr S') Pqr the QR projector of
//  the contact Jacobian (Jc' = Q [R; 0], Pqr = [0 I] Q'), and
//      min sum_i w_i || sum_{j<=i} Q_j (xdd*_j - A_j' tau - B_j) ||^2 + eps ||tau||^2    (23)
//  with one scalar weight w_i per task (the mean of its weight vector): the torque-space
//  residual has no task coordinates to weight separately.

#include <array>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "wbc/controller/contact_elimination.h"
#include "wbc/controller/fixed_size.h"
#include "wbc/controller/nullspace_task_maps.h"

namespace wbc {

using MatrixAA = BoundedMatrix<kMaxActuated, kMaxActuated>;
using VectorA = BoundedVector<kMaxActuated>;

/// H and g of eq. (19). \param w_diag the diagonal of W (stack rows). \param rows how many
/// leading rows of the stack count (-1: all): the tasks below them have rank 0 in Algorithm 1,
/// a zero map that adds nothing but arithmetic (the posture task with four wheels down).
void OperationalSpaceCost(const NullspaceTaskMaps::MatrixSA& A_T,
                          const NullspaceTaskMaps::VectorS& B,
                          const NullspaceTaskMaps::VectorS& xdd_ref,
                          const NullspaceTaskMaps::VectorS& w_diag, double eps, MatrixAA* H,
                          VectorA* g, int rows = -1) noexcept;

/// The joint-space cost of eq. (21)-(23); keeps its QR and projector workspace.
class JointSpaceCost {
 public:
  explicit JointSpaceCost(int nv);

  /// \param contacts    the contact elimination of this state (its Jc gives Pqr)
  /// \param maps        Algorithm 1 of this state (its A_T, B and L_i|pre J_i|pre)
  /// \param task_rows   row offsets, K + 1 entries
  /// \param task_weight one scalar per task
  /// \return false if the projector could not be formed.
  bool Compute(const ContactElimination& contacts, const NullspaceTaskMaps& maps,
               const NullspaceTaskMaps::VectorS& xdd_ref, const int* task_rows, int num_tasks,
               const double* task_weight, double eps, MatrixAA* H, VectorA* g) noexcept;

  /// P = pinv(Pqr S') Pqr (na x nv) of the last Compute (formed from its factors on demand).
  const BoundedMatrix<kMaxActuated, kMaxDof>& projector() const;

 private:
  int nv_;
  /// P's factors Z and Y without the QR of Jc' when Pqr S' has full row rank (nc >= 2), false if
  /// the base rows of the contact null space's complement are singular (then the QR path, which
  /// damps, forms P itself).
  bool ProjectorFromContactNullspace(const BoundedMatrix<kMaxContactRows, kMaxDof>& Jc) noexcept;

  Eigen::HouseholderQR<BoundedMatrix<kMaxDof, kMaxContactRows>> qr_;
  Eigen::LLT<BoundedMatrix<kMaxContactRows, kMaxContactRows>> llt_c_;
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt_b_;
  BoundedMatrix<kMaxDof, kMaxContactRows> Z_;  // Jc' R^-T, Jc Jc' = R R'
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::ColMajor, kMaxDof, 6> Y_;  // N_:b R_b^-T
  bool factored_ = false;  // P is S [I - Z Z' + Y Y'] (else P_ holds the QR path's P)
  BoundedMatrix<kMaxContactRows, kMaxStackDim> ZtL_;
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxStackDim> YtL_;
  BoundedMatrix<kMaxDof, kMaxDof> Q_;
  BoundedMatrix<kMaxDof, kMaxDof> Pqr_;
  BoundedMatrix<kMaxDof, kMaxActuated> Pqr_S_T_;
  Eigen::LLT<BoundedMatrix<kMaxDof, kMaxDof>> llt_;
  mutable BoundedMatrix<kMaxActuated, kMaxDof> P_;
  // Eq. (23) as A' M A (Compute): the rank > 0 tasks' rows of A_T, of (L|pre J|pre)' and of
  // xdd* - B, each row's task, the weights summed from each task down, G = P Lambda', M, M A.
  BoundedMatrix<kMaxStackDim, kMaxActuated> A_sel_;
  BoundedMatrix<kMaxDof, kMaxStackDim> L_sel_T_;
  BoundedVector<kMaxStackDim> e_sel_;
  std::array<int, kMaxStackDim> row_task_{};
  std::array<double, NullspaceTaskMaps::kMaxTasks> weight_from_{};
  BoundedMatrix<kMaxActuated, kMaxStackDim> G_;
  BoundedMatrix<kMaxStackDim, kMaxStackDim> M_;
  BoundedMatrix<kMaxStackDim, kMaxActuated> MA_;
};

}  // namespace wbc
