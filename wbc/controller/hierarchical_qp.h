#pragma once
// The `hierarchical` formulation (docs/controller.md, "The strict hierarchy"): a lexicographic
// sequence of least-squares QPs over the actuated torques, the ground truth for "priority".
//
// The tasks of the stack are the levels, in priority order (the same stack and order that
// Algorithm 1 uses), each with its exact acceleration map xdd_i = A_i' tau + B_i (the plain maps
// J_i Aq', J_i Bq + J_i d qd of eq. 9-11, as in the weighted baseline). In the Jacobi-scaled
// torques x (tau = D x, docs/controller.md step 9), level j solves
//
//   min_x  1/2 || W_j^1/2 (A_j' D x + B_j - xdd*_j) ||^2 + eps/2 ||x||^2
//   s.t.   the constraints of eq. (24)-(25) (joint position and velocity rows, friction
//          pyramids, normal force band, torque bounds), the same rows as every formulation,
//          A_p' D x = A_p' D x*_p for every level p < j (the higher levels keep their optimum).
//
// The last condition is exact for least-squares levels: ||A_p' D x - b||^2 is strictly convex in
// A_p' D x, so over a convex feasible set the optimal task acceleration is unique and the set of
// optimal torques is {x feasible : A_p' D x = A_p' D x*_p}. It is implemented as a null-space
// parametrization x = x*_{j-1} + Z_j u, with Z_j (na x k_j) an orthonormal basis of the null
// space of the stacked higher rows. The basis is nested: Z_{j+1} = Z_j N_j, with N_j an
// orthonormal basis of the null space of level j's rows seen from the directions still free
// (its unit-normalized rows times Z_j, m_j x k_j), from a column-pivoted Householder QR of their
// transpose; a pivot counts as non-zero above kRankTolerance (the rows have unit length, so
// the rank does not depend on the tasks' units). Level j then costs a k_j x m_j QR and products
// with k_j columns, not a QR of every row above it in all na directions (docs/controller.md,
// "The strict hierarchy"). Why not equality rows in the solver: near a singularity the stacked
// rows are nearly dependent, and equality rows then give the dual method a badly conditioned
// working set and huge multipliers; the basis removes those directions once, and x*_{j-1}
// (feasible) makes u = 0 a feasible start of every level. After the last task, a regularization
// level min ||x||^2 fixes what is left (the internal contact forces); that is the eps ||tau||^2
// of the other formulations.
//
// Every level is solved by a wbc::qp::ActiveSetSolver (the tick's real-time solver) of its own
// size: one solver per null-space dimension k = 1 .. na, each sized once (k variables u, no
// equality, the constraint rows and the torque bounds as m + na rows). Each level keeps its own
// warm-start active set (rows only: a level has no bounds on u). The reference form
// (set_reference_form, the reference tick of ControllerSetup::reference_tick) is the
// implementation before the nested basis: the basis from a QR of all stacked rows at every level,
// padded with zero columns to na, every level solved in na variables; it gives the same solution
// within rounding. Everything is sized in the constructor; Solve allocates nothing and throws
// nothing.

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <memory>
#include <vector>

#include "wbc/controller/fixed_size.h"
#include "wbc/controller/nullspace_task_maps.h"
#include "wbc/qp/active_set_solver.h"

namespace wbc {

class HierarchicalQp {
 public:
  /// Pivots of the stacked, row-normalized higher-level rows at or below this fraction of the
  /// largest count as zero: those directions are left to the lower levels [-]. Round-off of
  /// exactly dependent rows is about 1e-15; a near-singular task (arm stretched within 5 mm of
  /// straight) has pivots of 1e-3 and more, which stay constrained (conflicting_tasks_test).
  static constexpr double kRankTolerance = 1e-9;

  /// \param base     the sizes of the controller's QP (na variables, no equality, m rows)
  /// \param max_levels the most tasks a stack may hold (one more level is the regularization)
  /// \param settings the solver settings; max_time_s is the budget of the whole hierarchy
  HierarchicalQp(const qp::QpDimensions& base, int max_levels,
                 const qp::ActiveSetSettings& settings);

  /// Solves the hierarchy. \param problem the controller's scaled QP: its A, lA, uA, lb, ub are
  /// the constraints; its H and g are not used. \param A_T, B the stacked exact task maps in the
  /// torques [N m] -> task acceleration; \param scale D (na); \param xdd_ref, w_diag the
  /// references and weights, stacked like A_T; \param task_rows K + 1 row offsets; \param eps
  /// the regularization (at least 1e-12 is used: every level's Hessian must be positive
  /// definite). \return the status of the first level (kOptimal: x() holds the solution; a lower
  /// level that fails or runs out of time leaves the solution of the levels above it, which
  /// satisfies every constraint; levels_solved() tells how many).
  qp::QpStatus Solve(const qp::QpProblem& problem, const NullspaceTaskMaps::MatrixSA& A_T,
                     const NullspaceTaskMaps::VectorS& B, const NullspaceTaskMaps::VectorS& xdd_ref,
                     const NullspaceTaskMaps::VectorS& w_diag, const Eigen::VectorXd& scale,
                     const int* task_rows, int num_tasks, double eps) noexcept;

  /// Forgets the warm starts of every level.
  void Reset() noexcept;

  /// The reference form (the implementation before the nested basis, see above), for the
  /// reference tick. Off by default.
  void set_reference_form(bool on) noexcept { reference_form_ = on; }

  /// The solution in the scaled torques x (tau = scale .* x).
  const Eigen::VectorXd& x() const { return x_; }
  int levels_solved() const { return levels_solved_; }
  /// Solver iterations summed over the levels of the last Solve.
  int iterations() const { return iterations_; }
  /// Active rows at the last level solved (its rows are the m + na of the base QP).
  int active_constraints() const { return active_; }
  /// Free directions left below level j (na at j = 0) by the last Solve.
  int free_directions(int level) const { return free_[static_cast<std::size_t>(level)]; }

 private:
  // The level's rows of Aj_ (`rows` of them) are kept by every lower level: their unit scale
  // for NestBasis, in the reference form the unit rows appended to stacked_.
  void KeepLevelRows(int rows, int* stacked_rows) noexcept;
  // Shrinks Z_ to the null space, within the current basis, of the level's rows Y_ (Aj Z, each
  // scaled by row_scale_). Returns the new dimension.
  int NestBasis(int rows) noexcept;
  // The reference form: Z_ from the first `rows` rows of stacked_ (unit rows), padded to na
  // columns. Returns the null dimension.
  int ReferenceBasis(int rows) noexcept;
  // Takes the level's unconstrained minimum into x_ when it is feasible; false (x_ unchanged)
  // when it is not, or H is not positive definite: the solver then decides.
  bool UnconstrainedStep(const qp::QpProblem& problem, const qp::QpProblem& level) noexcept;
  double Now() const noexcept;

  int na_;
  int m_;  // rows of the base QP
  qp::ActiveSetSettings settings_;
  bool reference_form_ = false;
  // Per null-space dimension k = 1 .. na (index k - 1): the level's QP, solver, result and the
  // warm-start guess handed to the solver.
  std::vector<qp::QpProblem> level_;
  std::vector<std::unique_ptr<qp::ActiveSetSolver>> solver_;
  std::vector<qp::QpResult> result_;
  std::vector<qp::ActiveSet> guess_;
  // Per level: the active rows of its last solve (the m + na rows; the bounds are unused).
  std::vector<qp::ActiveSet> warm_;
  std::vector<char> have_warm_;
  std::vector<int> free_;
  Eigen::VectorXd x_;
  Eigen::VectorXd cx_;                           // the base rows at x*: [A x; x]
  Eigen::VectorXd dx_;                           // Z u of the unconstrained step
  Eigen::VectorXd adx_;                          // A Z u
  BoundedMatrix<kMaxActuated, kMaxActuated> Z_;  // na x k
  BoundedMatrix<kMaxActuated, kMaxActuated> Z_next_;
  BoundedMatrix<kMaxActuated, kMaxTaskDim> Yn_T_;  // the level's unit rows in the basis, transposed
  BoundedVector<kMaxTaskDim> row_scale_;           // 1 / ||row of Aj||, 0 for a skipped row
  Eigen::ColPivHouseholderQR<BoundedMatrix<kMaxActuated, kMaxTaskDim>> qr_;
  BoundedMatrix<kMaxActuated, kMaxActuated> Q_;  // the reference form's Q
  Eigen::LLT<BoundedMatrix<kMaxActuated, kMaxActuated>> llt_;
  BoundedVector<kMaxActuated> u_;
  // The reference form's stack of unit rows and its QR.
  BoundedMatrix<kMaxStackDim, kMaxActuated> stacked_;
  BoundedMatrix<kMaxActuated, kMaxStackDim> stacked_T_;
  Eigen::ColPivHouseholderQR<BoundedMatrix<kMaxActuated, kMaxStackDim>> stacked_qr_;
  BoundedMatrix<kMaxTaskDim, kMaxActuated> Aj_;  // W^1/2 A_j' D
  BoundedMatrix<kMaxTaskDim, kMaxActuated> Y_;   // Aj Z
  BoundedVector<kMaxTaskDim> e_;
  int levels_solved_ = 0;
  int iterations_ = 0;
  int active_ = 0;
};

}  // namespace wbc
