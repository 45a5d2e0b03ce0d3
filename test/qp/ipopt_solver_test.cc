// The Ipopt reference, and the acceptance check (docs/qp.md, "Checks"): the active-set solver
// agrees with
// Ipopt on 1000 seeded controller-shaped problems.
#include "wbc/qp/ipopt_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tools/qp/random_qp.h"
#include "wbc/qp/active_set_solver.h"
#include "wbc/qp/kkt.h"

namespace wbc::qp {
namespace {

using testing::kControllerDims;
using testing::MakeControllerQp;

TEST(IpoptSolver, BoxProjection) {
  QpProblem p(QpDimensions{3, 0, 1});
  p.H.setIdentity();
  p.g << -2.0, 3.0, -0.5;
  p.lb.setConstant(-1.0);
  p.ub.setConstant(1.0);
  p.A << 0.0, 0.0, 1.0;
  p.uA << 0.25;
  IpoptSolver solver(p.dims());
  QpResult r(p.dims());
  ASSERT_EQ(solver.Solve(p, &r), QpStatus::kOptimal);
  EXPECT_NEAR(r.x(0), 1.0, 1e-8);
  EXPECT_NEAR(r.x(1), -1.0, 1e-8);
  EXPECT_NEAR(r.x(2), 0.25, 1e-8);
  EXPECT_NEAR(r.z_bounds(0), 1.0, 1e-6);
  EXPECT_NEAR(r.z_bounds(1), -2.0, 1e-6);
  EXPECT_NEAR(r.z_ineq(0), 0.25, 1e-6);
  EXPECT_EQ(r.active.bounds[0], ActiveSide::kUpper);
  EXPECT_EQ(r.active.rows[0], ActiveSide::kUpper);
  EXPECT_GT(r.iterations, 0);
}

TEST(IpoptSolver, InvalidAndInfeasibleInput) {
  QpProblem p(QpDimensions{2, 1, 0});
  p.H.setIdentity();
  p.Aeq << 1.0, 0.0;
  p.beq << 1.0;
  p.ub(0) = 0.0;
  IpoptSolver solver(p.dims());
  QpResult r(p.dims());
  EXPECT_NE(solver.Solve(p, &r), QpStatus::kOptimal);
  p.ub(0) = 2.0;
  p.H(1, 1) = -1.0;
  EXPECT_EQ(solver.Solve(p, &r), QpStatus::kInvalidInput);
  EXPECT_EQ(r.input_error, QpInputError::kNotPositiveDefinite);
  p.H(1, 1) = std::nan("");
  EXPECT_EQ(solver.Solve(p, &r), QpStatus::kInvalidInput);
}

// The acceptance check: 1000 random strictly convex problems of the controller's shape, half
// with a non-empty active set at the optimum; objective equal to Ipopt's within 1e-6 relative
// and KKT residuals <= 1e-8 for the active-set solution.
TEST(IpoptSolver, ActiveSetSolverMatchesIpoptOnControllerFamily) {
  constexpr int kProblems = 1000;
  ActiveSetSolver active_set(kControllerDims);
  IpoptSolver ipopt(kControllerDims);
  QpResult as(kControllerDims);
  QpResult ip(kControllerDims);
  int with_active_set = 0;
  double worst_objective = 0.0;
  double worst_kkt = 0.0;
  for (int seed = 0; seed < kProblems; ++seed) {
    SCOPED_TRACE(seed);
    const QpProblem p = MakeControllerQp(static_cast<std::uint64_t>(seed));
    ASSERT_EQ(active_set.Solve(p, &as), QpStatus::kOptimal);
    ASSERT_EQ(ipopt.Solve(p, &ip), QpStatus::kOptimal);
    const double relative =
        std::abs(as.objective - ip.objective) / std::max(1.0, std::abs(ip.objective));
    EXPECT_LE(relative, 1e-6);
    const KktResiduals kkt = ComputeKktResiduals(p, as);
    EXPECT_LE(kkt.max(), 1e-8);
    EXPECT_NEAR(as.objective, p.Objective(as.x), 1e-9 * (1.0 + std::abs(as.objective)));
    // The family is built so that odd seeds have active constraints and even seeds none.
    EXPECT_EQ(as.active.size() > 0, seed % 2 == 1);
    with_active_set += as.active.size() > 0;
    worst_objective = std::max(worst_objective, relative);
    worst_kkt = std::max(worst_kkt, kkt.max());
  }
  EXPECT_EQ(with_active_set, kProblems / 2);
  std::printf(
      "%d problems, %d with a non-empty active set; worst relative objective gap %.3g, "
      "worst KKT residual %.3g\n",
      kProblems, with_active_set, worst_objective, worst_kkt);
}

}  // namespace
}  // namespace wbc::qp
