// wbcd --config FILE [--set key=value ...] [--duration S] [--autostart] [--sim-world SCENARIO]
// wbcd --check --config FILE [...]: load and cross-check everything, then exit (config_check.h)
//
// The whole-body control daemon (docs/daemon.md). Threads: this main thread (start-up, signals,
// sd_notify READY and WATCHDOG), the RT thread (RtLoop: read -> estimate -> controller ->
// safety -> write at control_period_s) and the LCM thread (LcmBridge). Backend from config:
// `sim` (Bullet, lockstep, paced by the RT loop; flat ground, or the world, sensors and
// actuators of a wbcd-sim scenario file with --sim-world); `can` drives the CAN map's nodes
// (docs/can.md).
//
// Exit codes (docs/tools.md): 0 after SIGTERM, SIGINT or --duration (damping phase, then torque
// off); 1 for a bad configuration or real-time set-up; 2 for a bad command line (one line on
// stderr).

#include <pthread.h>
#include <signal.h>

#include <cerrno>
#include <cstdio>
#include <exception>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/command_line.h"
#include "common/tsan_lcm_suppressions.h"
#include "daemon/backend_factory.h"
#include "daemon/config/config.h"
#include "daemon/config_check.h"
#include "daemon/lcm_bridge.h"
#include "daemon/rt_loop.h"
#include "daemon/rt_setup.h"
#include "daemon/sd_notify.h"
#include "wbc/errors.h"

namespace {

// How often the main thread looks at signals, the heartbeat and the clock [ms].
constexpr long kMainPollMs = 10;

struct Args : wbcd::cli::SharedOptions {
  bool autostart = false;
  bool check = false;
};

int Run(int argc, char** argv) {
  Args args;
  wbcd::cli::CommandLine line(
      "wbcd", "--config FILE [options]",
      "The whole-body control daemon (docs/daemon.md): the real-time loop on the backend of the "
      "configuration (sim: Bullet, lockstep; can: SocketCAN), LCM in and out, systemd's "
      "notifications and watchdog.");
  wbcd::cli::AddSharedOptions(&line, &args);
  line.Flag("--autostart", &args.autostart,
            "ENABLE right after start-up, without an operator's request (the demo and tests); "
            "default: wait for wbcd-cmd enable");
  line.Flag("--check", &args.check,
            "load and cross-check everything the daemon would load (the configuration, the URDF, "
            "the CAN map and its bus-load budget, the reference limits, the real-time CPU, the "
            "--sim-world scenario), print a summary and exit: 0 when all is well, 1 with each "
            "error as FILE:LINE on stderr (wbcd.service's ExecStartPre=)");
  line.Epilog(
      "exit status: 0 after SIGTERM, SIGINT or --duration (damping phase, then torque off), or a "
      "--check without errors; 1 for a bad configuration, model, CAN map or real-time set-up (one "
      "line on stderr), or a --check with errors; 2 for a bad command line.");
  if (line.Parse(argc, argv) != wbcd::cli::Outcome::kRun) return 0;
  if (args.check) return wbcd::CheckConfiguration(args, stdout, stderr) == 0 ? 0 : 1;
  std::vector<std::string> defaults;
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(args.config, &defaults, args.overrides);
  const wbcd::Config& config = robot.config;
  // docs/configuration.md: every default the loader applied is reported (the journal keeps it).
  for (const std::string& d : defaults) std::fprintf(stderr, "wbcd: %s\n", d.c_str());

  // Signals go to this thread only (sigtimedwait below): block them before any thread starts,
  // so that every thread inherits the mask and none is interrupted by them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  if (config.realtime.enabled) {
    const std::string error = wbcd::LockMemory();
    if (!error.empty()) {
      throw wbc::ConfigError(error + "; set realtime.enabled: false to run without real time");
    }
  }

  std::unique_ptr<hal::Backend> backend =
      wbcd::MakeBackend(config, robot.model, args.sim_world, args.can_overrides);

  wbcd::AcceptedReference prototype;
  prototype.ref.posture = config.robot.nominal_posture;
  auto channels = std::make_unique<wbcd::DaemonChannels>(prototype);
  wbcd::RtLoopOptions options;
  options.autostart = args.autostart;
  wbcd::RtLoop loop(robot.model, config, backend.get(), channels.get(), options);
  wbcd::LcmBridge bridge(config, channels.get());
  // The backend comes up last, just before the RT thread: a CAN backend's start-up ends with the
  // nodes watching the daemon's heartbeat, and the loop must take over within their timeout.
  backend->Configure();
  backend->Activate();
  bridge.SetBackendNames(backend->device_names(), backend->bus_names());

  std::thread lcm_thread([&bridge] { bridge.Run(); });
  std::promise<std::string> rt_setup;
  std::future<std::string> rt_setup_result = rt_setup.get_future();
  std::thread rt_thread([&] {
    std::string error;
    if (config.realtime.enabled) {
      error = wbcd::MakeThreadRealtime(config.realtime.priority, config.realtime.cpu);
    }
    wbcd::PrefaultStack();
    rt_setup.set_value(error);
    if (error.empty()) loop.Run();
  });
  const std::string rt_error = rt_setup_result.get();
  if (!rt_error.empty()) {
    rt_thread.join();
    bridge.Stop();
    lcm_thread.join();
    throw wbc::ConfigError(rt_error + "; set realtime.enabled: false to run without real time");
  }

  wbcd::WatchdogPinger pinger(wbcd::WatchdogPingIntervalUs());
  const std::int64_t start_us = wbcd::MonotonicUs();
  bool ready = false;
  bool stopping = false;
  const timespec poll{0, kMainPollMs * 1'000'000L};
  while (!channels->loop_done.load(std::memory_order_acquire)) {
    const int sig = sigtimedwait(&signals, nullptr, &poll);
    const std::int64_t now = wbcd::MonotonicUs();
    const std::uint64_t heartbeat = channels->heartbeat.load(std::memory_order_acquire);
    if (!ready && heartbeat > 0) {
      ready = true;
      wbcd::NotifyReady("control loop running");
      std::fprintf(stderr, "wbcd: running (%s backend, %.0f Hz, real time %s)\n",
                   wbcd::ToString(config.backend), 1.0 / config.control_period_s,
                   config.realtime.enabled ? "on" : "off");
    }
    pinger.Update(heartbeat, now);
    const bool timed_out = args.duration_s > 0.0 && now - start_us >= args.duration_s * 1e6;
    if (!stopping && (sig == SIGTERM || sig == SIGINT || timed_out)) {
      stopping = true;
      wbcd::NotifyStopping();
      std::fprintf(stderr, "wbcd: %s: damping, then torque off\n",
                   sig == SIGTERM  ? "SIGTERM"
                   : sig == SIGINT ? "SIGINT"
                                   : "--duration over");
      channels->shutdown.store(true, std::memory_order_relaxed);
    }
  }
  rt_thread.join();
  lcm_thread.join();
  backend->Deactivate();
  const wbcd::robot_state_t& last = loop.last_snapshot().state;
  std::fprintf(stderr, "wbcd: base at (%.3f, %.3f, %.3f) m\n", last.p_WB[0], last.p_WB[1],
               last.p_WB[2]);
  // The RT thread's wake-up latency, the figure cyclictest prints (Min/Avg/Max Latencies).
  const wbcd::LatencyHistogram& lat = loop.wakeup_latency();
  std::fprintf(
      stderr, "wbcd: wake-up latency over %lld ticks: p50 %.0f us, p99 %.0f us, max %.0f us\n",
      static_cast<long long>(lat.count()), lat.Percentile(0.5), lat.Percentile(0.99), lat.max_us());
  const wbcd::ReferenceCounters& rc = bridge.reference_counters();
  std::fprintf(stderr,
               "wbcd: stopped after %lld ticks, mode %s; references accepted %lld, rejected "
               "decode %lld nan %lld range %lld seq %lld rate %lld; commands accepted %lld "
               "rejected %lld; states published %lld, ring dropped %llu\n",
               static_cast<long long>(loop.ticks()), wbcd::ToString(loop.safety().mode()),
               static_cast<long long>(rc.accepted), static_cast<long long>(rc.rejected_decode),
               static_cast<long long>(rc.rejected_nan), static_cast<long long>(rc.rejected_range),
               static_cast<long long>(rc.rejected_seq), static_cast<long long>(rc.rejected_rate),
               static_cast<long long>(bridge.commands_accepted()),
               static_cast<long long>(bridge.commands_rejected()),
               static_cast<long long>(bridge.states_published()),
               static_cast<unsigned long long>(channels->snapshots.dropped()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return wbcd::cli::Main("wbcd", [&] { return Run(argc, argv); });
}
