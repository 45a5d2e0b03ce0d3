#pragma once
// Seeded random QPs, by default of the shape the solver was first sized for (22 variables, 12
// equalities, 100 two-sided rows, bounds: harder than the controller's real QP, which has no
// equality and 60 rows, docs/qp.md "The controller's problem"), drawn by the QP tests: a
// tool-level helper beside wbcd-qp (docs/architecture.md, "Layers"). The benchmarks solve the
// real QPs instead (tools/qp/qp_corpus.h). Construction allocates: call it outside allocation
// guards and timed regions.

#include <cstdint>
#include <limits>
#include <random>

#include <Eigen/Dense>

#include "wbc/qp/qp_problem.h"

namespace wbc::qp::testing {

/// The acceptance family's sizes (named for the controller before its real QP was measured).
inline constexpr QpDimensions kControllerDims{22, 12, 100};

/// Minimizer of 1/2 x'Hx + g'x subject to Aeq x = beq only (dense KKT solve).
inline Eigen::VectorXd EqualityConstrainedMinimum(const QpProblem& p) {
  const Eigen::Index n = p.g.size();
  const Eigen::Index meq = p.beq.size();
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + meq, n + meq);
  kkt.topLeftCorner(n, n) = p.H;
  kkt.topRightCorner(n, meq) = p.Aeq.transpose();
  kkt.bottomLeftCorner(meq, n) = p.Aeq;
  Eigen::VectorXd rhs(n + meq);
  rhs << -p.g, p.beq;
  return kkt.fullPivLu().solve(rhs).head(n);
}

/// True if x satisfies every inequality row and bound with margin `margin`.
inline bool StrictlyInside(const QpProblem& p, const Eigen::VectorXd& x, double margin) {
  const Eigen::VectorXd ax = p.A * x;
  return ((ax - p.lA).array() > margin).all() && ((p.uA - ax).array() > margin).all() &&
         ((x - p.lb).array() > margin).all() && ((p.ub - x).array() > margin).all();
}

/// A strictly convex, feasible QP of the given sizes. With `active` false the equality-
/// constrained minimum lies strictly inside every inequality (empty active set at the optimum);
/// with `active` true it violates some of them (non-empty active set at the optimum).
inline QpProblem MakeRandomQp(std::uint64_t seed, bool active,
                              const QpDimensions& dims = kControllerDims) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto randn = [&](Eigen::Index rows, Eigen::Index cols) {
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j) {
      for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = normal(rng);
    }
    return m;
  };
  const int n = dims.num_vars;
  QpProblem p(dims);
  const Eigen::MatrixXd m = randn(n, n);
  p.H = m * m.transpose() / n + 0.1 * Eigen::MatrixXd::Identity(n, n);
  p.g = 2.0 * randn(n, 1);
  p.Aeq = randn(dims.num_eq, n);
  const Eigen::VectorXd x0 = randn(n, 1);
  p.beq = p.Aeq * x0;
  p.A = randn(dims.num_ineq, n);
  const Eigen::VectorXd x_eq = EqualityConstrainedMinimum(p);
  // Box the rows and variables around a centre: the equality-constrained minimum (inactive)
  // or the feasible point x0 (active, with tighter margins).
  const Eigen::VectorXd centre = active ? x0 : x_eq;
  const double lo = active ? 0.05 : 0.5;
  const double hi = active ? 0.6 : 2.0;
  const double inf = std::numeric_limits<double>::infinity();
  const auto margin = [&]() { return lo + (hi - lo) * uniform(rng); };
  const auto side = [&](double value, double sign) {
    return uniform(rng) < 0.2 ? sign * inf : value + sign * margin();
  };
  const Eigen::VectorXd ac = p.A * centre;
  for (int i = 0; i < dims.num_ineq; ++i) {
    p.lA(i) = side(ac(i), -1.0);
    p.uA(i) = side(ac(i), 1.0);
  }
  for (int j = 0; j < n; ++j) {
    p.lb(j) = side(centre(j), -1.0);
    p.ub(j) = side(centre(j), 1.0);
  }
  // In the active family, push the unconstrained minimum out until it is infeasible.
  while (active && StrictlyInside(p, EqualityConstrainedMinimum(p), 0.0)) p.g *= 4.0;
  return p;
}

/// The test family: seed s is active when s is odd, so half of any range of seeds is active.
inline QpProblem MakeControllerQp(std::uint64_t seed) { return MakeRandomQp(seed, seed % 2 == 1); }

}  // namespace wbc::qp::testing
