#include "wbc/controller/hierarchical_qp.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "wbc/errors.h"

namespace wbc {
namespace {

double SteadySeconds() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

qp::QpDimensions LevelDims(const qp::QpDimensions& base) {
  return qp::QpDimensions{base.num_vars, 0, base.num_ineq + base.num_vars};
}

}  // namespace

HierarchicalQp::HierarchicalQp(const qp::QpDimensions& base, int max_levels,
                               const qp::ActiveSetSettings& settings)
    : na_(base.num_vars),
      m_(base.num_ineq),
      settings_(settings),
      dims_(LevelDims(base)),
      level_(dims_),
      solver_(dims_, settings),
      result_(dims_),
      warm_(static_cast<std::size_t>(max_levels + 1), qp::ActiveSet(dims_)),
      have_warm_(static_cast<std::size_t>(max_levels + 1), 0),
      free_(static_cast<std::size_t>(max_levels + 2), 0),
      x_(Eigen::VectorXd::Zero(base.num_vars)),
      cx_(Eigen::VectorXd::Zero(base.num_ineq + base.num_vars)),
      stacked_(kMaxStackDim, base.num_vars),
      stacked_T_(base.num_vars, kMaxStackDim),
      qr_(base.num_vars, kMaxStackDim),
      Q_(base.num_vars, base.num_vars),
      Z_(base.num_vars, base.num_vars) {
  WBC_DEMAND(base.num_eq == 0 && base.num_vars > 0 && base.num_vars <= kMaxActuated);
  WBC_DEMAND(max_levels >= 1);
  qr_.setThreshold(kRankTolerance);
}

void HierarchicalQp::Reset() noexcept { std::fill(have_warm_.begin(), have_warm_.end(), 0); }

double HierarchicalQp::Now() const noexcept {
  return settings_.clock != nullptr ? settings_.clock() : SteadySeconds();
}

int HierarchicalQp::UpdateNullSpace(int rows) noexcept {
  const int n = na_;
  if (rows == 0) {
    Z_.setIdentity(n, n);
    return n;
  }
  stacked_T_.resize(n, rows);
  stacked_T_ = stacked_.topRows(rows).transpose();
  qr_.compute(stacked_T_);
  const int rank = static_cast<int>(qr_.rank());
  // stacked' P = Q R: the first `rank` columns of Q span the rows' space, the rest its
  // orthogonal complement, the null space of the stacked rows.
  Q_ = qr_.householderQ();
  Z_ = Q_;
  Z_.leftCols(rank).setZero();
  return n - rank;
}

qp::QpStatus HierarchicalQp::Solve(const qp::QpProblem& problem,
                                   const NullspaceTaskMaps::MatrixSA& A_T,
                                   const NullspaceTaskMaps::VectorS& B,
                                   const NullspaceTaskMaps::VectorS& xdd_ref,
                                   const NullspaceTaskMaps::VectorS& w_diag,
                                   const Eigen::VectorXd& scale, const int* task_rows,
                                   int num_tasks, double eps) noexcept {
  const double start = Now();
  const int n = na_;
  const double reg = std::max(eps, 1e-12);
  levels_solved_ = 0;
  iterations_ = 0;
  active_ = 0;
  x_.setZero();
  if (num_tasks < 1 || num_tasks + 1 > static_cast<int>(warm_.size())) {
    return qp::QpStatus::kInvalidInput;
  }
  int free = UpdateNullSpace(0);
  free_[0] = free;
  int stacked_rows = 0;
  qp::QpStatus first_status = qp::QpStatus::kOptimal;
  level_.lb.setConstant(-qp::kInf);
  level_.ub.setConstant(qp::kInf);
  // Levels 0 .. K-1 are the tasks; level K is the regularization min ||x||^2.
  for (int j = 0; j <= num_tasks && free > 0; ++j) {
    const bool regularization = j == num_tasks;
    // The level's cost in u (x = x* + Z u):
    //   1/2 u' (Y'Y + reg I) u + (Y' e + reg Z' x*)' u,  Y = Aj Z, e = Aj x* + rj
    // with Aj = W^1/2 A_j' D [task units / (N m)-scaled], rj = W^1/2 (B_j - xdd*_j); for the
    // regularization level only reg ||x||^2 (divided by reg: I and Z' x*).
    if (regularization) {
      level_.H.setIdentity();
      level_.g.noalias() = Z_.transpose() * x_;
    } else {
      const int row = task_rows[j];
      const int m = task_rows[j + 1] - row;
      if (m <= 0 || m > kMaxTaskDim || row + m > stacked_.rows()) {
        return levels_solved_ == 0 ? qp::QpStatus::kInvalidInput : first_status;
      }
      Aj_.resize(m, n);
      e_.resize(m);
      for (int r = 0; r < m; ++r) {
        const double sw = std::sqrt(w_diag(row + r));
        Aj_.row(r) = sw * A_T.row(row + r).cwiseProduct(scale.transpose());
        e_(r) = sw * (B(row + r) - xdd_ref(row + r));
      }
      e_.noalias() += Aj_ * x_;
      Y_.noalias() = Aj_ * Z_;
      level_.H.noalias() = Y_.transpose() * Y_;
      level_.H.diagonal().array() += reg;
      // Y'Y is symmetric in exact arithmetic only; the solver checks symmetry.
      for (int c = 0; c < n; ++c) {
        for (int r = c + 1; r < n; ++r) level_.H(r, c) = level_.H(c, r);
      }
      level_.g.noalias() = Y_.transpose() * e_;
      level_.g.noalias() += reg * (Z_.transpose() * x_);
    }
    // The constraints at x* + Z u: the base rows [A; I] shifted by their value at x*.
    cx_.head(m_).noalias() = problem.A * x_;
    cx_.tail(n) = x_;
    level_.A.topRows(m_).noalias() = problem.A * Z_;
    level_.A.bottomRows(n) = Z_;
    level_.lA.head(m_) = problem.lA - cx_.head(m_);
    level_.uA.head(m_) = problem.uA - cx_.head(m_);
    level_.lA.tail(n) = problem.lb - x_;
    level_.uA.tail(n) = problem.ub - x_;
    // The budget is the hierarchy's: each level gets what the levels above it left.
    qp::ActiveSetSettings s = settings_;
    if (std::isfinite(settings_.max_time_s)) {
      s.max_time_s = settings_.max_time_s - (Now() - start);
      if (s.max_time_s <= 0.0) break;
    }
    solver_.set_settings(s);
    const auto level = static_cast<std::size_t>(j);
    const qp::QpStatus status = have_warm_[level] != 0
                                    ? solver_.SolveWarm(level_, warm_[level], &result_)
                                    : solver_.Solve(level_, &result_);
    iterations_ += result_.iterations;
    if (status != qp::QpStatus::kOptimal || !result_.x.allFinite()) {
      have_warm_[level] = 0;
      if (j == 0)
        first_status = status == qp::QpStatus::kOptimal ? qp::QpStatus::kNumericalError : status;
      break;
    }
    warm_[level].rows = result_.active.rows;
    warm_[level].bounds = result_.active.bounds;
    have_warm_[level] = 1;
    x_.noalias() += Z_ * result_.x;
    active_ = result_.active.size();
    ++levels_solved_;
    if (regularization) break;
    // The next level keeps this one's optimum: append its rows, normalized, to the stack.
    const int row = task_rows[j];
    const int m = task_rows[j + 1] - row;
    for (int r = 0; r < m; ++r) {
      const double norm = Aj_.row(r).norm();
      if (!(norm > 0.0) || !std::isfinite(norm)) continue;
      stacked_.row(stacked_rows++) = Aj_.row(r) / norm;
    }
    free = UpdateNullSpace(stacked_rows);
    free_[level + 1] = free;
  }
  solver_.set_settings(settings_);
  return levels_solved_ == 0 && first_status == qp::QpStatus::kOptimal ? qp::QpStatus::kTimeLimit
                                                                       : first_status;
}

}  // namespace wbc
