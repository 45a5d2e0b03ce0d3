// wbcd-sim run SCENARIO.yaml --out DIR [--set key=value ...]
//
// Runs wbc::Controller on the Bullet simulation backend in lockstep for the scenario (flat-ground
// straight drive only for now) and writes DIR/timeseries.csv, DIR/summary.json and the gnuplot
// figures. Exit 0 on a completed run (even if the robot fell: see summary.json), 1 on a bad
// command line or configuration (one line on stderr), 2 if the loop broke (backend refused I/O
// or the state became non-finite).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "daemon/config/config.h"
#include "sim_backend/closed_loop.h"
#include "tools/sim/scenario.h"
#include "tools/sim/sim_report.h"
#include "wbc/errors.h"

namespace {

/// docs/robot-model.md: base height with the nominal posture and the wheels on the ground [m].
constexpr double kStandingBaseHeightM = 0.5785;

constexpr const char* kUsage = "usage: wbcd-sim run SCENARIO.yaml --out DIR [--set key=value ...]";

int Run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] != "run") throw wbc::ConfigError(kUsage);
  std::string scenario_path, out_dir;
  std::vector<std::string> overrides;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--out" || args[i] == "--set") {
      if (i + 1 >= args.size()) throw wbc::ConfigError(args[i] + " needs a value; " + kUsage);
      (args[i] == "--out" ? out_dir : overrides.emplace_back()) = args[i + 1];
      ++i;
    } else if (scenario_path.empty() && args[i].rfind("--", 0) != 0) {
      scenario_path = args[i];
    } else {
      throw wbc::ConfigError("unexpected argument " + args[i] + "; " + kUsage);
    }
  }
  if (scenario_path.empty() || out_dir.empty()) throw wbc::ConfigError(kUsage);

  const wbcd::sim::Scenario scenario = wbcd::sim::LoadScenario(scenario_path, overrides);
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(scenario.controller_config);
  const wbc::Model& model = robot.model;

  wbcd::sim::ClosedLoopSetup setup;
  setup.controller.config = robot.config.controller;
  setup.controller.wheel_radius_m = robot.config.robot.wheel_radius_m;
  setup.controller.end_effector_frame = robot.config.robot.end_effector_frame;
  setup.controller.control_period_s = robot.config.control_period_s;
  setup.nominal_posture = robot.config.robot.nominal_posture;
  setup.backend.initial_q = model.NeutralConfiguration();
  setup.backend.initial_q(2) = kStandingBaseHeightM;
  setup.backend.initial_q.tail(model.num_joints()) = robot.config.robot.nominal_posture;
  setup.backend.world.time_step_s = robot.config.control_period_s;
  setup.backend.world.wheel_radius_m = robot.config.robot.wheel_radius_m;
  setup.backend.world.wheel_friction = scenario.wheel_friction;
  setup.backend.world.wheel_rolling_friction = scenario.wheel_rolling_friction;
  setup.drive.speed_m_s = scenario.speed_m_s;
  setup.drive.accel_m_s2 = scenario.accel_m_s2;

  wbcd::sim::ClosedLoop loop(model, setup);
  wbcd::sim::SimReport report(out_dir);
  const long steps = std::lround(scenario.duration_s / robot.config.control_period_s);
  wbcd::sim::TickRecord record;
  int code = 0;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    if (!loop.Step(&record)) {
      std::fprintf(stderr, "wbcd-sim: closed loop broke at t = %.3f s\n", record.t_s);
      code = 2;
      break;
    }
    report.Add(record);
    if (report.fell()) {
      std::fprintf(stderr, "wbcd-sim: the robot fell at t = %.3f s; run stopped\n", record.t_s);
      break;
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string summary = report.Finish(loop.backend().world().time_s(), wall_s,
                                            loop.backend().torque_limit_clamps(), scenario.file);
  std::fputs(summary.c_str(), stdout);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const wbc::ConfigError& e) {
    std::fprintf(stderr, "wbcd-sim: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbcd-sim: error: %s\n", e.what());
    return 1;
  }
}
