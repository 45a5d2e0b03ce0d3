#pragma once
// KKT residuals of a QP solution, used by the tests, wbcd-qp and the solver comparison.

#include "wbc/qp/qp_problem.h"

namespace wbc::qp {

/// Infinity-norm residuals of the KKT conditions at (x, y_eq, z_ineq, z_bounds), with the sign
/// convention of QpResult. All are absolute (not scaled).
struct KktResiduals {
  /// max |H x + g + Aeq' y_eq + A' z_ineq + z_bounds|.
  double stationarity = 0.0;
  /// max of |Aeq x - beq| and the violations of lA <= A x <= uA and lb <= x <= ub.
  double primal_feasibility = 0.0;
  /// max over rows and bounds of |z+ (u - a'x)| and |z- (a'x - l)|, where z+ = max(z, 0) and
  /// z- = max(-z, 0); a multiplier on an infinite side counts in full (dual infeasibility).
  double complementarity = 0.0;

  /// The largest of the three.
  double max() const noexcept;
};

/// Computes the residuals. Allocates temporaries: not for the tick.
/// \param[in] problem The QP. \param[in] result A solution of it (sizes of problem.dims()).
KktResiduals ComputeKktResiduals(const QpProblem& problem, const QpResult& result);

}  // namespace wbc::qp
