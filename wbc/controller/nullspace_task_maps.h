#pragma once
// Algorithm 1 of the paper (eq. 12-16): for K tasks in priority order, the task accelerations
// as affine maps of the actuated torques, xdd_i = A_i' tau + B_i (13), through the recursive
// dynamically consistent null-space projectors of the higher tasks:
//   N_pre(1) = I,   N_pre(i+1) = N_pre(i) - Jbar_i|pre J_i|pre
//   J_i|pre = J_i N_pre(i),   L_i|pre = eq. (20) of J_i|pre inv(M) J_i|pre',
//   Jbar_i|pre = inv(M) J_i|pre' L_i|pre
//   AF_i' = Jbar_i|pre' (Jc' Ac' + S'),   BF_i = Jbar_i|pre' Jc' Bc                 (16a, 16b)
//   As_i' = sum_{j<i} J_j|pre' AF_j',     Bs_i = sum_{j<i} J_j|pre' (BF_j - Jbar_j|pre' h)
//   AT_i' = L_i|pre J_i inv(M) As_i',     BT_i = L_i|pre J_i inv(M) Bs_i            (16e, 16f)
//   A_i'  = inv(L_i|pre) (AF_i' + AT_i'), B_i = inv(L_i|pre) (BF_i + BT_i - eta_i)    (15)
//   eta_i = Jbar_i|pre' h - L_i|pre J_i d qd
// inv(L_i|pre) is the pseudo-inverse of the truncated L (eq. 20).
//
// One deliberate difference from the printed (16d): the coupling sum Bs carries each higher
// task's share of h (-Jbar_j|pre' h) as well as BF_j. With it, and with full-rank tasks, the map
// is exact: A_i' = J_i Aq' and B_i = J_i Bq + J_i d qd for every task, which
// test/controller/nullspace_task_maps_test.cc checks; without it the lower tasks' B_i miss the
// gravity and Coriolis forces that the higher tasks' channels carry. Where a task conflicts with
// the ones above it (J_i|pre loses rank), eq. (20) removes the conflicting directions from its
// map, which is what protects the higher-priority tasks in the QP.
//
// The metric (NullspaceMetric): the paper builds the projectors with inv(M). With the rolling
// constraints eliminated, that lets a lower task count on motions that slip the wheels, and the
// conflict it has with the tasks above goes undetected (test/controller/conflicting_tasks_test.cc
// measures it). With Phi = Nc inv(M) in place of inv(M), the same algebra holds (Phi is
// symmetric and N Phi = Phi N'), the maps stay exact in the full-rank case, Jbar' Jc' = 0 drops
// the contact terms of (16a, 16b), and the contacts' acceleration -Jcbar Jcd qd joins eta.

#include <cstdint>

#include "wbc/controller/contact_elimination.h"
#include "wbc/controller/fixed_size.h"
#include "wbc/controller/projected_task_maps.h"
#include "wbc/controller/stack_products.h"
#include "wbc/controller/truncated_inverse.h"

namespace wbc {

/// The inverse inertia that defines the projectors, task inertias and dynamically consistent
/// inverses of Algorithm 1.
enum class NullspaceMetric : std::uint8_t {
  /// inv(M), as printed. The projectors then admit motions that break the rolling constraints,
  /// so a lower task keeps directions that only such motions could give (see below).
  kInverseInertia,
  /// Phi = Nc inv(M) = inv(M) - Jcbar Jc inv(M), the inverse inertia of the robot held by its
  /// wheel contacts (the support-consistent inertia of Sentis and Khatib 2005). The projectors
  /// see only motions the contacts allow, so eq. (20) truncates exactly the directions a task
  /// cannot get without disturbing the ones above it. The default.
  kContactConsistent,
};

/// Which eigenvalues eq. (20) truncates (docs/controller.md, "Eq. (20)'s truncation").
enum class TruncationRule : std::uint8_t {
  /// Those of J_i|pre G J_i|pre' below threshold x trace(J_i G J_i'): one number in the task's
  /// mixed units (rad and m), dominated by its lightest direction.
  kTrace,
  /// Those whose fraction of the task's own inertia-weighted freedom left by the higher tasks
  /// (the eigenvalues of the whitened J_i|pre G J_i|pre', in [0, 1]) is below threshold:
  /// dimensionless, per task (TruncatedInverse::ComputeRelative). The default.
  kTaskInertia,
};

class NullspaceTaskMaps {
 public:
  using MatrixN = BoundedMatrix<kMaxDof, kMaxDof>;
  using MatrixTN = BoundedMatrix<kMaxTaskDim, kMaxDof>;
  using MatrixTA = BoundedMatrix<kMaxTaskDim, kMaxActuated>;
  using MatrixSN = BoundedMatrix<kMaxStackDim, kMaxDof>;
  using MatrixSA = BoundedMatrix<kMaxStackDim, kMaxActuated>;
  using MatrixNA = BoundedMatrix<kMaxDof, kMaxActuated>;
  using VectorN = BoundedVector<kMaxDof>;
  using VectorS = BoundedVector<kMaxStackDim>;

  explicit NullspaceTaskMaps(int nv);

  /// \param M_inv     inverse mass matrix (nv x nv)
  /// \param h         C + G minus known generalized forces (nv), as given to `contacts`
  /// \param contacts  the contact elimination of this state
  /// \param J         the task Jacobians stacked in priority order (sum m_i x nv)
  /// \param Jd_qd     their Jd qd (sum m_i)
  /// \param task_rows the row offset of each task in J, and the end: K + 1 entries, ascending
  /// \param num_tasks K
  /// \param threshold eq. (20)'s threshold, relative as set_truncation says
  /// \return false if a result is not finite. A task left with no freedom by the tasks above it
  /// has rank 0 and a zero map: it asks for nothing (rank() reports it).
  /// With the contact-consistent metric the maps are computed as ProjectedTaskMaps does (the
  /// same results within rounding, a fraction of the cost), with the inverse-inertia metric by
  /// the recursion below.
  bool Compute(const MatrixN& M_inv, const VectorN& h, const ContactElimination& contacts,
               const MatrixSN& J, const VectorS& Jd_qd, const int* task_rows, int num_tasks,
               double threshold) noexcept;

  /// The printed recursion (eq. 12-16 as above), for either metric: what Compute did before the
  /// projected form, kept as its reference (tests and BM_ControllerTick compare the two).
  bool ComputeRecursive(const MatrixN& M_inv, const VectorN& h, const ContactElimination& contacts,
                        const MatrixSN& J, const VectorS& Jd_qd, const int* task_rows,
                        int num_tasks, double threshold) noexcept;
  /// Makes Compute use the recursion for the contact-consistent metric too.
  void set_always_recursive(bool on) { always_recursive_ = on; }

  /// The stacked maps: xdd = A_T tau + B, rows as in J.
  const MatrixSA& A_T() const { return projected_active_ ? projected_.A_T() : A_T_; }
  const VectorS& B() const { return projected_active_ ? projected_.B() : B_; }
  void set_metric(NullspaceMetric metric) { metric_ = metric; }
  void set_truncation(TruncationRule rule) { truncation_ = rule; }
  TruncationRule truncation() const { return truncation_; }
  NullspaceMetric metric() const { return metric_; }

  /// Whether Compute also forms L_i|pre J_i|pre (only the joint-space cost needs it; off by
  /// default because it is one of the larger products of a posture task).
  void set_compute_projected_forces(bool on) {
    compute_L_Jpre_ = on;
    projected_.set_compute_projected_forces(on);
  }

  /// L_i|pre J_i|pre of every task, stacked like J (the joint-space cost needs it: eq. 22).
  const MatrixSN& L_Jpre() const { return projected_active_ ? projected_.L_Jpre() : L_Jpre_; }
  /// Rank kept by eq. (20) for task i.
  int rank(int i) const {
    return projected_active_ ? projected_.rank(i) : ranks_[static_cast<std::size_t>(i)];
  }
  /// Most tasks a stack may hold.
  static constexpr int kMaxTasks = StackProducts::kMaxTasks;

 private:
  int nv_;
  MatrixN N_;           // N_pre(i)
  MatrixNA As_T_;       // As_i'
  VectorN Bs_;          // Bs_i
  MatrixTN Jp_;         // J_i|pre
  MatrixTN Jp_M_inv_;   // J_i|pre inv(M)
  MatrixTN Ji_M_inv_;   // J_i inv(M)
  MatrixTN Jbar_T_;     // Jbar_i|pre'
  MatrixTN L_Ji_Minv_;  // L_i|pre J_i inv(M)
  MatrixTA AF_T_;
  BoundedVector<kMaxTaskDim> BF_;
  TruncatedInverse truncated_;
  MatrixSA A_T_;
  VectorS B_;
  MatrixSN L_Jpre_;
  int ranks_[kMaxTasks] = {};
  bool compute_L_Jpre_ = false;
  StackProducts stack_;
  ProjectedTaskMaps projected_;
  bool projected_active_ = false;
  bool always_recursive_ = false;
  NullspaceMetric metric_ = NullspaceMetric::kContactConsistent;
  TruncationRule truncation_ = TruncationRule::kTrace;
};

}  // namespace wbc
