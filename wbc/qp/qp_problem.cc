#include "wbc/qp/qp_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wbc::qp {
namespace {

// Relative symmetry tolerance on H: loose enough for H = A W A' assembled in floating point.
constexpr double kSymmetryTol = 1e-9;

// 0 * v is NaN exactly when v is NaN or +-inf; Eigen vectorizes the sum.
template <typename Derived>
bool AllFinite(const Eigen::DenseBase<Derived>& m) noexcept {
  return m.size() == 0 || (m.derived().array() * 0.0).sum() == 0.0;
}

// Checks one pair of bound vectors: NaN, wrong-side infinity, crossing.
QpInputError CheckBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) noexcept {
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    const double l = lower(i);
    const double u = upper(i);
    if (std::isnan(l) || std::isnan(u)) return QpInputError::kNonFinite;
    if (l == kInf || u == -kInf) return QpInputError::kWrongInfinity;
    if (l > u) return QpInputError::kCrossedBounds;
  }
  return QpInputError::kNone;
}

}  // namespace

QpProblem::QpProblem(const QpDimensions& dims)
    : H(Eigen::MatrixXd::Zero(dims.num_vars, dims.num_vars)),
      g(Eigen::VectorXd::Zero(dims.num_vars)),
      Aeq(Eigen::MatrixXd::Zero(dims.num_eq, dims.num_vars)),
      beq(Eigen::VectorXd::Zero(dims.num_eq)),
      A(Eigen::MatrixXd::Zero(dims.num_ineq, dims.num_vars)),
      lA(Eigen::VectorXd::Constant(dims.num_ineq, -kInf)),
      uA(Eigen::VectorXd::Constant(dims.num_ineq, kInf)),
      lb(Eigen::VectorXd::Constant(dims.num_vars, -kInf)),
      ub(Eigen::VectorXd::Constant(dims.num_vars, kInf)) {}

QpDimensions QpProblem::dims() const {
  return QpDimensions{static_cast<int>(g.size()), static_cast<int>(beq.size()),
                      static_cast<int>(lA.size())};
}

double QpProblem::Objective(const Eigen::VectorXd& x) const {
  return 0.5 * x.dot(H * x) + g.dot(x);
}

const char* ToString(QpInputError error) noexcept {
  switch (error) {
    case QpInputError::kNone:
      return "none";
    case QpInputError::kSizeMismatch:
      return "size mismatch";
    case QpInputError::kNonFinite:
      return "NaN or Inf in the data";
    case QpInputError::kWrongInfinity:
      return "lower bound +inf or upper bound -inf";
    case QpInputError::kCrossedBounds:
      return "crossed bounds (l > u)";
    case QpInputError::kNotSymmetric:
      return "H is not symmetric";
    case QpInputError::kNotPositiveDefinite:
      return "H is not positive definite";
  }
  return "unknown";
}

const char* ToString(QpStatus status) noexcept {
  switch (status) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kIterationLimit:
      return "iteration_limit";
    case QpStatus::kTimeLimit:
      return "time_limit";
    case QpStatus::kNumericalError:
      return "numerical_error";
    case QpStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

QpInputError CheckProblem(const QpProblem& p, const QpDimensions& dims) noexcept {
  const Eigen::Index n = dims.num_vars;
  const Eigen::Index meq = dims.num_eq;
  const Eigen::Index m = dims.num_ineq;
  if (p.H.rows() != n || p.H.cols() != n || p.g.size() != n || p.Aeq.rows() != meq ||
      p.Aeq.cols() != n || p.beq.size() != meq || p.A.rows() != m || p.A.cols() != n ||
      p.lA.size() != m || p.uA.size() != m || p.lb.size() != n || p.ub.size() != n) {
    return QpInputError::kSizeMismatch;
  }
  if (!AllFinite(p.H) || !AllFinite(p.g) || !AllFinite(p.Aeq) || !AllFinite(p.beq) ||
      !AllFinite(p.A)) {
    return QpInputError::kNonFinite;
  }
  if (const QpInputError e = CheckBounds(p.lA, p.uA); e != QpInputError::kNone) return e;
  if (const QpInputError e = CheckBounds(p.lb, p.ub); e != QpInputError::kNone) return e;
  double max_abs = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) max_abs = std::max(max_abs, std::abs(p.H(i, j)));
  }
  const double tol = kSymmetryTol * std::max(1.0, max_abs);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j + 1; i < n; ++i) {
      if (std::abs(p.H(i, j) - p.H(j, i)) > tol) return QpInputError::kNotSymmetric;
    }
  }
  return QpInputError::kNone;
}

ActiveSet::ActiveSet(const QpDimensions& dims)
    : rows(static_cast<std::size_t>(dims.num_ineq), ActiveSide::kInactive),
      bounds(static_cast<std::size_t>(dims.num_vars), ActiveSide::kInactive) {}

void ActiveSet::Clear() noexcept {
  std::fill(rows.begin(), rows.end(), ActiveSide::kInactive);
  std::fill(bounds.begin(), bounds.end(), ActiveSide::kInactive);
}

int ActiveSet::size() const noexcept {
  const auto active = [](ActiveSide s) { return s != ActiveSide::kInactive; };
  return static_cast<int>(std::count_if(rows.begin(), rows.end(), active) +
                          std::count_if(bounds.begin(), bounds.end(), active));
}

QpResult::QpResult(const QpDimensions& dims)
    : x(Eigen::VectorXd::Zero(dims.num_vars)),
      y_eq(Eigen::VectorXd::Zero(dims.num_eq)),
      z_ineq(Eigen::VectorXd::Zero(dims.num_ineq)),
      z_bounds(Eigen::VectorXd::Zero(dims.num_vars)),
      active(dims) {}

}  // namespace wbc::qp
