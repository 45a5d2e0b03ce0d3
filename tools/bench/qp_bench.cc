// QP benchmarks (docs/benchmarks.md) on the controller-shaped family (22 variables, 12 equalities,
// 100 two-sided rows, bounds): the active-set solver cold and warm-started, and Ipopt.
//
// Argument 0: the test family (seeds 0..63, half with active constraints at the optimum);
// argument 1: only the problems with active constraints (the harder half).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tools/qp/random_qp.h"
#include "wbc/qp/active_set_solver.h"
#include "wbc/qp/ipopt_solver.h"

namespace {

using wbc::qp::ActiveSetSolver;
using wbc::qp::IpoptSolver;
using wbc::qp::QpProblem;
using wbc::qp::QpResult;
using wbc::qp::QpStatus;
using wbc::qp::testing::kControllerDims;

constexpr int kFamilySize = 64;

std::vector<QpProblem> Family(bool active_only) {
  std::vector<QpProblem> family;
  for (std::uint64_t seed = 0; family.size() < kFamilySize; ++seed) {
    if (active_only && seed % 2 == 0) continue;
    family.push_back(wbc::qp::testing::MakeControllerQp(seed));
  }
  return family;
}

const char* FamilyLabel(bool active_only) { return active_only ? "active-only" : "mixed"; }

void BM_QpActiveSetCold(benchmark::State& state) {
  const bool active_only = state.range(0) != 0;
  const std::vector<QpProblem> family = Family(active_only);
  ActiveSetSolver solver(kControllerDims);
  QpResult result(kControllerDims);
  std::size_t i = 0;
  long iterations = 0;
  for (auto _ : state) {
    const QpStatus status = solver.Solve(family[i], &result);
    if (status != QpStatus::kOptimal) state.SkipWithError("not optimal");
    iterations += result.iterations;
    i = (i + 1) % family.size();
  }
  state.counters["qp_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  state.SetLabel(FamilyLabel(active_only));
}
BENCHMARK(BM_QpActiveSetCold)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A control loop: each of 8 base problems with active constraints drifts slowly (g and the row
// bounds follow sinusoids of period 1000 ticks, amplitude 5% of their scale) and every tick is
// warm-started from the same base's previous active set.
// Arg: the period of the drift in ticks. 1000 is a slowly changing loop (the active set rarely
// changes), 50 a fast one that exercises additions and drops of the warm start.
void BM_QpActiveSetWarm(benchmark::State& state) {
  constexpr int kBases = 8;
  const int kPeriod = static_cast<int>(state.range(0));
  constexpr double kAmplitude = 0.05;
  std::vector<QpProblem> base;
  for (std::uint64_t seed = 1; base.size() < kBases; seed += 2) {
    base.push_back(wbc::qp::testing::MakeControllerQp(seed));
  }
  // Precomputed trajectories so the timed loop only copies vectors.
  const int n = kControllerDims.num_vars;
  const int m = kControllerDims.num_ineq;
  std::vector<Eigen::MatrixXd> g(kBases), l(kBases), u(kBases);
  for (int b = 0; b < kBases; ++b) {
    const double g_scale = base[b].g.cwiseAbs().maxCoeff();
    g[b].resize(n, kPeriod);
    l[b].resize(m, kPeriod);
    u[b].resize(m, kPeriod);
    for (int k = 0; k < kPeriod; ++k) {
      const double phase = 2.0 * std::numbers::pi * k / kPeriod;
      for (int j = 0; j < n; ++j) {
        g[b](j, k) = base[b].g(j) + kAmplitude * g_scale * std::sin(phase + j);
      }
      for (int i = 0; i < m; ++i) {
        const double shift = kAmplitude * std::cos(phase + 0.37 * i);
        l[b](i, k) = base[b].lA(i) + shift;
        u[b](i, k) = base[b].uA(i) + shift;
      }
    }
  }
  std::vector<ActiveSetSolver> solvers(kBases, ActiveSetSolver(kControllerDims));
  std::vector<QpResult> results(kBases, QpResult(kControllerDims));
  for (int b = 0; b < kBases; ++b) solvers[b].Solve(base[b], &results[b]);
  long tick = 0;
  long iterations = 0;
  for (auto _ : state) {
    const int b = static_cast<int>(tick % kBases);
    const int k = static_cast<int>((tick / kBases) % kPeriod);
    QpProblem& p = base[b];
    p.g = g[b].col(k);
    p.lA = l[b].col(k);
    p.uA = u[b].col(k);
    const QpStatus status = solvers[b].SolveWarm(p, results[b].active, &results[b]);
    if (status != QpStatus::kOptimal) state.SkipWithError("not optimal");
    iterations += results[b].iterations;
    ++tick;
  }
  state.counters["qp_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_QpActiveSetWarm)->Arg(1000)->Arg(50)->Unit(benchmark::kMicrosecond);

void BM_QpIpopt(benchmark::State& state) {
  const bool active_only = state.range(0) != 0;
  const std::vector<QpProblem> family = Family(active_only);
  IpoptSolver solver(kControllerDims);
  QpResult result(kControllerDims);
  std::size_t i = 0;
  for (auto _ : state) {
    const QpStatus status = solver.Solve(family[i], &result);
    if (status != QpStatus::kOptimal) state.SkipWithError("not optimal");
    i = (i + 1) % family.size();
  }
  state.SetLabel(FamilyLabel(active_only));
}
BENCHMARK(BM_QpIpopt)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
