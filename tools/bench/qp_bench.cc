// QP benchmarks (docs/benchmarks.md, "QP solvers") on the controller's own QPs: the corpus of
// test/data/qp_corpus/ (22 Jacobi-scaled torques, 0 equalities, 60 two-sided rows, 22 two-sided
// bounds; dumped from wbcd-sim's door and wall missions, docs/qp.md "The controller's problem").
//
// BM_QpActiveSetCold: every corpus problem (both folders) solved from scratch, in turn; with
//   spread_only:1 only the spread folder (every N-th tick of both missions: the mix of the
//   missions' ticks, where the door release's consecutive ticks weigh 56 of 88 in the corpus).
// BM_QpActiveSetWarm: the consecutive ticks through the door release, each warm-started from the
//   previous tick's active set, as the controller's tick does.
// The first argument is ActiveSetSettings::unconstrained_fast_path (0 off, 1 on), so that the fast
// path is measured against the path without it in the same run.
// BM_QpIpopt: the reference solver on a fixed subset of the corpus (it takes milliseconds).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "tools/qp/qp_corpus.h"
#include "wbc/qp/active_set_solver.h"
#include "wbc/qp/ipopt_solver.h"

namespace {

using wbc::qp::ActiveSetSettings;
using wbc::qp::ActiveSetSolver;
using wbc::qp::IpoptSolver;
using wbc::qp::QpDimensions;
using wbc::qp::QpProblem;
using wbc::qp::QpResult;
using wbc::qp::QpStatus;
using wbc::qp::testing::CorpusQp;
using wbc::qp::testing::LoadQpCorpus;

// Problems of the corpus the Ipopt benchmark solves (evenly spaced over it), each once per
// repetition: about 0.5 s per repetition at Ipopt's ~15 ms a solve.
constexpr int kIpoptSubset = 32;

std::vector<QpProblem> Problems(const std::vector<CorpusQp>& corpus) {
  std::vector<QpProblem> problems;
  problems.reserve(corpus.size());
  for (const CorpusQp& c : corpus) problems.push_back(c.problem);
  return problems;
}

const std::vector<QpProblem>& DoorRelease() {
  static const std::vector<QpProblem> problems = Problems(
      LoadQpCorpus(std::string(WBCD_SOURCE_DIR) + "/" + wbc::qp::testing::kCorpusDoorReleaseDir));
  return problems;
}

const std::vector<QpProblem>& Spread() {
  static const std::vector<QpProblem> problems = Problems(
      LoadQpCorpus(std::string(WBCD_SOURCE_DIR) + "/" + wbc::qp::testing::kCorpusSpreadDir));
  return problems;
}

const std::vector<QpProblem>& WholeCorpus() {
  static const std::vector<QpProblem> problems = [] {
    std::vector<QpProblem> all = Spread();
    const std::vector<QpProblem>& release = DoorRelease();
    all.insert(all.end(), release.begin(), release.end());
    return all;
  }();
  return problems;
}

ActiveSetSettings FastPath(const benchmark::State& state) {
  ActiveSetSettings settings;
  settings.unconstrained_fast_path = state.range(0) != 0;
  return settings;
}

// Per-solve averages: QP iterations, and the fraction of solves with an active constraint.
void SetCounters(benchmark::State& state, long iterations, long active) {
  state.counters["qp_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  state.counters["active_fraction"] =
      benchmark::Counter(static_cast<double>(active), benchmark::Counter::kAvgIterations);
}

void BM_QpActiveSetCold(benchmark::State& state) {
  const std::vector<QpProblem>& corpus = state.range(1) != 0 ? Spread() : WholeCorpus();
  const QpDimensions dims = corpus.front().dims();
  ActiveSetSolver solver(dims, FastPath(state));
  QpResult result(dims);
  std::size_t i = 0;
  long iterations = 0;
  long active = 0;
  for (auto _ : state) {
    const QpStatus status = solver.Solve(corpus[i], &result);
    if (status != QpStatus::kOptimal) state.SkipWithError("not optimal");
    iterations += result.iterations;
    active += result.active.size() > 0;
    i = (i + 1) % corpus.size();
  }
  SetCounters(state, iterations, active);
  state.SetLabel(std::to_string(corpus.size()) + " corpus QPs");
}
BENCHMARK(BM_QpActiveSetCold)
    ->ArgNames({"fast_path", "spread_only"})
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

// The door release tick by tick, each solve warm-started from the previous one's active set (the
// controller's warm_ = result_.active). The sequence wraps around: its first tick is warm-started
// from the last one's set, a guess one window old, once per pass.
void BM_QpActiveSetWarm(benchmark::State& state) {
  const std::vector<QpProblem>& ticks = DoorRelease();
  const QpDimensions dims = ticks.front().dims();
  ActiveSetSolver solver(dims, FastPath(state));
  QpResult result(dims);
  solver.Solve(ticks.back(), &result);
  std::size_t i = 0;
  long iterations = 0;
  long active = 0;
  for (auto _ : state) {
    // The guess aliases the result: allowed (ActiveSetSolver::SolveWarm).
    const QpStatus status = solver.SolveWarm(ticks[i], result.active, &result);
    if (status != QpStatus::kOptimal) state.SkipWithError("not optimal");
    iterations += result.iterations;
    active += result.active.size() > 0;
    i = (i + 1) % ticks.size();
  }
  SetCounters(state, iterations, active);
  state.SetLabel(std::to_string(ticks.size()) + " consecutive door-release ticks");
}
BENCHMARK(BM_QpActiveSetWarm)->ArgName("fast_path")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_QpIpopt(benchmark::State& state) {
  const std::vector<QpProblem>& corpus = WholeCorpus();
  std::vector<const QpProblem*> subset;
  for (int k = 0; k < kIpoptSubset; ++k) {
    subset.push_back(&corpus[static_cast<std::size_t>(k) * corpus.size() / kIpoptSubset]);
  }
  const QpDimensions dims = corpus.front().dims();
  IpoptSolver solver(dims);
  QpResult result(dims);
  std::size_t i = 0;
  for (auto _ : state) {
    const QpStatus status = solver.Solve(*subset[i], &result);
    if (status != QpStatus::kOptimal) state.SkipWithError("not optimal");
    i = (i + 1) % subset.size();
  }
  state.SetLabel(std::to_string(kIpoptSubset) + " corpus QPs, evenly spaced");
}
BENCHMARK(BM_QpIpopt)->Iterations(kIpoptSubset)->Unit(benchmark::kMicrosecond);

}  // namespace
