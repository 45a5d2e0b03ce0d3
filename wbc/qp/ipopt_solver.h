#pragma once
// Ipopt (interior point, Waechter and Biegler, Math. Programming 106 (2006) 25-57) as a
// reference QP solver with the QpSolver interface. It allocates and is slow: tests, offline
// analysis and the planner only, never the tick. Ipopt's headers stay inside ipopt_solver.cc.

#include <memory>

#include "wbc/qp/qp_solver.h"

namespace wbc::qp {

/// Options passed to Ipopt.
struct IpoptSettings {
  double tol = 1e-10;              ///< Ipopt "tol" (scaled NLP error).
  double constr_viol_tol = 1e-10;  ///< Ipopt "constr_viol_tol" (absolute).
  double dual_inf_tol = 1e-8;      ///< Ipopt "dual_inf_tol" (absolute).
  double compl_inf_tol = 1e-10;    ///< Ipopt "compl_inf_tol" (absolute).
  int max_iterations = 3000;       ///< Ipopt "max_iter".
  double max_cpu_time_s = 1e6;     ///< Ipopt "max_cpu_time", seconds.
  int print_level = 0;             ///< Ipopt "print_level" (0: silent).
};

/// Reference solver: the QP as an Ipopt TNLP with constant Hessian and Jacobians.
class IpoptSolver final : public QpSolver {
 public:
  explicit IpoptSolver(const QpDimensions& dims, const IpoptSettings& settings = {});
  ~IpoptSolver() override;
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  /// Solves with Ipopt. Never throws (an Ipopt exception is kNumericalError). result->iterations
  /// is Ipopt's iteration count; the active set is read off the multipliers and slacks.
  QpStatus Solve(const QpProblem& problem, QpResult* result) noexcept override;

  QpDimensions dims() const noexcept override { return dims_; }
  const char* name() const noexcept override { return "ipopt"; }

 private:
  struct Impl;
  QpDimensions dims_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wbc::qp
