// BM_ClosedLoopTick: one tick of the simulated closed loop as wbcd-sim runs it (sensor read,
// mission references with the arm IK, wbc::Controller::Update, one Bullet step of 1 ms), the
// robot driving straight at 1 m/s on flat ground. Counter realtime_factor = 1 ms / mean tick:
// the issue-6 target is >= 3 on the 2-core CI machine (docs/benchmarks.md). The first 500 ticks
// (Bullet growing its solver arrays, the ramp to cruise speed) run before the timing.

#include <benchmark/benchmark.h>

#include "daemon/config/config.h"
#include "daemon/config/controller_setup.h"
#include "scenario/closed_loop.h"
#include "wbc/dynamics/standing_posture.h"

namespace {

void BM_ClosedLoopTick(benchmark::State& bench) {
  const wbcd::LoadedRobot robot =
      wbcd::LoadConfigAndModel(std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml");
  wbcd::sim::ClosedLoopSetup setup;
  setup.controller = wbcd::ControllerSetupFrom(robot.config);
  setup.nominal_posture = robot.config.robot.nominal_posture;
  setup.backend.initial_q = wbc::StandingConfiguration(
      robot.model, robot.config.robot.nominal_posture, robot.config.robot.wheel_radius_m);
  setup.backend.world.wheel_radius_m = robot.config.robot.wheel_radius_m;
  setup.drive.speed_m_s = 1.0;
  setup.drive.accel_m_s2 = 2.0;
  wbcd::sim::ClosedLoop loop(robot.model, setup);
  wbcd::sim::TickRecord record;
  for (int k = 0; k < 500; ++k) loop.Step(&record);
  int broken = 0;
  for (auto _ : bench) {
    if (!loop.Step(&record)) ++broken;
  }
  bench.counters["broken_ticks"] = broken;
  bench.counters["realtime_factor"] = benchmark::Counter(
      1e-3 * static_cast<double>(bench.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopTick)->Unit(benchmark::kMicrosecond)->Iterations(5000);

}  // namespace
