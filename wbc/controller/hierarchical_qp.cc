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

// A level in k variables: no equality, the base rows and the torque bounds as m + na rows.
qp::QpDimensions LevelDims(const qp::QpDimensions& base, int k) {
  return qp::QpDimensions{k, 0, base.num_ineq + base.num_vars};
}

}  // namespace

HierarchicalQp::HierarchicalQp(const qp::QpDimensions& base, int max_levels,
                               const qp::ActiveSetSettings& settings)
    : na_(base.num_vars),
      m_(base.num_ineq),
      settings_(settings),
      warm_(static_cast<std::size_t>(max_levels + 1),
            qp::ActiveSet(LevelDims(base, base.num_vars))),
      have_warm_(static_cast<std::size_t>(max_levels + 1), 0),
      free_(static_cast<std::size_t>(max_levels + 2), 0),
      x_(Eigen::VectorXd::Zero(base.num_vars)),
      cx_(Eigen::VectorXd::Zero(base.num_ineq + base.num_vars)),
      dx_(Eigen::VectorXd::Zero(base.num_vars)),
      adx_(Eigen::VectorXd::Zero(base.num_ineq)),
      Z_(base.num_vars, base.num_vars),
      Z_next_(base.num_vars, base.num_vars),
      Yn_T_(base.num_vars, kMaxTaskDim),
      row_scale_(kMaxTaskDim),
      qr_(base.num_vars, kMaxTaskDim),
      Q_(base.num_vars, base.num_vars),
      llt_(base.num_vars),
      stacked_(kMaxStackDim, base.num_vars),
      stacked_T_(base.num_vars, kMaxStackDim),
      stacked_qr_(base.num_vars, kMaxStackDim) {
  WBC_DEMAND(base.num_eq == 0 && base.num_vars > 0 && base.num_vars <= kMaxActuated);
  WBC_DEMAND(max_levels >= 1);
  stacked_qr_.setThreshold(kRankTolerance);
  for (int k = 1; k <= na_; ++k) {
    const qp::QpDimensions dims = LevelDims(base, k);
    level_.emplace_back(dims);
    level_.back().lb.setConstant(-qp::kInf);
    level_.back().ub.setConstant(qp::kInf);
    solver_.push_back(std::make_unique<qp::ActiveSetSolver>(dims, settings));
    result_.emplace_back(dims);
    guess_.emplace_back(dims);
  }
}

void HierarchicalQp::Reset() noexcept { std::fill(have_warm_.begin(), have_warm_.end(), 0); }

double HierarchicalQp::Now() const noexcept {
  return settings_.clock != nullptr ? settings_.clock() : SteadySeconds();
}

int HierarchicalQp::NestBasis(int rows) noexcept {
  const int k = static_cast<int>(Z_.cols());
  // The level's unit rows within the basis: (Aj Z) / ||Aj row||, transposed (k x rows).
  Yn_T_.resize(k, rows);
  for (int r = 0; r < rows; ++r) Yn_T_.col(r) = row_scale_(r) * Y_.row(r).transpose();
  qr_.compute(Yn_T_);
  // Column pivoting orders the pivots by decreasing magnitude; the rows have unit length, so a
  // pivot is compared with kRankTolerance itself (the reference form's largest pivot is 1).
  const int pivots = std::min(k, rows);
  int rank = 0;
  while (rank < pivots && std::abs(qr_.matrixQR()(rank, rank)) > kRankTolerance) ++rank;
  if (rank == 0) return k;
  const int next = k - rank;
  // Yn' P = Q R: the last k - rank columns of Q span the null space of the level's rows, so the
  // last columns of Z Q (the reflectors applied to Z, no Q formed) are the next basis.
  Z_.applyOnTheRight(qr_.householderQ());
  Z_next_ = Z_.rightCols(next);
  Z_ = Z_next_;
  return next;
}

int HierarchicalQp::ReferenceBasis(int rows) noexcept {
  const int n = na_;
  int rank = 0;
  if (rows == 0) {
    Z_.setIdentity(n, n);
  } else {
    stacked_T_.resize(n, rows);
    stacked_T_ = stacked_.topRows(rows).transpose();
    stacked_qr_.compute(stacked_T_);
    rank = static_cast<int>(stacked_qr_.rank());
    // stacked' P = Q R: the first `rank` columns of Q span the rows' space, the rest its
    // orthogonal complement, the null space of the stacked rows.
    Q_ = stacked_qr_.householderQ();
    Z_ = Q_;
    Z_.leftCols(rank).setZero();
  }
  return n - rank;
}

void HierarchicalQp::KeepLevelRows(int rows, int* stacked_rows) noexcept {
  // The next level keeps this one's optimum: its rows, normalized, leave the basis.
  for (int r = 0; r < rows; ++r) {
    const double norm = Aj_.row(r).norm();
    const bool usable = norm > 0.0 && std::isfinite(norm);
    row_scale_(r) = usable ? 1.0 / norm : 0.0;
    if (reference_form_ && usable) stacked_.row((*stacked_rows)++) = Aj_.row(r) / norm;
  }
}

bool HierarchicalQp::UnconstrainedStep(const qp::QpProblem& problem,
                                       const qp::QpProblem& level) noexcept {
  // u = -H^-1 g, the level's minimum without constraints. When x* + Z u violates no base row
  // and no torque bound by more than the solver's feasibility tolerance (its test, on the
  // level's shifted rows) it is the level's optimum, as the solver's own fast path would find
  // it (docs/qp.md, "The unconstrained fast path"), but without forming the level's rows A Z.
  llt_.compute(level.H);
  if (llt_.info() != Eigen::Success) return false;
  u_.noalias() = llt_.solve(level.g);
  dx_.noalias() = -(Z_ * u_);
  if (!dx_.allFinite()) return false;
  adx_.noalias() = problem.A * dx_;
  const double tol = settings_.feasibility_tol;
  const auto inside = [tol](double v, double lo, double hi) {
    return !(v - lo < -tol * (1.0 + std::abs(lo))) && !(hi - v < -tol * (1.0 + std::abs(hi)));
  };
  for (int i = 0; i < m_; ++i) {
    if (!inside(adx_(i), level.lA(i), level.uA(i))) return false;
  }
  for (int i = 0; i < na_; ++i) {
    if (!inside(dx_(i), level.lA(m_ + i), level.uA(m_ + i))) return false;
  }
  x_ += dx_;
  return true;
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
  int free = n;
  if (reference_form_) {
    ReferenceBasis(0);
  } else {
    Z_.setIdentity(n, n);
  }
  free_[0] = free;
  int stacked_rows = 0;
  qp::QpStatus first_status = qp::QpStatus::kOptimal;
  // Levels 0 .. K-1 are the tasks; level K is the regularization min ||x||^2.
  for (int j = 0; j <= num_tasks && free > 0; ++j) {
    const bool regularization = j == num_tasks;
    // The level's QP in k variables u (the reference form pads to na with zero columns).
    const int k = static_cast<int>(Z_.cols());
    qp::QpProblem& level = level_[static_cast<std::size_t>(k - 1)];
    // The level's cost in u (x = x* + Z u):
    //   1/2 u' (Y'Y + reg I) u + (Y' e + reg Z' x*)' u,  Y = Aj Z, e = Aj x* + rj
    // with Aj = W^1/2 A_j' D [task units / (N m)-scaled], rj = W^1/2 (B_j - xdd*_j); for the
    // regularization level only reg ||x||^2 (divided by reg: I and Z' x*).
    int m = 0;
    if (regularization) {
      level.H.setIdentity();
      level.g.noalias() = Z_.transpose() * x_;
    } else {
      const int row = task_rows[j];
      m = task_rows[j + 1] - row;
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
      level.H.noalias() = Y_.transpose() * Y_;
      level.H.diagonal().array() += reg;
      // Y'Y is symmetric in exact arithmetic only; the solver checks symmetry.
      for (int c = 0; c < k; ++c) {
        for (int r = c + 1; r < k; ++r) level.H(r, c) = level.H(c, r);
      }
      level.g.noalias() = Y_.transpose() * e_;
      level.g.noalias() += reg * (Z_.transpose() * x_);
    }
    // The constraints at x* + Z u: the base rows [A; I] shifted by their value at x*.
    cx_.head(m_).noalias() = problem.A * x_;
    cx_.tail(n) = x_;
    level.lA.head(m_) = problem.lA - cx_.head(m_);
    level.uA.head(m_) = problem.uA - cx_.head(m_);
    level.lA.tail(n) = problem.lb - x_;
    level.uA.tail(n) = problem.ub - x_;
    // The budget is the hierarchy's: each level gets what the levels above it left.
    qp::ActiveSetSettings s = settings_;
    if (std::isfinite(settings_.max_time_s)) {
      s.max_time_s = settings_.max_time_s - (Now() - start);
      if (s.max_time_s <= 0.0) break;
    }
    const auto lvl = static_cast<std::size_t>(j);
    if (!reference_form_ && UnconstrainedStep(problem, level)) {
      warm_[lvl].Clear();  // what the solver reports at its unconstrained optimum
      active_ = 0;
    } else {
      level.A.topRows(m_).noalias() = problem.A * Z_;
      level.A.bottomRows(n) = Z_;
      const auto size = static_cast<std::size_t>(k - 1);
      qp::ActiveSetSolver& solver = *solver_[size];
      qp::QpResult& result = result_[size];
      solver.set_settings(s);
      qp::QpStatus status;
      if (have_warm_[lvl] != 0) {
        qp::ActiveSet& guess = guess_[size];
        std::copy(warm_[lvl].rows.begin(), warm_[lvl].rows.end(), guess.rows.begin());
        status = solver.SolveWarm(level, guess, &result);
      } else {
        status = solver.Solve(level, &result);
      }
      solver.set_settings(settings_);
      iterations_ += result.iterations;
      if (status != qp::QpStatus::kOptimal || !result.x.allFinite()) {
        have_warm_[lvl] = 0;
        if (j == 0)
          first_status = status == qp::QpStatus::kOptimal ? qp::QpStatus::kNumericalError : status;
        break;
      }
      std::copy(result.active.rows.begin(), result.active.rows.end(), warm_[lvl].rows.begin());
      x_.noalias() += Z_ * result.x;
      active_ = result.active.size();
    }
    have_warm_[lvl] = 1;
    ++levels_solved_;
    if (regularization) break;
    KeepLevelRows(m, &stacked_rows);
    free = reference_form_ ? ReferenceBasis(stacked_rows) : NestBasis(m);
    free_[lvl + 1] = free;
  }
  return levels_solved_ == 0 && first_status == qp::QpStatus::kOptimal ? qp::QpStatus::kTimeLimit
                                                                       : first_status;
}

}  // namespace wbc
