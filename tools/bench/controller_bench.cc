// BM_ControllerTick: one wbc::Controller::Update on TowrISIR (28 DOF, the stack of
// config/wbcd.yaml: CoM, wheels, end effector and posture, the wheel impedance torque, all
// constraints, 4 wheels in contact), per formulation, at states that change slowly from tick to
// tick as in the loop. Counters: p50_us and p99_us of the tick over all iterations, and the mean
// time per stage.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "daemon/config/config.h"
#include "wbc/controller/controller.h"
#include "wbc/dynamics/standing_posture.h"

namespace {

double SteadyNow() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void BM_ControllerTick(benchmark::State& bench, wbc::Formulation formulation,
                       bool reference_tick = false) {
  const wbcd::LoadedRobot robot =
      wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml");
  wbc::ControllerSetup setup;
  setup.config = robot.config.controller;
  setup.config.formulation = formulation;
  setup.wheel_radius_m = robot.config.robot.wheel_radius_m;
  setup.end_effector_frame = robot.config.robot.end_effector_frame;
  setup.clock = &SteadyNow;
  setup.reference_tick = reference_tick;
  wbc::Controller controller(robot.model, setup);
  wbc::ControllerState state = controller.MakeState();
  state.q = wbc::StandingConfiguration(robot.model, robot.config.robot.nominal_posture,
                                       robot.config.robot.wheel_radius_m);
  wbc::ControllerReference ref = controller.MakeReference();
  ref.posture = robot.config.robot.nominal_posture;
  ref.p_WG = Eigen::Vector3d(0.0, 0.0, 0.4735);
  ref.v_WG = Eigen::Vector3d(1.0, 0.0, 0.0);
  ref.qd_wheel.setConstant(10.0);
  ref.p_WE = Eigen::Vector3d(0.9, -0.3, 0.7);
  wbc::ControllerOutput out = controller.MakeOutput();
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1e-3);

  std::vector<double> ticks;
  ticks.reserve(1 << 20);
  wbc::StageTimes sum;
  int failures = 0;
  double iterations = 0.0;
  double active = 0.0;
  for (auto _ : bench) {
    for (int i = 0; i < robot.model.nv(); ++i) state.v(i) = 0.05 + noise(rng);
    controller.Update(state, ref, &out);
    if (out.status != wbc::ControllerStatus::kOk) ++failures;
    iterations += out.qp_iterations;
    active += out.qp_active_constraints;
    if (ticks.size() < ticks.capacity()) ticks.push_back(out.times.total);
    sum.dynamics += out.times.dynamics;
    sum.projections += out.times.projections;
    sum.cost += out.times.cost;
    sum.qp += out.times.qp;
  }
  std::sort(ticks.begin(), ticks.end());
  const auto percentile = [&](double p) {
    return ticks.empty() ? 0.0 : ticks[static_cast<std::size_t>(p * (ticks.size() - 1))] * 1e6;
  };
  const double n = static_cast<double>(bench.iterations());
  bench.counters["p50_us"] = percentile(0.50);
  bench.counters["p99_us"] = percentile(0.99);
  bench.counters["dynamics_us"] = sum.dynamics / n * 1e6;
  bench.counters["projections_us"] = sum.projections / n * 1e6;
  bench.counters["cost_constraints_us"] = sum.cost / n * 1e6;
  bench.counters["qp_us"] = sum.qp / n * 1e6;
  bench.counters["failures"] = failures;
  bench.counters["qp_iterations"] = iterations / n;
  bench.counters["qp_active"] = active / n;
}

BENCHMARK_CAPTURE(BM_ControllerTick, nullspace_opspace, wbc::Formulation::kNullspaceOpspace)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerTick, nullspace_jointspace, wbc::Formulation::kNullspaceJointspace)
    ->Unit(benchmark::kMicrosecond);
// The two null-space formulations with the reference tick (ControllerSetup::reference_tick: the
// tick before its speed-ups), for the before/after of docs/benchmarks.md in one run.
BENCHMARK_CAPTURE(BM_ControllerTick, nullspace_opspace_reference,
                  wbc::Formulation::kNullspaceOpspace, true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerTick, nullspace_jointspace_reference,
                  wbc::Formulation::kNullspaceJointspace, true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerTick, weighted, wbc::Formulation::kWeighted)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerTick, hierarchical, wbc::Formulation::kHierarchical)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
