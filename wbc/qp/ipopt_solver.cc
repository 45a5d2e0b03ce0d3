#include "wbc/qp/ipopt_solver.h"

// Ipopt 3.11's headers are not -Wextra clean; they are also SYSTEM through the imported target.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#pragma GCC diagnostic pop

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>

#include <Eigen/Cholesky>

namespace wbc::qp {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt treats |bound| >= nlp_upper_bound_inf (1e19 by default) as infinite.
constexpr Number kIpoptInf = 1e20;
// A constraint is reported active when its slack is below this (relative to 1 + |bound|) and
// its multiplier is not negligible.
constexpr double kActiveSlackTol = 1e-7;
constexpr double kActiveMultiplierTol = 1e-9;

Number ToIpopt(double bound) { return std::clamp(bound, -kIpoptInf, kIpoptInf); }

// The QP as an NLP: variables x, constraints g(x) = [Aeq; A] x with g_l = [beq; lA],
// g_u = [beq; uA]. Hessian and Jacobian are dense and constant.
class QpTnlp final : public Ipopt::TNLP {
 public:
  QpTnlp(const QpProblem& problem, QpResult* result) : p_(problem), result_(result) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(p_.g.size());
    m = static_cast<Index>(p_.beq.size() + p_.lA.size());
    nnz_jac_g = n * m;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index j = 0; j < n; ++j) {
      x_l[j] = ToIpopt(p_.lb(j));
      x_u[j] = ToIpopt(p_.ub(j));
    }
    const Index meq = static_cast<Index>(p_.beq.size());
    for (Index i = 0; i < meq; ++i) g_l[i] = g_u[i] = p_.beq(i);
    for (Index i = meq; i < m; ++i) {
      g_l[i] = ToIpopt(p_.lA(i - meq));
      g_u[i] = ToIpopt(p_.uA(i - meq));
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;
    if (init_x) {
      for (Index j = 0; j < n; ++j) x[j] = 0.0;
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    obj_value = 0.5 * xv.dot(p_.H * xv) + p_.g.dot(xv);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = p_.H * xv + p_.g;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    const Index meq = static_cast<Index>(p_.beq.size());
    Eigen::Map<Eigen::VectorXd> gv(g, m);
    gv.head(meq) = p_.Aeq * xv;
    gv.tail(m - meq) = p_.A * xv;
    return true;
  }

  bool eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* i_row, Index* j_col,
                  Number* values) override {
    const Index meq = static_cast<Index>(p_.beq.size());
    Index k = 0;
    for (Index i = 0; i < m; ++i) {
      for (Index j = 0; j < n; ++j, ++k) {
        if (values == nullptr) {
          i_row[k] = i;
          j_col[k] = j;
        } else {
          values[k] = i < meq ? p_.Aeq(i, j) : p_.A(i - meq, j);
        }
      }
    }
    return true;
  }

  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* i_row, Index* j_col, Number* values) override {
    Index k = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index j = 0; j <= i; ++j, ++k) {
        if (values == nullptr) {
          i_row[k] = i;
          j_col[k] = j;
        } else {
          values[k] = obj_factor * p_.H(i, j);
        }
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l,
                         const Number* z_u, Index m, const Number* g, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    // Ipopt's Lagrangian is f + g(x)' lambda - x' z_L + x' z_U: the same signs as QpResult.
    const Index meq = static_cast<Index>(p_.beq.size());
    result_->x = Eigen::Map<const Eigen::VectorXd>(x, n);
    result_->y_eq = Eigen::Map<const Eigen::VectorXd>(lambda, meq);
    result_->z_ineq = Eigen::Map<const Eigen::VectorXd>(lambda + meq, m - meq);
    for (Index j = 0; j < n; ++j) result_->z_bounds(j) = z_u[j] - z_l[j];
    result_->objective = obj_value;
    const auto side = [](double v, double l, double u, double z) {
      if (z > kActiveMultiplierTol && u - v <= kActiveSlackTol * (1.0 + std::abs(u))) {
        return ActiveSide::kUpper;
      }
      if (z < -kActiveMultiplierTol && v - l <= kActiveSlackTol * (1.0 + std::abs(l))) {
        return ActiveSide::kLower;
      }
      return ActiveSide::kInactive;
    };
    for (Index i = meq; i < m; ++i) {
      result_->active.rows[static_cast<std::size_t>(i - meq)] =
          side(g[i], p_.lA(i - meq), p_.uA(i - meq), lambda[i]);
    }
    for (Index j = 0; j < n; ++j) {
      result_->active.bounds[static_cast<std::size_t>(j)] =
          side(x[j], p_.lb(j), p_.ub(j), result_->z_bounds(j));
    }
  }

 private:
  const QpProblem& p_;
  QpResult* result_;
};

QpStatus FromIpopt(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      return QpStatus::kOptimal;
    case Ipopt::Infeasible_Problem_Detected:
      return QpStatus::kInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
      return QpStatus::kIterationLimit;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return QpStatus::kTimeLimit;
    default:
      return QpStatus::kNumericalError;
  }
}

}  // namespace

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  bool initialized = false;
};

IpoptSolver::IpoptSolver(const QpDimensions& dims, const IpoptSettings& settings)
    : dims_(dims), impl_(std::make_unique<Impl>()) {
  impl_->app = IpoptApplicationFactory();
  Ipopt::OptionsList& options = *impl_->app->Options();
  options.SetNumericValue("tol", settings.tol);
  options.SetNumericValue("constr_viol_tol", settings.constr_viol_tol);
  options.SetNumericValue("dual_inf_tol", settings.dual_inf_tol);
  options.SetNumericValue("compl_inf_tol", settings.compl_inf_tol);
  options.SetIntegerValue("max_iter", settings.max_iterations);
  options.SetNumericValue("max_cpu_time", settings.max_cpu_time_s);
  options.SetIntegerValue("print_level", settings.print_level);
  options.SetStringValue("sb", "yes");  // No banner.
  options.SetStringValue("hessian_constant", "yes");
  options.SetStringValue("jac_c_constant", "yes");
  options.SetStringValue("jac_d_constant", "yes");
  options.SetStringValue("mu_strategy", "adaptive");
  impl_->initialized = impl_->app->Initialize() == Ipopt::Solve_Succeeded;
}

IpoptSolver::~IpoptSolver() = default;

QpStatus IpoptSolver::Solve(const QpProblem& problem, QpResult* result) noexcept {
  if (result == nullptr) return QpStatus::kInvalidInput;
  const auto start = std::chrono::steady_clock::now();
  QpStatus status = QpStatus::kInvalidInput;
  QpInputError error = CheckProblem(problem, dims_);
  const QpDimensions& d = dims_;
  if (result->x.size() != d.num_vars || result->y_eq.size() != d.num_eq ||
      result->z_ineq.size() != d.num_ineq || result->z_bounds.size() != d.num_vars ||
      result->active.rows.size() != static_cast<std::size_t>(d.num_ineq) ||
      result->active.bounds.size() != static_cast<std::size_t>(d.num_vars)) {
    return result->status = QpStatus::kInvalidInput;
  }
  if (error == QpInputError::kNone &&
      Eigen::LLT<Eigen::MatrixXd>(problem.H).info() != Eigen::Success) {
    error = QpInputError::kNotPositiveDefinite;
  }
  result->iterations = 0;
  if (error == QpInputError::kNone) {
    try {
      if (!impl_->initialized) {
        status = QpStatus::kNumericalError;
      } else {
        Ipopt::SmartPtr<Ipopt::TNLP> nlp = new QpTnlp(problem, result);
        status = FromIpopt(impl_->app->OptimizeTNLP(nlp));
        Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = impl_->app->Statistics();
        if (Ipopt::IsValid(stats)) result->iterations = stats->IterationCount();
      }
    } catch (const std::exception&) {
      status = QpStatus::kNumericalError;
    } catch (...) {
      status = QpStatus::kNumericalError;
    }
  }
  result->status = status;
  result->input_error = error;
  result->solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return status;
}

}  // namespace wbc::qp
