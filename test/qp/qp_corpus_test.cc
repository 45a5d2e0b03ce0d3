// The corpus of the controller's real QPs (test/data/qp_corpus/, the QP benchmarks' data): every
// file loads, has the controller's shape, and is solved by the active-set solver to small KKT
// residuals and to Ipopt's objective; the door-release sequence solved warm, tick after tick as
// the controller does, gives the cold optimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tools/qp/qp_corpus.h"
#include "wbc/qp/active_set_solver.h"
#include "wbc/qp/ipopt_solver.h"
#include "wbc/qp/kkt.h"

namespace wbc::qp {
namespace {

using testing::CorpusQp;
using testing::LoadQpCorpus;

// The controller's QP (docs/qp.md, "The controller's problem").
constexpr QpDimensions kDims{22, 0, 60};

std::vector<CorpusQp> Load(const char* dir) {
  return LoadQpCorpus(std::string(WBCD_SOURCE_DIR) + "/" + dir);
}

// KKT residuals in the problem's own units: relative to the size of its cost's gradient and of
// its bounds (the Jacobi-scaled torques are ~1e3-1e4, the gradient ~1e5).
void ExpectKkt(const QpProblem& p, const QpResult& r) {
  const double scale = 1.0 + p.g.cwiseAbs().maxCoeff();
  const KktResiduals k = ComputeKktResiduals(p, r);
  EXPECT_LE(k.stationarity, 1e-12 * scale);
  EXPECT_LE(k.primal_feasibility, 1e-9 * (1.0 + r.x.cwiseAbs().maxCoeff()));
  EXPECT_LE(k.complementarity, 1e-12 * scale);
}

TEST(QpCorpus, EveryFileLoadsWithTheControllersShape) {
  const std::vector<CorpusQp> spread = Load(testing::kCorpusSpreadDir);
  const std::vector<CorpusQp> release = Load(testing::kCorpusDoorReleaseDir);
  EXPECT_EQ(spread.size(), 32u);
  EXPECT_EQ(release.size(), 56u);
  for (const std::vector<CorpusQp>* set : {&spread, &release}) {
    for (const CorpusQp& c : *set) {
      SCOPED_TRACE(c.name);
      const QpDimensions d = c.problem.dims();
      EXPECT_EQ(d.num_vars, kDims.num_vars);
      EXPECT_EQ(d.num_eq, kDims.num_eq);
      EXPECT_EQ(d.num_ineq, kDims.num_ineq);
    }
  }
  // The warm-start sequence is consecutive ticks: door tick_008118.qp .. tick_008173.qp.
  EXPECT_EQ(release.front().name, "tick_008118.qp");
  EXPECT_EQ(release.back().name, "tick_008173.qp");
}

TEST(QpCorpus, ActiveSetSolvesEveryProblemAndAgreesWithIpopt) {
  std::vector<CorpusQp> corpus = Load(testing::kCorpusSpreadDir);
  const std::vector<CorpusQp> release = Load(testing::kCorpusDoorReleaseDir);
  corpus.insert(corpus.end(), release.begin(), release.end());
  ActiveSetSolver solver(kDims);
  IpoptSettings ipopt_settings;
  ipopt_settings.tol = 1e-10;
  IpoptSolver ipopt(kDims, ipopt_settings);
  QpResult r(kDims);
  QpResult reference(kDims);
  int active_spread = 0;
  int active_release = 0;
  for (std::size_t k = 0; k < corpus.size(); ++k) {
    const CorpusQp& c = corpus[k];
    SCOPED_TRACE(c.name);
    ASSERT_EQ(solver.Solve(c.problem, &r), QpStatus::kOptimal);
    ExpectKkt(c.problem, r);
    (k < corpus.size() - release.size() ? active_spread : active_release) += r.active.size() > 0;
    ASSERT_EQ(ipopt.Solve(c.problem, &reference), QpStatus::kOptimal);
    EXPECT_NEAR(r.objective, reference.objective, 1e-6 * (1.0 + std::abs(reference.objective)));
  }
  // The door release has active constraints (else the warm benchmark measures nothing of the
  // warm start): 51 of its 56 ticks; of the spread set only door tick 8125, in the release too
  // (docs/qp.md, "The controller's problem").
  EXPECT_EQ(active_release, 51);
  EXPECT_EQ(active_spread, 1);
}

TEST(QpCorpus, DoorReleaseWarmStartedTickAfterTickGivesTheColdOptimum) {
  const std::vector<CorpusQp> ticks = Load(testing::kCorpusDoorReleaseDir);
  ActiveSetSolver cold_solver(kDims);
  ActiveSetSolver warm_solver(kDims);
  QpResult cold(kDims);
  QpResult warm(kDims);
  ASSERT_EQ(warm_solver.Solve(ticks.front().problem, &warm), QpStatus::kOptimal);
  int changes = 0;
  for (std::size_t k = 1; k < ticks.size(); ++k) {
    SCOPED_TRACE(ticks[k].name);
    const ActiveSet previous = warm.active;
    ASSERT_EQ(warm_solver.SolveWarm(ticks[k].problem, warm.active, &warm), QpStatus::kOptimal);
    ASSERT_EQ(cold_solver.Solve(ticks[k].problem, &cold), QpStatus::kOptimal);
    ExpectKkt(ticks[k].problem, warm);
    EXPECT_NEAR(warm.objective, cold.objective, 1e-12 * (1.0 + std::abs(cold.objective)));
    EXPECT_LE((warm.x - cold.x).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + cold.x.cwiseAbs().maxCoeff()));
    changes += previous.rows != warm.active.rows || previous.bounds != warm.active.bounds;
  }
  // The sequence exercises the warm start's additions and drops, not only correct guesses.
  EXPECT_GE(changes, 10);
}

}  // namespace
}  // namespace wbc::qp
