// wbcd-sim run SCENARIO.yaml --out DIR [--set key=value ...]
//
// Runs wbc::Controller on the Bullet simulation backend for the scenario's mission (drive, door,
// wall; config/scenarios/) and writes DIR/timeseries.csv, DIR/summary.json and the gnuplot
// figures. Lockstep (as fast as possible) unless the scenario says `realtime: true`, which paces
// one tick per control period on CLOCK_MONOTONIC. Exit 0 on a completed run (even if the robot
// fell: see summary.json); 2 on a bad command line; 1 with one line on stderr on a bad
// configuration, or when the loop broke (the backend refused I/O or the state became
// non-finite): a run that did not complete is an error, and it writes no summary
// (timeseries.csv keeps the ticks before). docs/tools.md: the command-line convention.

#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "common/command_line.h"
#include "daemon/config/config.h"
#include "daemon/config/controller_setup.h"
#include "planner/door_plan.h"
#include "planner/wall_plan.h"
#include "scenario/closed_loop.h"
#include "scenario/scenario.h"
#include "scenario/scenario_loop.h"
#include "scenario/standing_robot.h"
#include "sim_backend/world_objects.h"
#include "tools/sim/sim_report.h"
#include "wbc/errors.h"

namespace {

// Sleeps until `deadline` on CLOCK_MONOTONIC (absolute: no drift from the loop's own time).
void SleepUntil(const timespec& deadline) {
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) != 0) {
  }
}

// Test hook (sim_tool_test, docs/simulation.md): WBCD_SIM_TEST_BREAK_AT_TICK=K makes tick K
// count as a broken loop, the one outcome that a valid model and scenario cannot produce on
// demand. -1 when unset.
long TestBreakTick() {
  const char* text = std::getenv("WBCD_SIM_TEST_BREAK_AT_TICK");
  if (text == nullptr) return -1;
  char* end = nullptr;
  const long tick = std::strtol(text, &end, 10);
  if (*text == '\0' || *end != '\0' || tick < 0) {
    throw wbc::ConfigError(
        std::string("WBCD_SIM_TEST_BREAK_AT_TICK: expected a tick number, got '") + text + "'");
  }
  return tick;
}

// One line on stderr, rewritten in place, while a run goes (docs/tools.md, "Progress"): the
// simulated time, the real-time factor so far and the wall time left. Only on a terminal: in a
// pipe or a log (scripts/missions, the tests) it prints nothing. It reads the host clock for
// the display only; the simulation never sees it.
class ProgressLine {
 public:
  explicit ProgressLine(double duration_s)
      : on_(isatty(STDERR_FILENO) != 0),
        duration_s_(duration_s),
        start_(std::chrono::steady_clock::now()),
        last_(start_) {}
  void Update(double t_s) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200)) return;  // 5 Hz: cheap, and readable
    last_ = now;
    const double wall_s = std::chrono::duration<double>(now - start_).count();
    const double factor = wall_s > 0.0 ? t_s / wall_s : 0.0;
    const double left_s = factor > 0.0 ? (duration_s_ - t_s) / factor : 0.0;
    std::fprintf(stderr,
                 "\rwbcd-sim: t %.1f of %.1f s (%.0f %%), %.1fx real time, %.0f s left\033[K", t_s,
                 duration_s_, 100.0 * t_s / duration_s_, factor, left_s);
    std::fflush(stderr);
    shown_ = true;
  }
  /// Clears the line (before the summary, an error or the end).
  void Done() {
    if (shown_) std::fputs("\r\033[K", stderr);
    shown_ = false;
  }
  ~ProgressLine() { Done(); }

 private:
  bool on_;
  double duration_s_;
  std::chrono::steady_clock::time_point start_, last_;
  bool shown_ = false;
};

timespec AddNs(timespec t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
  return t;
}

int Run(int argc, char** argv) {
  std::string scenario_path, out_dir, dump_dir;
  std::vector<std::string> overrides;
  double dump_every = 1.0;
  wbcd::cli::CommandSet tool(
      "wbcd-sim",
      "Runs wbc::Controller on the Bullet simulation backend in closed loop (docs/simulation.md).");
  wbcd::cli::CommandLine& run = tool.Add(
      "run", "SCENARIO.yaml --out DIR [--set KEY=VALUE ...]",
      "run a scenario's mission (drive, door, wall: config/scenarios/) and write "
      "DIR/timeseries.csv, DIR/summary.json and the figures; lockstep (as fast as possible) "
      "unless the scenario says realtime: true");
  run.Positional("SCENARIO.yaml", &scenario_path, "the scenario file (config/scenarios/)");
  run.Text("--out", "DIR", &out_dir, "the output directory (created when missing)");
  run.Require("--out");
  run.List("--set", "KEY=VALUE", &overrides,
           "set a key of the scenario, validated like the file: list entries as key[N], keys "
           "the file leaves out are added (e.g. --set world.bumps[1].height_m=0.08, --set "
           "plant.payload_mass_kg=2); config.KEY reaches the controller configuration, existing "
           "keys only (repeatable)");
  run.Text("--dump-qp", "DIR", &dump_dir,
           "write the controller's QP of every N-th tick (--every) as DIR/tick_K.qp, the "
           "instance format of wbcd-qp (docs/qp.md), for offline re-solves and benchmarks; ticks "
           "whose controller fell back before its QP write none");
  run.Number("--every", "N", &dump_every, "with --dump-qp: every N-th tick, from tick 0 (1)");
  tool.Epilog(
      "exit status: 0 on a completed run (even if the robot fell: see summary.json); 1 for a bad "
      "scenario or configuration, or when the loop broke (no summary written); 2 for a bad "
      "command line.");
  std::string command;
  if (tool.Parse(argc, argv, &command) != wbcd::cli::Outcome::kRun) return 0;
  const long break_tick = TestBreakTick();
  const long every = std::lround(dump_every);
  if (static_cast<double>(every) != dump_every) {
    std::fprintf(stderr, "wbcd-sim: --every %g: expected a whole number of ticks\n", dump_every);
    return 2;
  }
  if (!dump_dir.empty()) std::filesystem::create_directories(dump_dir);

  const wbcd::sim::Scenario scenario = wbcd::sim::LoadScenario(scenario_path, overrides);
  const wbcd::LoadedRobot robot =
      wbcd::LoadConfigAndModel(scenario.controller_config, nullptr, scenario.config_overrides);
  const wbc::Model& model = robot.model;

  const wbcd::sim::ClosedLoopSetup setup = wbcd::sim::ScenarioLoopSetup(
      scenario, model, wbcd::ControllerSetupFrom(robot.config), robot.config.robot.nominal_posture,
      robot.config.robot.wheel_radius_m, robot.config.control_period_s);
  wbcd::sim::ClosedLoop loop(model, setup);
  wbcd::sim::ReportSetup report_setup;
  report_setup.phase_names = loop.mission().plan().PhaseNames();
  report_setup.contact_window = loop.mission().plan().ContactWindow();
  report_setup.wall_force_min_n = scenario.wall_force_min_n;
  report_setup.wall_force_max_n = scenario.wall_force_max_n;
  report_setup.mission = wbcd::sim::ToString(scenario.mission);
  report_setup.judge_targets = true;
  report_setup.contact_object = static_cast<int>(
      scenario.mission == wbcd::sim::MissionKind::kDoor   ? wbcd::sim::ContactObject::kDoor
      : scenario.mission == wbcd::sim::MissionKind::kWall ? wbcd::sim::ContactObject::kWall
                                                          : wbcd::sim::ContactObject::kNone);
  wbcd::sim::SimReport report(out_dir, report_setup);
  const long steps = std::lround(scenario.duration_s / robot.config.control_period_s);
  const long period_ns = std::lround(robot.config.control_period_s * 1e9);
  wbcd::sim::TickRecord record;
  const auto start = std::chrono::steady_clock::now();
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  ProgressLine progress(scenario.duration_s);
  for (long k = 0; k < steps; ++k) {
    if (scenario.realtime) {
      next = AddNs(next, period_ns);
      SleepUntil(next);
      // A late tick moves the schedule instead of being caught up by a burst of ticks.
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      if (now.tv_sec > next.tv_sec || (now.tv_sec == next.tv_sec && now.tv_nsec > next.tv_nsec)) {
        next = now;
      }
    }
    if (k == break_tick || !loop.Step(&record)) {
      progress.Done();
      // No summary (and no plots, whose gnuplot warnings would add lines on stderr): the run
      // did not complete. A summary.json of an earlier run in DIR would pass for this one.
      std::error_code ignored;
      std::filesystem::remove(std::filesystem::path(out_dir) / "summary.json", ignored);
      std::fprintf(stderr,
                   "wbcd-sim: closed loop broke at t = %.3f s (the backend refused I/O or the "
                   "state became non-finite); run not completed, no summary written\n",
                   k == 0 ? 0.0 : record.t_s);
      return 1;
    }
    report.Add(record);
    // The QP of this tick (solved or failed); a tick that fell back before its QP has none.
    if (!dump_dir.empty() && k % every == 0 &&
        (record.status == wbc::ControllerStatus::kOk ||
         record.status == wbc::ControllerStatus::kQpFailed)) {
      char name[32];
      std::snprintf(name, sizeof name, "tick_%06ld.qp", k);
      loop.controller().WriteLastQp((std::filesystem::path(dump_dir) / name).string());
    }
    progress.Update(record.t_s);
    if (report.fell()) {
      progress.Done();
      std::fprintf(stderr, "wbcd-sim: the robot fell at t = %.3f s; run stopped\n", record.t_s);
      break;
    }
  }
  progress.Done();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string summary = report.Finish(loop.backend().world().time_s(), wall_s,
                                            loop.backend().torque_limit_clamps(), scenario.file);
  std::fputs(summary.c_str(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return wbcd::cli::Main("wbcd-sim", [&] { return Run(argc, argv); });
}
