// Tests of the Goldfarb-Idnani active-set solver on its own (the comparison with Ipopt on the
// controller family is in ipopt_solver_test.cc).
#include "wbc/qp/active_set_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "test/support/no_alloc_guard.h"
#include "tools/qp/random_qp.h"
#include "wbc/qp/kkt.h"

namespace wbc::qp {
namespace {

using testing::kControllerDims;
using testing::MakeControllerQp;
using testing::MakeRandomQp;

constexpr double kKktTol = 1e-8;

static_assert(noexcept(std::declval<ActiveSetSolver&>().Solve(std::declval<const QpProblem&>(),
                                                              std::declval<QpResult*>())));
static_assert(noexcept(std::declval<ActiveSetSolver&>().SolveWarm(std::declval<const QpProblem&>(),
                                                                  std::declval<const ActiveSet&>(),
                                                                  std::declval<QpResult*>())));

QpResult SolveCold(const QpProblem& p, const ActiveSetSettings& settings = {}) {
  ActiveSetSolver solver(p.dims(), settings);
  QpResult result(p.dims());
  solver.Solve(p, &result);
  return result;
}

void ExpectKkt(const QpProblem& p, const QpResult& r, double tol = kKktTol) {
  const KktResiduals k = ComputeKktResiduals(p, r);
  EXPECT_LE(k.stationarity, tol);
  EXPECT_LE(k.primal_feasibility, tol);
  EXPECT_LE(k.complementarity, tol);
}

// min 1/2 ||x - c||^2 over a box: the solution is the clamp of c.
TEST(ActiveSetSolver, BoxProjection) {
  QpProblem p(QpDimensions{3, 0, 0});
  p.H.setIdentity();
  p.g << -2.0, 3.0, -0.5;
  p.lb.setConstant(-1.0);
  p.ub.setConstant(1.0);
  const QpResult r = SolveCold(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x(0), 1.0, 1e-14);
  EXPECT_NEAR(r.x(1), -1.0, 1e-14);
  EXPECT_NEAR(r.x(2), 0.5, 1e-14);
  EXPECT_NEAR(r.z_bounds(0), 1.0, 1e-14);   // Upper side: positive.
  EXPECT_NEAR(r.z_bounds(1), -2.0, 1e-14);  // Lower side: negative.
  EXPECT_EQ(r.z_bounds(2), 0.0);
  EXPECT_EQ(r.active.bounds[0], ActiveSide::kUpper);
  EXPECT_EQ(r.active.bounds[1], ActiveSide::kLower);
  EXPECT_EQ(r.active.bounds[2], ActiveSide::kInactive);
  ExpectKkt(p, r);
}

// min 1/2 (x1^2 + x2^2) s.t. x1 + x2 = 2, x1 - x2 >= 1: the solution is (1.5, 0.5).
TEST(ActiveSetSolver, EqualityAndRow) {
  QpProblem p(QpDimensions{2, 1, 1});
  p.H.setIdentity();
  p.Aeq << 1.0, 1.0;
  p.beq << 2.0;
  p.A << 1.0, -1.0;
  p.lA << 1.0;
  const QpResult r = SolveCold(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x(0), 1.5, 1e-14);
  EXPECT_NEAR(r.x(1), 0.5, 1e-14);
  EXPECT_NEAR(r.objective, 0.5 * (2.25 + 0.25), 1e-14);
  EXPECT_EQ(r.active.rows[0], ActiveSide::kLower);
  EXPECT_LT(r.z_ineq(0), 0.0);
  ExpectKkt(p, r);
}

// Five constraints through the optimum (1, 1) of a 2-variable problem: primal degeneracy.
TEST(ActiveSetSolver, DegenerateVertex) {
  QpProblem p(QpDimensions{2, 0, 5});
  p.H.setIdentity();
  p.g << -3.0, -3.0;
  p.A << 1, 0, 0, 1, 1, 1, 2, 1, 1, 2;
  p.uA << 1, 1, 2, 3, 3;
  const QpResult r = SolveCold(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x(0), 1.0, 1e-12);
  EXPECT_NEAR(r.x(1), 1.0, 1e-12);
  EXPECT_LE(r.active.size(), 2);  // The working set stays linearly independent.
  ExpectKkt(p, r);
}

TEST(ActiveSetSolver, ControllerFamilyKkt) {
  ActiveSetSolver solver(kControllerDims);
  QpResult r(kControllerDims);
  int active_problems = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    SCOPED_TRACE(seed);
    const QpProblem p = MakeControllerQp(seed);
    ASSERT_EQ(solver.Solve(p, &r), QpStatus::kOptimal);
    ExpectKkt(p, r);
    EXPECT_EQ(r.active.size() > 0, seed % 2 == 1);
    active_problems += r.active.size() > 0;
  }
  EXPECT_EQ(active_problems, 100);
}

TEST(ActiveSetSolver, WarmStartFromWrongActiveSetReachesOptimum) {
  ActiveSetSolver solver(kControllerDims);
  QpResult cold(kControllerDims);
  QpResult warm(kControllerDims);
  std::mt19937 rng(7);
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    SCOPED_TRACE(seed);
    const QpProblem p = MakeControllerQp(seed);
    ASSERT_EQ(solver.Solve(p, &cold), QpStatus::kOptimal);
    // Three wrong guesses: everything at one side, another problem's set, random sides.
    ActiveSet all(kControllerDims), other(kControllerDims), random(kControllerDims);
    std::fill(all.rows.begin(), all.rows.end(), ActiveSide::kLower);
    std::fill(all.bounds.begin(), all.bounds.end(), ActiveSide::kUpper);
    QpResult other_result(kControllerDims);
    ASSERT_EQ(solver.Solve(MakeControllerQp(seed + 1001), &other_result), QpStatus::kOptimal);
    other = other_result.active;
    for (auto& s : random.rows) s = static_cast<ActiveSide>(static_cast<int>(rng() % 3) - 1);
    for (auto& s : random.bounds) s = static_cast<ActiveSide>(static_cast<int>(rng() % 3) - 1);
    for (const ActiveSet* guess : {&all, &other, &random}) {
      ASSERT_EQ(solver.SolveWarm(p, *guess, &warm), QpStatus::kOptimal);
      EXPECT_NEAR(warm.objective, cold.objective, 1e-9 * (1.0 + std::abs(cold.objective)));
      EXPECT_LE((warm.x - cold.x).cwiseAbs().maxCoeff(), 1e-7);
      ExpectKkt(p, warm);
    }
  }
}

TEST(ActiveSetSolver, WarmStartFromCorrectActiveSetSkipsIterations) {
  ActiveSetSolver solver(kControllerDims);
  QpResult cold(kControllerDims);
  QpResult warm(kControllerDims);
  for (std::uint64_t seed = 1; seed < 40; seed += 2) {
    SCOPED_TRACE(seed);
    const QpProblem p = MakeControllerQp(seed);
    ASSERT_EQ(solver.Solve(p, &cold), QpStatus::kOptimal);
    ASSERT_GT(cold.iterations, 0);
    // The guess aliases the result: allowed.
    warm = cold;
    ASSERT_EQ(solver.SolveWarm(p, warm.active, &warm), QpStatus::kOptimal);
    EXPECT_EQ(warm.iterations, 0);
    EXPECT_NEAR(warm.objective, cold.objective, 1e-9 * (1.0 + std::abs(cold.objective)));
  }
}

TEST(ActiveSetSolver, InfeasibleProblems) {
  {  // Equality x0 = 1 against the bound x0 <= 0.
    QpProblem p(QpDimensions{2, 1, 0});
    p.H.setIdentity();
    p.Aeq << 1.0, 0.0;
    p.beq << 1.0;
    p.ub(0) = 0.0;
    EXPECT_EQ(SolveCold(p).status, QpStatus::kInfeasible);
  }
  {  // The same row twice with disjoint ranges.
    QpProblem p(QpDimensions{2, 0, 2});
    p.H.setIdentity();
    p.A << 1.0, 2.0, 1.0, 2.0;
    p.lA << 1.0, -kInf;
    p.uA << kInf, -1.0;
    EXPECT_EQ(SolveCold(p).status, QpStatus::kInfeasible);
  }
  {  // Inconsistent linearly dependent equalities.
    QpProblem p(QpDimensions{3, 2, 0});
    p.H.setIdentity();
    p.Aeq << 1.0, 1.0, 0.0, 2.0, 2.0, 0.0;
    p.beq << 1.0, 3.0;
    EXPECT_EQ(SolveCold(p).status, QpStatus::kInfeasible);
  }
  {  // A zero row that asks 0 >= 1.
    QpProblem p(QpDimensions{2, 0, 1});
    p.H.setIdentity();
    p.lA << 1.0;
    EXPECT_EQ(SolveCold(p).status, QpStatus::kInfeasible);
  }
  // Controller-shaped: sum(x) = 10 with x <= 0.1 is impossible for 22 variables, and a row
  // pair that contradicts the box.
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    SCOPED_TRACE(seed);
    QpProblem p = MakeControllerQp(seed);
    p.Aeq.row(0).setOnes();
    p.beq(0) = 10.0;
    p.ub.setConstant(0.1);
    p.lb.setConstant(-1.0);
    EXPECT_EQ(SolveCold(p).status, QpStatus::kInfeasible);
    QpProblem q = MakeControllerQp(seed);
    q.A.row(0) = q.A.row(1);
    q.lA(0) = 5.0;
    q.uA(0) = kInf;
    q.lA(1) = -kInf;
    q.uA(1) = 4.0;
    EXPECT_EQ(SolveCold(q).status, QpStatus::kInfeasible);
  }
}

TEST(ActiveSetSolver, LinearlyDependentEqualitiesSolve) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    SCOPED_TRACE(seed);
    // Reference: 8 independent equalities. Test: 4 more rows that combine them.
    const QpProblem base = MakeRandomQp(seed, seed % 2 == 1, QpDimensions{22, 8, 100});
    QpProblem p(kControllerDims);
    p.H = base.H;
    p.g = base.g;
    p.A = base.A;
    p.lA = base.lA;
    p.uA = base.uA;
    p.lb = base.lb;
    p.ub = base.ub;
    p.Aeq.topRows(8) = base.Aeq;
    p.beq.head(8) = base.beq;
    p.Aeq.row(8) = base.Aeq.row(0);
    p.beq(8) = base.beq(0);
    p.Aeq.row(9) = 2.0 * base.Aeq.row(1) - base.Aeq.row(2);
    p.beq(9) = 2.0 * base.beq(1) - base.beq(2);
    p.Aeq.row(10) = -base.Aeq.row(3);
    p.beq(10) = -base.beq(3);
    p.Aeq.row(11) = base.Aeq.topRows(8).colwise().sum();
    p.beq(11) = base.beq.sum();
    const QpResult reference = SolveCold(base);
    const QpResult r = SolveCold(p);
    ASSERT_EQ(reference.status, QpStatus::kOptimal);
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    EXPECT_NEAR(r.objective, reference.objective, 1e-9 * (1.0 + std::abs(reference.objective)));
    ExpectKkt(p, r);
  }
}

TEST(ActiveSetSolver, DuplicatedInequalitiesSolve) {
  const QpDimensions dims{22, 12, 100 + 100 + 22};
  for (std::uint64_t seed = 1; seed < 60; seed += 2) {
    SCOPED_TRACE(seed);
    const QpProblem base = MakeControllerQp(seed);
    // Every row twice (the copy scaled by 2) and every bound again as a row.
    QpProblem p(dims);
    p.H = base.H;
    p.g = base.g;
    p.Aeq = base.Aeq;
    p.beq = base.beq;
    p.lb = base.lb;
    p.ub = base.ub;
    p.A.topRows(100) = base.A;
    p.lA.head(100) = base.lA;
    p.uA.head(100) = base.uA;
    p.A.middleRows(100, 100) = 2.0 * base.A;
    p.lA.segment(100, 100) = 2.0 * base.lA;
    p.uA.segment(100, 100) = 2.0 * base.uA;
    p.A.bottomRows(22).setIdentity();
    p.lA.tail(22) = base.lb;
    p.uA.tail(22) = base.ub;
    const QpResult reference = SolveCold(base);
    const QpResult r = SolveCold(p);
    ASSERT_EQ(reference.status, QpStatus::kOptimal);
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    EXPECT_NEAR(r.objective, reference.objective, 1e-9 * (1.0 + std::abs(reference.objective)));
    EXPECT_LE((r.x - reference.x).cwiseAbs().maxCoeff(), 1e-7);
    ExpectKkt(p, r);
  }
}

TEST(ActiveSetSolver, IterationCapIsRespected) {
  const QpProblem p = MakeControllerQp(3);
  const QpResult full = SolveCold(p);
  ASSERT_EQ(full.status, QpStatus::kOptimal);
  ASSERT_GE(full.iterations, 3);
  ActiveSetSettings settings;
  settings.max_iterations = 2;
  const QpResult capped = SolveCold(p, settings);
  EXPECT_EQ(capped.status, QpStatus::kIterationLimit);
  EXPECT_LE(capped.iterations, 2);
  settings.max_iterations = full.iterations;
  EXPECT_EQ(SolveCold(p, settings).status, QpStatus::kOptimal);
}

// A fake clock that advances 1 ms per reading.
int g_clock_reads = 0;
double FakeClock() noexcept { return 1e-3 * ++g_clock_reads; }

TEST(ActiveSetSolver, TimeBudgetIsRespected) {
  const QpProblem p = MakeControllerQp(5);
  const QpResult full = SolveCold(p);
  ASSERT_EQ(full.status, QpStatus::kOptimal);
  ASSERT_GE(full.iterations, 5);
  ActiveSetSettings settings;
  settings.clock = &FakeClock;
  settings.max_time_s = 2.5e-3;
  g_clock_reads = 0;
  const QpResult r = SolveCold(p, settings);
  EXPECT_EQ(r.status, QpStatus::kTimeLimit);
  EXPECT_LT(r.iterations, full.iterations);
  EXPECT_LE(g_clock_reads, 8);  // A handful of readings, not one per constraint.
  // With the real clock and a 1 ns budget the solve also stops.
  settings.clock = nullptr;
  settings.max_time_s = 1e-9;
  EXPECT_EQ(SolveCold(p, settings).status, QpStatus::kTimeLimit);
  // A generous budget changes nothing.
  settings.max_time_s = 10.0;
  EXPECT_EQ(SolveCold(p, settings).status, QpStatus::kOptimal);
}

TEST(ActiveSetSolver, InvalidInputIsRejectedBeforeIterating) {
  const QpProblem good = MakeControllerQp(1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* what;
    void (*mutate)(QpProblem*, double);
    QpInputError error;
  };
  const Case cases[] = {
      {"NaN in H", [](QpProblem* p, double v) { p->H(3, 3) = v; }, QpInputError::kNonFinite},
      {"Inf in g", [](QpProblem* p, double) { p->g(0) = kInf; }, QpInputError::kNonFinite},
      {"NaN in Aeq", [](QpProblem* p, double v) { p->Aeq(2, 5) = v; }, QpInputError::kNonFinite},
      {"Inf in beq", [](QpProblem* p, double) { p->beq(1) = -kInf; }, QpInputError::kNonFinite},
      {"NaN in A", [](QpProblem* p, double v) { p->A(50, 1) = v; }, QpInputError::kNonFinite},
      {"NaN in lA", [](QpProblem* p, double v) { p->lA(7) = v; }, QpInputError::kNonFinite},
      {"NaN in ub", [](QpProblem* p, double v) { p->ub(7) = v; }, QpInputError::kNonFinite},
      {"lA = +inf", [](QpProblem* p, double) { p->lA(7) = kInf; }, QpInputError::kWrongInfinity},
      {"ub = -inf", [](QpProblem* p, double) { p->ub(2) = -kInf; }, QpInputError::kWrongInfinity},
      {"lA > uA",
       [](QpProblem* p, double) {
         p->lA(9) = 2.0;
         p->uA(9) = 1.0;
       },
       QpInputError::kCrossedBounds},
      {"lb > ub",
       [](QpProblem* p, double) {
         p->lb(4) = 1.0;
         p->ub(4) = 0.5;
       },
       QpInputError::kCrossedBounds},
      {"indefinite H", [](QpProblem* p, double) { p->H(0, 0) = -1.0; },
       QpInputError::kNotPositiveDefinite},
      {"singular H",
       [](QpProblem* p, double) {
         p->H.row(1).setZero();
         p->H.col(1).setZero();
       },
       QpInputError::kNotPositiveDefinite},
      {"asymmetric H", [](QpProblem* p, double) { p->H(0, 1) += 1.0; },
       QpInputError::kNotSymmetric},
      {"wrong size", [](QpProblem* p, double) { p->g.resize(21); }, QpInputError::kSizeMismatch},
  };
  ActiveSetSolver solver(kControllerDims);
  QpResult r(kControllerDims);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    QpProblem p = good;
    c.mutate(&p, nan);
    EXPECT_EQ(solver.Solve(p, &r), QpStatus::kInvalidInput);
    EXPECT_EQ(r.input_error, c.error);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(solver.SolveWarm(p, r.active, &r), QpStatus::kInvalidInput);
  }
  QpResult wrong_result(QpDimensions{22, 12, 99});
  EXPECT_EQ(solver.Solve(good, &wrong_result), QpStatus::kInvalidInput);
  EXPECT_EQ(solver.Solve(good, nullptr), QpStatus::kInvalidInput);
}

// The controller's shape (docs/qp.md, "The controller's problem"): no equality, so a cold start
// has an empty working set and the unconstrained fast path applies.
constexpr QpDimensions kNoEqualityDims{22, 0, 60};

ActiveSetSettings WithFastPath(bool on) {
  ActiveSetSettings settings;
  settings.unconstrained_fast_path = on;
  return settings;
}

void ExpectSameSolution(const QpResult& fast, const QpResult& full) {
  EXPECT_EQ(fast.status, full.status);
  EXPECT_NEAR(fast.objective, full.objective, 1e-12 * (1.0 + std::abs(full.objective)));
  EXPECT_LE((fast.x - full.x).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + full.x.cwiseAbs().maxCoeff()));
  EXPECT_LE((fast.z_ineq - full.z_ineq).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LE((fast.z_bounds - full.z_bounds).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(fast.active.rows, full.active.rows);
  EXPECT_EQ(fast.active.bounds, full.active.bounds);
}

TEST(ActiveSetSolver, FastPathEqualsFullPathWhenTheUnconstrainedMinimumIsFeasible) {
  ActiveSetSolver fast(kNoEqualityDims, WithFastPath(true));
  ActiveSetSolver full(kNoEqualityDims, WithFastPath(false));
  QpResult rf(kNoEqualityDims), rn(kNoEqualityDims), rw(kNoEqualityDims);
  // A guess naming only infinite sides adds nothing: the working set still starts empty.
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    SCOPED_TRACE(seed);
    const QpProblem p = MakeRandomQp(seed, /*active=*/false, kNoEqualityDims);
    ActiveSet infinite_sides(kNoEqualityDims);
    for (int i = 0; i < kNoEqualityDims.num_ineq; ++i) {
      if (p.lA(i) == -kInf) infinite_sides.rows[static_cast<std::size_t>(i)] = ActiveSide::kLower;
    }
    ASSERT_EQ(fast.Solve(p, &rf), QpStatus::kOptimal);
    ASSERT_EQ(full.Solve(p, &rn), QpStatus::kOptimal);
    ASSERT_EQ(fast.SolveWarm(p, infinite_sides, &rw), QpStatus::kOptimal);
    ExpectSameSolution(rf, rn);
    ExpectSameSolution(rw, rn);
    EXPECT_EQ(rf.active.size(), 0);
    EXPECT_EQ(rf.iterations, 0);
    EXPECT_EQ(rf.z_ineq.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(rf.z_bounds.cwiseAbs().maxCoeff(), 0.0);
    ExpectKkt(p, rf, 1e-10);
    ExpectKkt(p, rw, 1e-10);
  }
}

TEST(ActiveSetSolver, FastPathFallsBackWhenTheUnconstrainedMinimumViolatesARowOrABound) {
  {  // Only a bound violated: min 1/2 ||x - (2, 0.5)||^2, x0 <= 1, row x0 + x1 <= 10.
    QpProblem p(QpDimensions{2, 0, 1});
    p.H.setIdentity();
    p.g << -2.0, -0.5;
    p.A << 1.0, 1.0;
    p.lA << -kInf;
    p.uA << 10.0;
    p.lb.setConstant(-kInf);
    p.ub << 1.0, kInf;
    const QpResult r = SolveCold(p, WithFastPath(true));
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    EXPECT_NEAR(r.x(0), 1.0, 1e-14);
    EXPECT_NEAR(r.x(1), 0.5, 1e-14);
    EXPECT_EQ(r.active.bounds[0], ActiveSide::kUpper);
    EXPECT_NEAR(r.z_bounds(0), 1.0, 1e-14);
    ExpectKkt(p, r);
  }
  {  // Only a row violated: the same cost, x0 + x1 <= 1.5; solution (1.5, 0).
    QpProblem p(QpDimensions{2, 0, 1});
    p.H.setIdentity();
    p.g << -2.0, -0.5;
    p.A << 1.0, 1.0;
    p.lA << -kInf;
    p.uA << 1.5;
    p.lb.setConstant(-kInf);
    p.ub.setConstant(kInf);
    const QpResult r = SolveCold(p, WithFastPath(true));
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    EXPECT_NEAR(r.x(0), 1.5, 1e-14);
    EXPECT_NEAR(r.x(1), 0.0, 1e-14);
    EXPECT_EQ(r.active.rows[0], ActiveSide::kUpper);
    EXPECT_NEAR(r.z_ineq(0), 0.5, 1e-14);
    ExpectKkt(p, r);
  }
  // Random problems whose unconstrained minimum is infeasible: cold and warm from an empty
  // guess, against the path without the fast path.
  ActiveSetSolver fast(kNoEqualityDims, WithFastPath(true));
  ActiveSetSolver full(kNoEqualityDims, WithFastPath(false));
  QpResult rf(kNoEqualityDims), rn(kNoEqualityDims), rw(kNoEqualityDims);
  const ActiveSet empty(kNoEqualityDims);
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    SCOPED_TRACE(seed);
    const QpProblem p = MakeRandomQp(seed, /*active=*/true, kNoEqualityDims);
    ASSERT_EQ(fast.Solve(p, &rf), QpStatus::kOptimal);
    ASSERT_EQ(full.Solve(p, &rn), QpStatus::kOptimal);
    ASSERT_EQ(fast.SolveWarm(p, empty, &rw), QpStatus::kOptimal);
    ExpectSameSolution(rf, rn);
    ExpectSameSolution(rw, rn);
    EXPECT_GT(rf.active.size(), 0);
    EXPECT_EQ(rf.iterations, rn.iterations);
    ExpectKkt(p, rf);
  }
}

TEST(ActiveSetSolver, FastPathAllocatesNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations not countable here";
  const QpProblem inside = MakeRandomQp(2, /*active=*/false, kNoEqualityDims);
  const QpProblem outside = MakeRandomQp(3, /*active=*/true, kNoEqualityDims);
  ActiveSetSolver solver(kNoEqualityDims);
  QpResult r(kNoEqualityDims);
  const ActiveSet empty(kNoEqualityDims);
  QpStatus statuses[4];
  {
    wbcd::test::NoAllocGuard guard;
    wbcd::test::SetEigenMallocAllowed(false);
    statuses[0] = solver.Solve(inside, &r);  // Fast path, optimal there.
    statuses[1] = solver.SolveWarm(inside, empty, &r);
    statuses[2] = solver.Solve(outside, &r);  // Fast path, then the dual method.
    statuses[3] = solver.SolveWarm(outside, empty, &r);
    wbcd::test::SetEigenMallocAllowed(true);
    EXPECT_EQ(guard.count(), 0);
  }
  for (const QpStatus status : statuses) EXPECT_EQ(status, QpStatus::kOptimal);
  EXPECT_GT(r.active.size(), 0);
}

TEST(ActiveSetSolver, SolvesAllocateNothing) {
  if (!wbcd::test::NoAllocGuard::Available()) GTEST_SKIP() << "allocations not countable here";
  // Everything is built before the guard.
  const QpProblem active = MakeControllerQp(11);
  const QpProblem inactive = MakeControllerQp(12);
  QpProblem infeasible = MakeControllerQp(13);
  infeasible.Aeq.row(0).setOnes();
  infeasible.beq(0) = 10.0;
  infeasible.ub.setConstant(0.1);
  infeasible.lb.setConstant(-1.0);
  QpProblem invalid = active;
  invalid.H(0, 0) = -1.0;
  ActiveSetSolver solver(kControllerDims);
  ActiveSetSettings capped;
  capped.max_iterations = 2;
  ActiveSetSolver capped_solver(kControllerDims, capped);
  ActiveSetSettings timed;
  timed.max_time_s = 1e-9;
  ActiveSetSolver timed_solver(kControllerDims, timed);
  QpResult r(kControllerDims);
  QpStatus statuses[8];
  {
    wbcd::test::NoAllocGuard guard;
#ifdef EIGEN_RUNTIME_NO_MALLOC
    wbcd::test::SetEigenMallocAllowed(false);
#endif
    statuses[0] = solver.Solve(active, &r);
    statuses[1] = solver.SolveWarm(active, r.active, &r);
    statuses[2] = solver.SolveWarm(inactive, r.active, &r);
    statuses[3] = solver.Solve(inactive, &r);
    statuses[4] = solver.Solve(infeasible, &r);
    statuses[5] = solver.Solve(invalid, &r);
    statuses[6] = capped_solver.Solve(active, &r);
    statuses[7] = timed_solver.Solve(active, &r);
#ifdef EIGEN_RUNTIME_NO_MALLOC
    wbcd::test::SetEigenMallocAllowed(true);
#endif
    EXPECT_EQ(guard.count(), 0);
  }
  EXPECT_EQ(statuses[0], QpStatus::kOptimal);
  EXPECT_EQ(statuses[1], QpStatus::kOptimal);
  EXPECT_EQ(statuses[2], QpStatus::kOptimal);
  EXPECT_EQ(statuses[3], QpStatus::kOptimal);
  EXPECT_EQ(statuses[4], QpStatus::kInfeasible);
  EXPECT_EQ(statuses[5], QpStatus::kInvalidInput);
  EXPECT_EQ(statuses[6], QpStatus::kIterationLimit);
  EXPECT_EQ(statuses[7], QpStatus::kTimeLimit);
}

}  // namespace
}  // namespace wbc::qp
