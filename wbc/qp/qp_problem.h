#pragma once
// The dense convex QP solved by the controller every tick, and the sized result of a solve.
//
//   minimize    1/2 x' H x + g' x
//   subject to  Aeq x  = beq
//               lA <= A x <= uA        (two-sided rows; a side may be -inf / +inf)
//               lb <=  x  <= ub        (a side may be -inf / +inf)
//
// Sizes are fixed when the problem (and the solver workspace) is built; nothing here resizes
// afterwards, so a problem can be refilled in the tick without allocating.

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace wbc::qp {

/// An absent bound: a row with lower -kInf (upper +kInf) has no lower (upper) side.
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Sizes of a QP: variables, equality rows, two-sided inequality rows.
struct QpDimensions {
  int num_vars = 0;  ///< n, the number of decision variables.
  int num_eq = 0;    ///< meq, the rows of Aeq.
  int num_ineq = 0;  ///< m, the rows of A (each two-sided).

  bool operator==(const QpDimensions&) const = default;
};

/// One problem instance. Fields are public (a plain data struct); sizes are set by the
/// constructor and must not change afterwards.
struct QpProblem {
  QpProblem() = default;
  /// Sizes every field; H = 0, g = 0, Aeq = 0, beq = 0, A = 0, all bounds infinite.
  explicit QpProblem(const QpDimensions& dims);

  /// The sizes implied by the fields (num_vars from g, num_eq from beq, num_ineq from lA).
  QpDimensions dims() const;

  /// 1/2 x'Hx + g'x. \param[in] x (dim n).
  double Objective(const Eigen::VectorXd& x) const;

  Eigen::MatrixXd H;    ///< Hessian, n x n, symmetric positive definite.
  Eigen::VectorXd g;    ///< Linear cost, n.
  Eigen::MatrixXd Aeq;  ///< Equality matrix, meq x n.
  Eigen::VectorXd beq;  ///< Equality right-hand side, meq.
  Eigen::MatrixXd A;    ///< Inequality matrix, m x n.
  Eigen::VectorXd lA;   ///< Lower row bounds, m (entries may be -inf).
  Eigen::VectorXd uA;   ///< Upper row bounds, m (entries may be +inf).
  Eigen::VectorXd lb;   ///< Lower variable bounds, n (entries may be -inf).
  Eigen::VectorXd ub;   ///< Upper variable bounds, n (entries may be +inf).
};

/// What is wrong with a problem, found before any iteration (in a solve: kInvalidInput).
enum class QpInputError : std::uint8_t {
  kNone = 0,
  kSizeMismatch,         ///< A field's size disagrees with the dimensions.
  kNonFinite,            ///< NaN or Inf in H, g, Aeq, beq or A; NaN in a bound.
  kWrongInfinity,        ///< A lower bound of +inf or an upper bound of -inf.
  kCrossedBounds,        ///< lA > uA or lb > ub for some entry.
  kNotSymmetric,         ///< H differs from H' by more than 1e-9 max|H|.
  kNotPositiveDefinite,  ///< Cholesky of H failed (reported by the solvers).
};

/// A short lower-case description, e.g. "crossed bounds (l > u)".
const char* ToString(QpInputError error) noexcept;

/// Checks sizes against dims, finiteness, infinities, crossed bounds and symmetry of H.
/// Allocation-free and noexcept: the solvers call it at the start of every solve.
QpInputError CheckProblem(const QpProblem& problem, const QpDimensions& dims) noexcept;

/// Result of a solve. See docs/qp.md, "Status".
enum class QpStatus : std::uint8_t {
  kOptimal = 0,     ///< KKT conditions hold to the solver's tolerances.
  kInfeasible,      ///< The constraints have no common point (proved by the dual).
  kIterationLimit,  ///< max_iterations reached; x is not optimal.
  kTimeLimit,       ///< The wall-time budget ran out; x is not optimal.
  kNumericalError,  ///< Breakdown (non-finite iterate, solver failure); x is meaningless.
  kInvalidInput,    ///< The problem was rejected before iterating (see QpInputError).
};

/// "optimal", "infeasible", "iteration_limit", "time_limit", "numerical_error", "invalid_input".
const char* ToString(QpStatus status) noexcept;

/// Which side of a two-sided constraint is active.
enum class ActiveSide : std::int8_t { kLower = -1, kInactive = 0, kUpper = 1 };

/// The active (working) set at a solution: one entry per inequality row and per variable bound.
/// Equalities are always active and are not listed. An entry with l == u reports kLower.
struct ActiveSet {
  ActiveSet() = default;
  explicit ActiveSet(const QpDimensions& dims);
  /// Marks everything inactive (no allocation).
  void Clear() noexcept;
  /// Number of active rows plus active bounds.
  int size() const noexcept;

  std::vector<ActiveSide> rows;    ///< m entries.
  std::vector<ActiveSide> bounds;  ///< n entries.
};

/// Solution, multipliers and bookkeeping. Sized once; solves write into it without allocating.
///
/// Multiplier convention (the same as Ipopt's), stationarity reads
///   H x + g + Aeq' y_eq + A' z_ineq + z_bounds = 0,
/// with z_ineq(i) >= 0 if only the upper side of row i can be active, <= 0 for the lower side,
/// and the same for z_bounds.
struct QpResult {
  QpResult() = default;
  explicit QpResult(const QpDimensions& dims);

  QpStatus status = QpStatus::kInvalidInput;
  QpInputError input_error = QpInputError::kNone;  ///< Why, when status is kInvalidInput.
  Eigen::VectorXd x;                               ///< Solution, n.
  Eigen::VectorXd y_eq;                            ///< Equality multipliers, meq.
  Eigen::VectorXd z_ineq;                          ///< Row multipliers, m.
  Eigen::VectorXd z_bounds;                        ///< Bound multipliers, n.
  ActiveSet active;                                ///< Active set at x.
  double objective = 0.0;                          ///< 1/2 x'Hx + g'x at x.
  int iterations = 0;         ///< Solver iterations (active-set: additions + drops).
  double solve_time_s = 0.0;  ///< Wall time of the solve, seconds.
};

}  // namespace wbc::qp
