// BM_ControllerTick: one wbc::Controller::Update on TowrISIR (28 DOF, the stack of
// config/wbcd.yaml: CoM, wheels, end effector and posture, all constraints, 4 wheels in
// contact), per formulation, at synthetic states near the nominal stance that change slightly
// from tick to tick. BM_ControllerTickDoor: the same on the door mission's recorded ticks (the
// states and references the closed loop of config/scenarios/door.yaml gave the controller, every
// tick of its 10 s, replayed in order): the real problem, with its phases (drive, push, release).
// Counters: p50_us and p99_us of the tick over all iterations, the mean time per stage, the mean
// QP iterations and active constraints.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "daemon/config/config.h"
#include "daemon/config/controller_setup.h"
#include "scenario/closed_loop.h"
#include "scenario/scenario.h"
#include "scenario/scenario_loop.h"
#include "wbc/controller/controller.h"
#include "wbc/dynamics/standing_posture.h"

namespace {

double SteadyNow() noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Per-tick statistics of a benchmark's Updates, written as its counters.
class TickStats {
 public:
  TickStats() { ticks_.reserve(1 << 20); }
  void Add(const wbc::ControllerOutput& out) {
    if (out.status != wbc::ControllerStatus::kOk) ++failures_;
    iterations_ += out.qp_iterations;
    active_ += static_cast<double>(out.qp_active_constraints);
    if (ticks_.size() < ticks_.capacity()) ticks_.push_back(out.times.total);
    sum_.dynamics += out.times.dynamics;
    sum_.projections += out.times.projections;
    sum_.cost += out.times.cost;
    sum_.qp += out.times.qp;
  }
  void Report(benchmark::State& bench) {
    std::sort(ticks_.begin(), ticks_.end());
    const auto percentile = [&](double p) {
      return ticks_.empty() ? 0.0 : ticks_[static_cast<std::size_t>(p * (ticks_.size() - 1))] * 1e6;
    };
    const double n = static_cast<double>(bench.iterations());
    bench.counters["p50_us"] = percentile(0.50);
    bench.counters["p99_us"] = percentile(0.99);
    bench.counters["dynamics_us"] = sum_.dynamics / n * 1e6;
    bench.counters["projections_us"] = sum_.projections / n * 1e6;
    bench.counters["cost_constraints_us"] = sum_.cost / n * 1e6;
    bench.counters["qp_us"] = sum_.qp / n * 1e6;
    bench.counters["failures"] = failures_;
    bench.counters["qp_iterations"] = iterations_ / n;
    bench.counters["qp_active"] = active_ / n;
  }

 private:
  std::vector<double> ticks_;
  wbc::StageTimes sum_;
  int failures_ = 0;
  double iterations_ = 0.0;
  double active_ = 0.0;
};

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

  TickStats stats;
  for (auto _ : bench) {
    for (int i = 0; i < robot.model.nv(); ++i) state.v(i) = 0.05 + noise(rng);
    controller.Update(state, ref, &out);
    stats.Add(out);
  }
  stats.Report(bench);
}

// The door mission's controller inputs, recorded once from its closed loop (lockstep, ideal
// sensors: deterministic), before any timing.
struct RecordedTicks {
  std::vector<wbc::ControllerState> states;
  std::vector<wbc::ControllerReference> references;
};

const RecordedTicks& DoorTicks() {
  static const RecordedTicks ticks = [] {
    const wbcd::sim::Scenario scenario =
        wbcd::sim::LoadScenario(std::string(WBCD_SOURCE_DIR) + "/config/scenarios/door.yaml", {});
    const wbcd::LoadedRobot robot =
        wbcd::LoadConfigAndModel(scenario.controller_config, nullptr, scenario.config_overrides);
    const wbcd::sim::ClosedLoopSetup setup = wbcd::sim::ScenarioLoopSetup(
        scenario, robot.model, wbcd::ControllerSetupFrom(robot.config),
        robot.config.robot.nominal_posture, robot.config.robot.wheel_radius_m,
        robot.config.control_period_s);
    wbcd::sim::ClosedLoop loop(robot.model, setup);
    RecordedTicks t;
    wbcd::sim::TickRecord rec;
    const long steps = std::lround(scenario.duration_s / robot.config.control_period_s);
    for (long k = 0; k < steps && loop.Step(&rec); ++k) {
      t.states.push_back(loop.last_state());
      t.references.push_back(loop.last_reference());
    }
    return t;
  }();
  return ticks;
}

void BM_ControllerTickDoor(benchmark::State& bench, wbc::Formulation formulation,
                           bool reference_tick = false) {
  const RecordedTicks& door = DoorTicks();
  const wbcd::LoadedRobot robot =
      wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml");
  wbc::ControllerSetup setup = wbcd::ControllerSetupFrom(robot.config);
  setup.config.formulation = formulation;
  setup.clock = &SteadyNow;
  setup.reference_tick = reference_tick;
  wbc::Controller controller(robot.model, setup);
  wbc::ControllerOutput out = controller.MakeOutput();
  TickStats stats;
  std::size_t k = 0;
  for (auto _ : bench) {
    controller.Update(door.states[k], door.references[k], &out);
    stats.Add(out);
    if (++k == door.states.size()) {
      k = 0;
      controller.Reset();  // the replay starts over: no warm start from the mission's end
    }
  }
  stats.Report(bench);
  bench.counters["recorded_ticks"] = static_cast<double>(door.states.size());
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

BENCHMARK_CAPTURE(BM_ControllerTickDoor, nullspace_opspace, wbc::Formulation::kNullspaceOpspace)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerTickDoor, nullspace_jointspace,
                  wbc::Formulation::kNullspaceJointspace)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerTickDoor, nullspace_opspace_reference,
                  wbc::Formulation::kNullspaceOpspace, true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerTickDoor, nullspace_jointspace_reference,
                  wbc::Formulation::kNullspaceJointspace, true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerTickDoor, weighted, wbc::Formulation::kWeighted)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerTickDoor, hierarchical, wbc::Formulation::kHierarchical)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
