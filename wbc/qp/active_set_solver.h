#pragma once
// The real-time QP solver of the tick: the dual active-set method of Goldfarb and Idnani,
//   D. Goldfarb, A. Idnani, "A numerically stable dual method for solving strictly convex
//   quadratic programs", Mathematical Programming 27 (1983) 1-33,
// with the factorization updates of its Section 4 (J = L^-T Q, R upper triangular, Givens
// rotations), as in quadprog (Turlach) and eiquadprog (Di Gaspero). docs/qp.md explains the
// method, the warm start, the guarantees and the limits.
//
// Everything is sized in the constructor; Solve() and SolveWarm() allocate nothing, never throw
// and return a QpStatus.

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "wbc/qp/qp_solver.h"

namespace wbc::qp {

/// A monotonic clock in seconds. Must not allocate or throw; nullptr means steady_clock.
using QpClock = double (*)() noexcept;

/// Tuning of the active-set solver.
struct ActiveSetSettings {
  /// Cap on iterations (each constraint addition or drop is one iteration).
  int max_iterations = 500;
  /// Wall-time budget of one solve, seconds (+inf: none). Checked once per iteration.
  double max_time_s = std::numeric_limits<double>::infinity();
  /// A one-sided constraint n'x >= b counts as violated when n'x - b < -tol (1 + |b|).
  double feasibility_tol = 1e-10;
  /// A constraint whose normal n has ||J2' n|| <= tol ||J' n|| is treated as linearly dependent
  /// on the active constraints (Goldfarb-Idnani's z = 0 case).
  double dependence_tol = 1e-10;
  /// Clock for the time budget; nullptr: std::chrono::steady_clock.
  QpClock clock = nullptr;
  /// When the working set starts empty (no equalities, a cold start or an empty guess), test the
  /// unconstrained minimum against every row and bound before forming J = L^-T, and return it
  /// when it violates none (docs/qp.md, "The unconstrained fast path"). Off: J is always formed
  /// first (the path before the fast path existed; kept to measure it, docs/benchmarks.md).
  bool unconstrained_fast_path = true;
};

/// Goldfarb-Idnani dual active-set solver for strictly convex dense QPs of fixed size.
class ActiveSetSolver final : public QpSolver {
 public:
  /// Sizes the workspace. \param[in] dims The problem sizes every later solve must have.
  explicit ActiveSetSolver(const QpDimensions& dims, const ActiveSetSettings& settings = {});

  /// Cold start: from the unconstrained minimum (equalities only).
  QpStatus Solve(const QpProblem& problem, QpResult* result) noexcept override;

  /// Warm start: the guessed constraints are put in the working set first, those with negative
  /// multipliers are dropped, and the dual method continues from there. Any guess (even a wrong
  /// or inconsistent one) gives the same optimum as a cold start. `guess` may alias
  /// result->active.
  QpStatus SolveWarm(const QpProblem& problem, const ActiveSet& guess,
                     QpResult* result) noexcept override;

  QpDimensions dims() const noexcept override { return dims_; }
  const char* name() const noexcept override { return "active-set"; }

  const ActiveSetSettings& settings() const noexcept { return settings_; }
  void set_settings(const ActiveSetSettings& settings) noexcept { settings_ = settings; }

 private:
  QpStatus SolveImpl(const QpProblem& problem, const ActiveSet* guess, QpResult* result) noexcept;
  QpStatus Run(const ActiveSet* guess, double start) noexcept;
  bool Factorize(const QpProblem& problem) noexcept;
  void FormJ() noexcept;
  bool StartsEmpty(const ActiveSet* guess) const noexcept;
  void LoadConstraints(const QpProblem& problem) noexcept;
  bool AddWarmConstraints(const ActiveSet& guess) noexcept;
  void SolveOnWorkingSet() noexcept;
  bool DropNegativeMultiplier() noexcept;
  bool EqualitiesConsistent() const noexcept;
  int MostViolated() noexcept;
  double Slack(int id) const noexcept;
  void LoadNormal(int id) noexcept;
  void ComputeStepVectors() noexcept;
  bool Dependent() const noexcept;
  void AddToWorkingSet(int id) noexcept;
  void DropFromWorkingSet(int position) noexcept;
  void RotateColumns(int a, int b, double c, double s) noexcept;
  void WriteResult(const QpProblem& problem, QpResult* result) noexcept;
  double Now() const noexcept;

  QpDimensions dims_;
  ActiveSetSettings settings_;
  int num_constraints_;  // One-sided constraints: meq + 2 m + 2 n.

  // The problem of the solve in progress (valid only inside Solve / SolveWarm).
  const QpProblem* problem_ = nullptr;
  Eigen::VectorXd b_;         // Right-hand side b_k of every one-sided constraint n_k' x >= b_k.
  Eigen::VectorXd row_norm_;  // ||a_i|| of each row of A.

  // Goldfarb-Idnani factorization: J = L^-T Q (n x n), R (q x q upper triangular, in an n x n
  // buffer), with L L' = H and L^-1 N_active = Q [R; 0].
  Eigen::MatrixXd chol_;  // L, lower triangle.
  Eigen::MatrixXd j_;
  Eigen::MatrixXd r_;
  Eigen::VectorXd x_unc_;  // -H^-1 g.
  Eigen::VectorXd x_;
  Eigen::VectorXd ax_;            // A x.
  Eigen::VectorXd np_;            // Normal of the constraint being added.
  Eigen::VectorXd d_;             // J' np.
  Eigen::VectorXd z_;             // Primal step direction J2 d2.
  Eigen::VectorXd rr_;            // Dual step direction R^-1 d1.
  Eigen::VectorXd w_;             // Scratch for the working-set solve.
  Eigen::VectorXd u_;             // Multipliers of the working set (>= 0 for inequalities).
  Eigen::VectorXi working_;       // Constraint ids in the working set, in factorization order.
  Eigen::VectorXi skipped_eq_;    // Equalities left out as linearly dependent.
  std::vector<bool> in_working_;  // Per constraint id.
  int q_ = 0;                     // Size of the working set.
  int num_eq_active_ = 0;         // Equalities at the front of the working set.
  int num_skipped_eq_ = 0;
  int iterations_ = 0;
};

}  // namespace wbc::qp
