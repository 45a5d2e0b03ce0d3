#pragma once
// Algorithm 1 (eq. 12-16, 20) with the contact-consistent metric Phi = Nc inv(M), computed as
// what its recursion amounts to (derivation: docs/controller.md, "Algorithm 1 as projections of
// the exact maps"): every task's map is the exact task-acceleration map of the constrained
// dynamics with the task-space directions that eq. (20) truncates taken out,
//   A_i' = P_i J_i Aq',   B_i = P_i (J_i Bq + Jd_i qd),   P_i = L_pinv L of eq. (20),
// where eq. (20) acts on the projected task inverse inertia
//   J_i|pre Phi J_i|pre' = G_ii - (G_i< C)(G_i< C)',   G = J Phi J'.
// C holds, per direction kept by the tasks above, its coefficients on their rows: with
// Phi = Y'Y (Y = Pc L^-1, M = L L'), those directions are the orthonormal columns Q = (J Y')_<' C
// of the whitened joint space, so that J_i Y' Q = G_i< C and no nv x nv projector is formed. A task
// keeping the root K of its truncated inertia (L = K K') adds the columns
//   C(<, new) = -C (G_i< C)' K,   C(i, new) = K.
// Once the kept directions fill Phi's range (nv - 3 contacts), a lower task has rank 0 exactly.
//
// Same results as the printed recursion (NullspaceTaskMaps::ComputeRecursive) within rounding:
// test/controller/projected_task_maps_test.cc compares them, ranks, maps and L_i|pre J_i|pre.

#include <array>

#include "wbc/controller/contact_elimination.h"
#include "wbc/controller/fixed_size.h"
#include "wbc/controller/stack_products.h"
#include "wbc/controller/truncated_inverse.h"

namespace wbc {

class ProjectedTaskMaps {
 public:
  using MatrixN = BoundedMatrix<kMaxDof, kMaxDof>;
  using MatrixSN = BoundedMatrix<kMaxStackDim, kMaxDof>;
  using MatrixSA = BoundedMatrix<kMaxStackDim, kMaxActuated>;
  using MatrixS = BoundedMatrix<kMaxStackDim, kMaxStackDim>;
  using VectorS = BoundedVector<kMaxStackDim>;
  static constexpr int kMaxTasks = StackProducts::kMaxTasks;

  explicit ProjectedTaskMaps(int nv);

  /// \param contacts  the contact elimination of this state, with Phi (set_compute_phi); its
  ///                  Aq' must be Phi S' (eq. 11), which the A maps are formed from
  /// \param stack     the structure of J (StackProducts::Analyze on J)
  /// \param J, Jd_qd  the task Jacobians stacked in priority order and their Jd qd
  /// \param task_rows the row offset of each task in J, and the end: K + 1 entries
  /// \param relative  eq. (20)'s rule: true for kTaskInertia, false for kTrace
  /// \return false if a result is not finite.
  bool Compute(const ContactElimination& contacts, const StackProducts& stack, const MatrixSN& J,
               const VectorS& Jd_qd, const int* task_rows, int num_tasks, bool relative,
               double threshold) noexcept;

  /// Whether Compute also forms L_i|pre J_i|pre (the joint-space cost's eq. 22).
  void set_compute_projected_forces(bool on) { compute_L_Jpre_ = on; }

  const MatrixSA& A_T() const { return A_T_; }
  const VectorS& B() const { return B_; }
  const MatrixSN& L_Jpre() const { return L_Jpre_; }
  int rank(int i) const { return ranks_[static_cast<std::size_t>(i)]; }

 private:
  int nv_;
  MatrixSN J_Phi_;  // J Phi
  MatrixS G_;       // J Phi J'
  VectorS B_exact_;
  BoundedMatrix<kMaxStackDim, kMaxDof> C_;  // coefficients of the kept directions on J's rows
  BoundedMatrix<kMaxDof, kMaxDof> R_;       // K_j' J_j|pre of the kept directions, stacked
  TruncatedInverse truncated_;
  MatrixSA A_T_;
  VectorS B_;
  MatrixSN L_Jpre_;
  std::array<int, kMaxTasks> ranks_{};
  bool compute_L_Jpre_ = false;
};

}  // namespace wbc
