#pragma once
// The interface shared by the QP back ends: the real-time active-set solver (the tick) and the
// Ipopt reference (tests, offline analysis, the planner).

#include "wbc/qp/qp_problem.h"

namespace wbc::qp {

/// A QP solver bound to fixed dimensions at construction.
class QpSolver {
 public:
  virtual ~QpSolver() = default;

  /// Solves from scratch. Writes the solution, multipliers, active set, iteration count and
  /// status into *result (sized for dims()), and returns the status. Never throws.
  virtual QpStatus Solve(const QpProblem& problem, QpResult* result) noexcept = 0;

  /// Solves starting from a guess of the active set (for example the previous tick's). A back
  /// end that cannot use the guess ignores it. A wrong guess costs iterations, never accuracy.
  virtual QpStatus SolveWarm(const QpProblem& problem, const ActiveSet& guess,
                             QpResult* result) noexcept {
    static_cast<void>(guess);
    return Solve(problem, result);
  }

  /// The dimensions this solver was built for.
  virtual QpDimensions dims() const noexcept = 0;

  /// "active-set" or "ipopt".
  virtual const char* name() const noexcept = 0;

 protected:
  QpSolver() = default;
  QpSolver(const QpSolver&) = default;
  QpSolver& operator=(const QpSolver&) = default;
};

}  // namespace wbc::qp
