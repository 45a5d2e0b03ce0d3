#include "wbc/qp/active_set_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>

namespace wbc::qp {
namespace {

// Cholesky pivots below this fraction of max|H_jj| mean H is not (numerically) positive definite.
constexpr double kPdTol = 1e-12;
// A redundant equality (skipped as linearly dependent) must hold to this relative accuracy,
// otherwise the equalities are inconsistent and the problem is infeasible.
constexpr double kEqConsistencyTol = 1e-9;

double SteadySeconds() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

ActiveSetSolver::ActiveSetSolver(const QpDimensions& dims, const ActiveSetSettings& settings)
    : dims_(dims),
      settings_(settings),
      num_constraints_(dims.num_eq + 2 * dims.num_ineq + 2 * dims.num_vars),
      b_(num_constraints_),
      row_norm_(dims.num_ineq),
      chol_(dims.num_vars, dims.num_vars),
      j_(dims.num_vars, dims.num_vars),
      r_(dims.num_vars, dims.num_vars),
      x_unc_(dims.num_vars),
      x_(dims.num_vars),
      ax_(dims.num_ineq),
      np_(dims.num_vars),
      d_(dims.num_vars),
      z_(dims.num_vars),
      rr_(dims.num_vars),
      w_(dims.num_vars),
      u_(dims.num_vars),
      working_(dims.num_vars),
      skipped_eq_(dims.num_eq),
      in_working_(static_cast<std::size_t>(num_constraints_), false) {}

QpStatus ActiveSetSolver::Solve(const QpProblem& problem, QpResult* result) noexcept {
  return SolveImpl(problem, nullptr, result);
}

QpStatus ActiveSetSolver::SolveWarm(const QpProblem& problem, const ActiveSet& guess,
                                    QpResult* result) noexcept {
  return SolveImpl(problem, &guess, result);
}

double ActiveSetSolver::Now() const noexcept {
  return settings_.clock != nullptr ? settings_.clock() : SteadySeconds();
}

QpStatus ActiveSetSolver::SolveImpl(const QpProblem& problem, const ActiveSet* guess,
                                    QpResult* result) noexcept {
  if (result == nullptr) return QpStatus::kInvalidInput;
  const double start = Now();
  const QpDimensions d = dims_;
  const bool result_sized = result->x.size() == d.num_vars && result->y_eq.size() == d.num_eq &&
                            result->z_ineq.size() == d.num_ineq &&
                            result->z_bounds.size() == d.num_vars &&
                            result->active.rows.size() == static_cast<std::size_t>(d.num_ineq) &&
                            result->active.bounds.size() == static_cast<std::size_t>(d.num_vars);
  QpInputError error = CheckProblem(problem, dims_);
  if (error == QpInputError::kNone && guess != nullptr &&
      (guess->rows.size() != static_cast<std::size_t>(d.num_ineq) ||
       guess->bounds.size() != static_cast<std::size_t>(d.num_vars))) {
    error = QpInputError::kSizeMismatch;
  }
  if (!result_sized) error = QpInputError::kSizeMismatch;
  if (error == QpInputError::kNone && !Factorize(problem)) {
    error = QpInputError::kNotPositiveDefinite;
  }
  QpStatus status = QpStatus::kInvalidInput;
  iterations_ = 0;
  if (error == QpInputError::kNone) {
    LoadConstraints(problem);
    status = Run(guess, start);
    if (status != QpStatus::kNumericalError && !x_.allFinite()) status = QpStatus::kNumericalError;
    WriteResult(problem, result);
  } else if (result_sized) {
    result->x.setZero();
    result->y_eq.setZero();
    result->z_ineq.setZero();
    result->z_bounds.setZero();
    result->active.Clear();
    result->objective = 0.0;
  }
  result->status = status;
  result->input_error = error;
  result->iterations = iterations_;
  result->solve_time_s = Now() - start;
  return status;
}

bool ActiveSetSolver::Factorize(const QpProblem& problem) noexcept {
  // Cholesky H = L L' on the lower triangle, then the unconstrained minimum x_unc = -H^-1 g by
  // two triangular solves (L y = -g, L' x_unc = y). J = L^-T is formed separately (FormJ): the
  // fast path does not need it.
  const int n = dims_.num_vars;
  const Eigen::MatrixXd& h = problem.H;
  double max_diag = 0.0;
  for (int j = 0; j < n; ++j) max_diag = std::max(max_diag, std::abs(h(j, j)));
  const double pivot_tol = kPdTol * std::max(max_diag, 1e-300);
  // Cholesky in place (Eigen's unblocked LLT on a Ref: vectorized, no allocation). Eigen does
  // not report a tiny pivot, so the pivots are checked against kPdTol afterwards.
  chol_ = h;
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(chol_);
  if (llt.info() != Eigen::Success) return false;
  for (int j = 0; j < n; ++j) {
    if (!(chol_(j, j) * chol_(j, j) > pivot_tol)) return false;
  }
  x_unc_ = -problem.g;
  chol_.triangularView<Eigen::Lower>().solveInPlace(x_unc_);
  chol_.triangularView<Eigen::Lower>().transpose().solveInPlace(x_unc_);
  return x_unc_.allFinite();
}

void ActiveSetSolver::FormJ() noexcept {
  // J = L^-T (the starting J of Goldfarb-Idnani, for which J' H J = I): solve L' J = I.
  j_.setIdentity();
  chol_.triangularView<Eigen::Lower>().transpose().solveInPlace(j_);
}

bool ActiveSetSolver::StartsEmpty(const ActiveSet* guess) const noexcept {
  // The working set starts empty when there is no equality and the guess (if any) names no
  // finite side: AddWarmConstraints skips infinite sides.
  if (dims_.num_eq > 0) return false;
  if (guess == nullptr) return true;
  const int m = dims_.num_ineq;
  for (int i = 0; i < m; ++i) {
    const ActiveSide side = guess->rows[static_cast<std::size_t>(i)];
    if (side == ActiveSide::kLower && b_(2 * i) != -kInf) return false;
    if (side == ActiveSide::kUpper && b_(2 * i + 1) != -kInf) return false;
  }
  for (int j = 0; j < dims_.num_vars; ++j) {
    const ActiveSide side = guess->bounds[static_cast<std::size_t>(j)];
    if (side == ActiveSide::kLower && b_(2 * m + 2 * j) != -kInf) return false;
    if (side == ActiveSide::kUpper && b_(2 * m + 2 * j + 1) != -kInf) return false;
  }
  return true;
}

void ActiveSetSolver::LoadConstraints(const QpProblem& p) noexcept {
  // One-sided constraints n_k' x >= b_k, numbered: equalities [0, meq); row i lower at
  // meq + 2i (n = a_i, b = lA_i) and upper at meq + 2i + 1 (n = -a_i, b = -uA_i); bound j lower
  // at meq + 2m + 2j (n = e_j) and upper at meq + 2m + 2j + 1 (n = -e_j). An infinite side has
  // b = -inf and is never violated.
  const int meq = dims_.num_eq;
  const int m = dims_.num_ineq;
  const int n = dims_.num_vars;
  problem_ = &p;
  for (int e = 0; e < meq; ++e) b_(e) = p.beq(e);
  row_norm_.setZero();
  for (int j = 0; j < n; ++j) row_norm_ += p.A.col(j).cwiseAbs2();
  for (int i = 0; i < m; ++i) {
    b_(meq + 2 * i) = p.lA(i);
    b_(meq + 2 * i + 1) = -p.uA(i);
    row_norm_(i) = std::sqrt(row_norm_(i));
  }
  for (int j = 0; j < n; ++j) {
    b_(meq + 2 * m + 2 * j) = p.lb(j);
    b_(meq + 2 * m + 2 * j + 1) = -p.ub(j);
  }
}

void ActiveSetSolver::LoadNormal(int id) noexcept {
  const int meq = dims_.num_eq;
  const int rows_end = meq + 2 * dims_.num_ineq;
  if (id < meq) {
    np_ = problem_->Aeq.row(id).transpose();
  } else if (id < rows_end) {
    const int i = (id - meq) / 2;
    if ((id - meq) % 2 == 0) {
      np_ = problem_->A.row(i).transpose();
    } else {
      np_ = -problem_->A.row(i).transpose();
    }
  } else {
    const int j = (id - rows_end) / 2;
    np_.setZero();
    np_(j) = ((id - rows_end) % 2 == 0) ? 1.0 : -1.0;
  }
}

double ActiveSetSolver::Slack(int id) const noexcept {
  const int meq = dims_.num_eq;
  const int rows_end = meq + 2 * dims_.num_ineq;
  if (id < meq) return problem_->Aeq.row(id).dot(x_.transpose()) - b_(id);
  if (id < rows_end) {
    const double v = problem_->A.row((id - meq) / 2).dot(x_.transpose());
    return ((id - meq) % 2 == 0 ? v : -v) - b_(id);
  }
  const double v = x_((id - rows_end) / 2);
  return ((id - rows_end) % 2 == 0 ? v : -v) - b_(id);
}

void ActiveSetSolver::ComputeStepVectors() noexcept {
  // d = J' n_p; z = J2 d2 is the primal step direction and r = R^-1 d1 the change of the
  // working-set multipliers per unit of the new one (Goldfarb-Idnani, eq. 4.9-4.10).
  const int n = dims_.num_vars;
  d_.noalias() = j_.transpose() * np_;
  const int free = n - q_;
  if (free > 0) {
    z_.noalias() = j_.rightCols(free) * d_.tail(free);
  } else {
    z_.setZero();
  }
  for (int i = q_ - 1; i >= 0; --i) {
    double s = d_(i);
    for (int k = i + 1; k < q_; ++k) s -= r_(i, k) * rr_(k);
    rr_(i) = s / r_(i, i);
  }
}

bool ActiveSetSolver::Dependent() const noexcept {
  const int free = dims_.num_vars - q_;
  const double tail = free > 0 ? d_.tail(free).norm() : 0.0;
  return tail <= settings_.dependence_tol * d_.norm();
}

void ActiveSetSolver::AddToWorkingSet(int id) noexcept {
  // Givens rotations that zero d(q+1..n-1) into d(q), applied to the columns of J, then d(0..q)
  // becomes the new last column of R (Goldfarb-Idnani, Section 4, "adding a constraint").
  const int n = dims_.num_vars;
  for (int j = n - 1; j >= q_ + 1; --j) {
    double cc = d_(j - 1);
    double ss = d_(j);
    const double h = std::sqrt(cc * cc + ss * ss);  // No overflow at QP scales; hypot is slow.
    if (h == 0.0) continue;
    d_(j) = 0.0;
    ss /= h;
    cc /= h;
    if (cc < 0.0) {
      cc = -cc;
      ss = -ss;
      d_(j - 1) = -h;
    } else {
      d_(j - 1) = h;
    }
    RotateColumns(j - 1, j, cc, ss);
  }
  for (int i = 0; i <= q_; ++i) r_(i, q_) = d_(i);
  working_(q_) = id;
  in_working_[static_cast<std::size_t>(id)] = true;
  ++q_;
}

void ActiveSetSolver::DropFromWorkingSet(int position) noexcept {
  // Remove column `position` of R; the Hessenberg part is re-triangularized by Givens rotations
  // on rows of R and the matching columns of J (Goldfarb-Idnani, Section 4, "dropping").
  in_working_[static_cast<std::size_t>(working_(position))] = false;
  for (int i = position; i < q_ - 1; ++i) {
    working_(i) = working_(i + 1);
    u_(i) = u_(i + 1);
    for (int k = 0; k <= i + 1; ++k) r_(k, i) = r_(k, i + 1);
  }
  for (int k = 0; k < q_; ++k) r_(k, q_ - 1) = 0.0;
  --q_;
  for (int j = position; j < q_; ++j) {
    double cc = r_(j, j);
    double ss = r_(j + 1, j);
    const double h = std::sqrt(cc * cc + ss * ss);  // No overflow at QP scales; hypot is slow.
    if (h == 0.0) continue;
    cc /= h;
    ss /= h;
    r_(j + 1, j) = 0.0;
    if (cc < 0.0) {
      r_(j, j) = -h;
      cc = -cc;
      ss = -ss;
    } else {
      r_(j, j) = h;
    }
    const double xny = ss / (1.0 + cc);
    for (int k = j + 1; k < q_; ++k) {
      const double t1 = r_(j, k);
      const double t2 = r_(j + 1, k);
      r_(j, k) = t1 * cc + t2 * ss;
      r_(j + 1, k) = xny * (t1 + r_(j, k)) - t2;
    }
    RotateColumns(j, j + 1, cc, ss);
  }
}

void ActiveSetSolver::RotateColumns(int a, int b, double c, double s) noexcept {
  // (J_a, J_b) <- (c J_a + s J_b, s J_a - c J_b): the Givens reflection of Goldfarb-Idnani,
  // written as Eigen column expressions so that it is vectorized.
  w_ = j_.col(a);
  j_.col(a) = c * j_.col(a) + s * j_.col(b);
  j_.col(b) = s * w_ - c * j_.col(b);
}

bool ActiveSetSolver::AddWarmConstraints(const ActiveSet& guess) noexcept {
  // The guessed constraints enter the factorization without a step; SolveOnWorkingSet then
  // gives the point and multipliers. Infinite sides and dependent normals are skipped.
  const int meq = dims_.num_eq;
  const int m = dims_.num_ineq;
  const int n = dims_.num_vars;
  const auto add = [this](int id) {
    if (q_ >= dims_.num_vars || b_(id) == -kInf || in_working_[static_cast<std::size_t>(id)]) {
      return;
    }
    LoadNormal(id);
    d_.noalias() = j_.transpose() * np_;
    if (!Dependent()) AddToWorkingSet(id);
  };
  for (int i = 0; i < m; ++i) {
    const ActiveSide side = guess.rows[static_cast<std::size_t>(i)];
    if (side == ActiveSide::kLower) add(meq + 2 * i);
    if (side == ActiveSide::kUpper) add(meq + 2 * i + 1);
  }
  for (int j = 0; j < n; ++j) {
    const ActiveSide side = guess.bounds[static_cast<std::size_t>(j)];
    if (side == ActiveSide::kLower) add(meq + 2 * m + 2 * j);
    if (side == ActiveSide::kUpper) add(meq + 2 * m + 2 * j + 1);
  }
  return q_ > num_eq_active_;
}

void ActiveSetSolver::SolveOnWorkingSet() noexcept {
  // Minimizer of the QP with the working set as equalities N' x = b: with J' N = [R; 0],
  //   w = R^-T (b - N' x_unc),  x = x_unc + J1 w,  u = R^-1 w   (so H x + g = N u).
  for (int i = 0; i < q_; ++i) {
    const int id = working_(i);
    LoadNormal(id);
    double s = b_(id) - np_.dot(x_unc_);
    for (int k = 0; k < i; ++k) s -= r_(k, i) * w_(k);
    w_(i) = s / r_(i, i);
  }
  x_ = x_unc_;
  if (q_ > 0) x_.noalias() += j_.leftCols(q_) * w_.head(q_);
  for (int i = q_ - 1; i >= 0; --i) {
    double s = w_(i);
    for (int k = i + 1; k < q_; ++k) s -= r_(i, k) * u_(k);
    u_(i) = s / r_(i, i);
  }
}

bool ActiveSetSolver::DropNegativeMultiplier() noexcept {
  int worst = -1;
  double worst_u = 0.0;
  for (int i = num_eq_active_; i < q_; ++i) {
    if (u_(i) < worst_u) {
      worst_u = u_(i);
      worst = i;
    }
  }
  if (worst < 0) return false;
  DropFromWorkingSet(worst);
  return true;
}

bool ActiveSetSolver::EqualitiesConsistent() const noexcept {
  for (int k = 0; k < num_skipped_eq_; ++k) {
    const int e = skipped_eq_(k);
    if (std::abs(Slack(e)) > kEqConsistencyTol * (1.0 + std::abs(b_(e)))) return false;
  }
  return true;
}

int ActiveSetSolver::MostViolated() noexcept {
  // The most violated constraint by distance s / ||n|| (scale invariant), among those violated
  // by more than feasibility_tol (1 + |b|); -1 if none.
  const int meq = dims_.num_eq;
  const int m = dims_.num_ineq;
  const int n = dims_.num_vars;
  const double tol = settings_.feasibility_tol;
  ax_.noalias() = problem_->A * x_;
  int best = -1;
  double best_score = 0.0;
  const auto consider = [&](int id, double value, double norm) {
    const double b = b_(id);
    const double s = value - b;
    if (s < -tol * (1.0 + std::abs(b)) && !in_working_[static_cast<std::size_t>(id)]) {
      const double score = norm > 0.0 ? s / norm : -kInf;
      if (best < 0 || score < best_score) {
        best = id;
        best_score = score;
      }
    }
  };
  for (int i = 0; i < m; ++i) {
    consider(meq + 2 * i, ax_(i), row_norm_(i));
    consider(meq + 2 * i + 1, -ax_(i), row_norm_(i));
  }
  const int bounds = meq + 2 * m;
  for (int j = 0; j < n; ++j) {
    consider(bounds + 2 * j, x_(j), 1.0);
    consider(bounds + 2 * j + 1, -x_(j), 1.0);
  }
  return best;
}

QpStatus ActiveSetSolver::Run(const ActiveSet* guess, double start) noexcept {
  // The budget counts from the start of the solve: factorization and warm start included.
  const int meq = dims_.num_eq;
  const bool timed = std::isfinite(settings_.max_time_s);
  const auto out_of_time = [&]() { return timed && Now() - start > settings_.max_time_s; };

  q_ = 0;
  num_eq_active_ = 0;
  num_skipped_eq_ = 0;
  std::fill(in_working_.begin(), in_working_.end(), false);
  x_ = x_unc_;
  // The fast path: with an empty starting working set the dual method starts at x_unc, and
  // x_unc is the optimum (all multipliers 0) when it violates no row and no bound; J = L^-T
  // (about 40 % of a solve that finishes there) is then never needed. Otherwise the violated
  // constraint found here is the first one the dual method adds.
  int first_violated = -1;
  if (settings_.unconstrained_fast_path && StartsEmpty(guess)) {
    first_violated = MostViolated();
    if (first_violated < 0) return QpStatus::kOptimal;
  }
  FormJ();
  // Equalities first; a linearly dependent one is skipped and checked for consistency below.
  for (int e = 0; e < meq; ++e) {
    LoadNormal(e);
    d_.noalias() = j_.transpose() * np_;
    if (Dependent()) {
      skipped_eq_(num_skipped_eq_++) = e;
    } else {
      AddToWorkingSet(e);
    }
  }
  num_eq_active_ = q_;
  // Warm start: enter the guess, then drop constraints with negative multipliers one at a time
  // until the working set is dual feasible, the starting condition of the dual method.
  if (guess != nullptr) AddWarmConstraints(*guess);
  SolveOnWorkingSet();
  while (DropNegativeMultiplier()) {
    ++iterations_;
    if (iterations_ >= settings_.max_iterations) return QpStatus::kIterationLimit;
    if (out_of_time()) return QpStatus::kTimeLimit;
    SolveOnWorkingSet();
  }
  if (!EqualitiesConsistent()) return QpStatus::kInfeasible;

  // The dual method (Goldfarb-Idnani, Section 3, steps 1-3).
  for (;;) {
    // After the fast path the working set is still empty and x = x_unc: its scan stands.
    const int p = first_violated >= 0 ? first_violated : MostViolated();
    first_violated = -1;
    if (p < 0) return QpStatus::kOptimal;
    if (iterations_ >= settings_.max_iterations) return QpStatus::kIterationLimit;
    if (out_of_time()) return QpStatus::kTimeLimit;
    LoadNormal(p);
    double s = np_.dot(x_) - b_(p);
    double u_p = 0.0;
    for (;;) {
      ++iterations_;
      ComputeStepVectors();
      // Partial step: the largest t keeping the working inequalities' multipliers >= 0.
      double t1 = kInf;
      int drop = -1;
      for (int k = num_eq_active_; k < q_; ++k) {
        if (rr_(k) > 0.0) {
          const double ratio = u_(k) / rr_(k);
          if (ratio < t1) {
            t1 = ratio;
            drop = k;
          }
        }
      }
      // Full step: the t that makes constraint p active (infinite when z = 0).
      double t2 = kInf;
      if (!Dependent()) {
        // z' n = d2' J2' n = ||d2||^2, the same in exact arithmetic as z_.dot(np_); formed from
        // d2 it cannot lose its sign to round-off when H is ill-conditioned (J = L^-T Q large),
        // which turned a full step into a spurious kInfeasible (docs/qp.md, "Guarantees").
        const int free = dims_.num_vars - q_;
        const double zn = d_.tail(free).squaredNorm();
        if (zn > 0.0) t2 = -s / zn;
      }
      const double t = std::min(t1, t2);
      if (std::isnan(t)) return QpStatus::kNumericalError;
      // No step in either space: n_p is a non-positive combination of the working normals while
      // p is violated, so no point satisfies them all (Farkas).
      if (t == kInf) return QpStatus::kInfeasible;
      for (int k = 0; k < q_; ++k) u_(k) -= t * rr_(k);
      u_p += t;
      if (t2 == kInf) {
        DropFromWorkingSet(drop);  // Step in dual space only.
      } else {
        x_.noalias() += t * z_;
        if (t2 <= t1) {
          AddToWorkingSet(p);
          u_(q_ - 1) = u_p;
          break;
        }
        DropFromWorkingSet(drop);
        s = np_.dot(x_) - b_(p);
      }
      if (iterations_ >= settings_.max_iterations) return QpStatus::kIterationLimit;
      if (out_of_time()) return QpStatus::kTimeLimit;
    }
  }
}

void ActiveSetSolver::WriteResult(const QpProblem& problem, QpResult* result) noexcept {
  // Convert working-set multipliers (n_k' x >= b_k, H x + g = sum u_k n_k) to the convention of
  // QpResult (H x + g + Aeq' y + A' z + z_b = 0): a lower side gives -u, an upper side +u.
  const int meq = dims_.num_eq;
  const int m = dims_.num_ineq;
  result->x = x_;
  result->y_eq.setZero();
  result->z_ineq.setZero();
  result->z_bounds.setZero();
  result->active.Clear();
  for (int k = 0; k < q_; ++k) {
    const int id = working_(k);
    const double u = u_(k);
    if (id < meq) {
      result->y_eq(id) = -u;
    } else if (id < meq + 2 * m) {
      const int i = (id - meq) / 2;
      const bool lower = (id - meq) % 2 == 0;
      result->z_ineq(i) = lower ? -u : u;
      result->active.rows[static_cast<std::size_t>(i)] =
          lower ? ActiveSide::kLower : ActiveSide::kUpper;
    } else {
      const int j = (id - meq - 2 * m) / 2;
      const bool lower = (id - meq - 2 * m) % 2 == 0;
      result->z_bounds(j) = lower ? -u : u;
      result->active.bounds[static_cast<std::size_t>(j)] =
          lower ? ActiveSide::kLower : ActiveSide::kUpper;
    }
  }
  w_.noalias() = problem.H * x_;
  result->objective = 0.5 * x_.dot(w_) + problem.g.dot(x_);
}

}  // namespace wbc::qp
