// wbcd-planner --config config/wbcd.yaml --mission config/scenarios/door.yaml [--rate HZ]
//              [--horizon S] [--duration S] [--tick-clock PERIOD_S] [--set key=value ...]
//
// The mission planner process (docs/daemon.md, docs/planner.md). It reads robot_state_t
// from the daemon, builds the scenario's mission (drive, door or wall: planner::Mission) from
// the robot's state in the first message, and publishes reference_t at --rate (default 100 Hz)
// with strictly increasing sequence numbers and a validity horizon of --horizon (default 50 ms;
// the daemon caps it at safety.reference_timeout_s).
//
// Mission time is the robot's clock (robot_state_t.utime: simulated time on the sim backend),
// from the first robot_state_t in ACTIVE; before that the planner publishes
// the mission's start (t = 0), so that an ENABLE finds a reference. The sequence numbers start
// at this process's CLOCK_MONOTONIC in microseconds (a restarted planner continues above the
// last run's numbers, though the daemon forgets a stream's numbers after a gap anyway). Missed
// periods are skipped, and a stall longer than the horizon pauses the mission clock.
//
// Not real-time (the unit forbids it). LCM only inside a private network namespace in tests
// (scripts/lcm-netns). Exit (docs/tools.md) 0 on SIGTERM, SIGINT or --duration; 1 for a bad
// configuration; 2 for a bad command line (one line on stderr). `--set` overrides keys of the
// mission (scenario) file, with the same validation (e.g. --set drive.speed_m_s=0.5).

#include <poll.h>
#include <time.h>

#include <lcm/lcm-cpp.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include <wbcd/reference_t.hpp>
#include <wbcd/robot_state_t.hpp>
#include <wbcd/wbc_status_t.hpp>

#include "common/command_line.h"
#include "common/stop_signal.h"
#include "common/tsan_lcm_suppressions.h"
#include "daemon/config/config.h"
#include "daemon/lcm_udp_receiver.h"
#include "daemon/reference_convert.h"
#include "hal/clock.h"
#include "lcmtypes/decode.h"
#include "planner/door_plan.h"
#include "planner/mission.h"
#include "planner/wall_plan.h"
#include "scenario/scenario.h"
#include "wbc/errors.h"

namespace {

using hal::MonotonicUs;  // hal/clock.h

struct Args {
  std::string config;
  std::string mission;
  double rate_hz = 100.0;
  double horizon_s = 0.05;
  double duration_s = 0.0;    // 0: until a signal
  double tick_clock_s = 0.0;  // > 0: mission time = daemon ticks * this [s] (--tick-clock)
  std::vector<std::string> mission_overrides;
};

// The planner's command line (docs/tools.md); Outcome::kRun when the planner is to run.
wbcd::cli::Outcome Parse(int argc, char** argv, Args* a) {
  wbcd::cli::CommandLine line(
      "wbcd-planner", "--config FILE --mission SCENARIO.yaml [options]",
      "The mission planner (docs/planner.md, \"The planner process\"): reads robot_state_t "
      "from the daemon, builds the scenario's mission (drive, door or wall) from the robot's "
      "first state and publishes reference_t at --rate. Mission time is the robot's clock from "
      "its first state in ACTIVE.");
  line.Text("--config", "FILE", &a->config,
            "the daemon's configuration (channels, model; config/wbcd.yaml, installed "
            "/etc/wbcd/wbcd.yaml)");
  line.Require("--config");
  line.Text("--mission", "SCENARIO.yaml", &a->mission,
            "the mission: a wbcd-sim scenario file (config/scenarios/)");
  line.Require("--mission");
  line.Number("--rate", "HZ", &a->rate_hz,
              "reference publication rate [Hz], at most 1000 (the control rate); default 100");
  line.Number("--horizon", "S", &a->horizon_s,
              "validity horizon of each reference [s] (the daemon caps it at "
              "safety.reference_timeout_s); default 0.05");
  line.Number("--duration", "S", &a->duration_s,
              "stop after S seconds of wall time [s]; default: run until SIGTERM or SIGINT");
  line.Number("--tick-clock", "PERIOD_S", &a->tick_clock_s,
              "mission time = the daemon's ticks x PERIOD_S [s], for a world slower than the "
              "wall clock (the VM test); default: the robot's clock (robot_state_t.utime)");
  line.List("--set", "KEY=VALUE", &a->mission_overrides,
            "override a key of the scenario file, validated like the file (repeatable; e.g. "
            "--set drive.speed_m_s=0.5)");
  line.Epilog(
      "exit status: 0 after SIGTERM, SIGINT or --duration; 1 for a bad configuration or "
      "scenario, or an unusable LCM; 2 for a bad command line.");
  const wbcd::cli::Outcome outcome = line.Parse(argc, argv);
  if (outcome == wbcd::cli::Outcome::kRun && a->rate_hz > 1000.0) {
    throw wbcd::cli::UsageError("--rate: at most 1000 Hz (the control rate)");
  }
  return outcome;
}

// The latest robot_state_t (the handler keeps only the newest: the planner wants "now"),
// decoded here: a malformed message is counted and dropped. A C callback on the underlying
// lcm_t: LCM 1.3.1's C++ subscription templates cast user data to polymorphic types, which UBSan
// reports inside LCM's header.
class StateListener {
 public:
  static void OnStateC(const lcm_recv_buf_t* rbuf, const char*, void* self) noexcept {
    static_cast<StateListener*>(self)->OnState(rbuf->data, rbuf->data_size);
  }
  // noexcept: it runs inside LCM's C callback, which no exception may cross. A message that
  // does not decode (or makes the decoder throw) is counted; `state` keeps the last good one.
  void OnState(const void* data, std::uint32_t size) noexcept {
    if (!wbcd::DecodeLcm(data, size, &decoded_)) {
      ++malformed;
      return;
    }
    state = decoded_;
    ++received;
  }
  wbcd::robot_state_t state;
  std::int64_t received = 0;
  std::int64_t malformed = 0;

 private:
  wbcd::robot_state_t decoded_;
};

// The mission from the robot's configuration in `state` (the same start as wbcd-sim's closed
// loop builds from its initial configuration).
std::unique_ptr<wbcd::planner::Mission> MakeMission(const wbcd::Config& config,
                                                    const wbc::Model& model,
                                                    const wbcd::sim::Scenario& scenario,
                                                    const wbcd::robot_state_t& state) {
  Eigen::VectorXd q = model.NeutralConfiguration();
  wbcd::ConfigurationFromLcm(state, &q);
  std::array<int, 4> wheels{};
  for (int w = 0; w < 4; ++w)
    wheels[static_cast<std::size_t>(w)] = wbc::kBaseNq + wbcd::robot_state_t::WHEEL_OFFSET + w;
  return wbcd::sim::MakeMissionAt(scenario, model, q, wheels, config.robot.nominal_posture,
                                  config.robot.wheel_radius_m, config.robot.end_effector_frame);
}

std::int64_t ToUs(const timespec& t) {
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000 + t.tv_nsec / 1000;
}

timespec AddNs(timespec t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1'000'000'000L) {
    t.tv_nsec -= 1'000'000'000L;
    ++t.tv_sec;
  }
  return t;
}

int Run(int argc, char** argv) {
  Args args;
  if (Parse(argc, argv, &args) != wbcd::cli::Outcome::kRun) return 0;
  const wbcd::sim::Scenario scenario =
      wbcd::sim::LoadScenario(args.mission, args.mission_overrides);
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(args.config);
  const wbcd::Config& config = robot.config;

  wbcd::InstallStopSignals();

  lcm::LCM lcm(config.lcm.url);
  if (!lcm.good()) {
    throw wbc::ConfigError(
        "LCM at " + config.lcm.url +
        " is not usable (udpm needs a multicast route on lo: scripts/lcm-netns)");
  }
  StateListener listener;
  // On udpm the planner reads the socket itself, like the daemon (daemon/lcm_udp_receiver.h:
  // liblcm 1.3.1's receive thread dies on two crafted datagrams); elsewhere (memq) liblcm's.
  // The state comes on lcm.state_url, the references go out on lcm.url (docs/daemon.md, "LCM
  // URLs"); the loader allows two URLs only for udpm, where the receiver is our own.
  std::unique_ptr<wbcd::LcmUdpReceiver> udp = wbcd::LcmUdpReceiver::Open(config.lcm.state_url);
  if (udp != nullptr) {
    udp->Subscribe(config.lcm.state_channel, [&listener](const void* data, std::uint32_t size) {
      listener.OnState(data, size);
    });
  } else {
    lcm_subscribe(lcm.getUnderlyingLCM(), config.lcm.state_channel.c_str(),
                  &StateListener::OnStateC, &listener);
  }
  pollfd fd{udp != nullptr ? udp->fd() : lcm.getFileno(), POLLIN, 0};
  auto drain = [&] {
    fd.revents = 0;
    while (poll(&fd, 1, 0) > 0 && (fd.revents & POLLIN) != 0) {
      if (udp != nullptr) {
        udp->Drain(512);
      } else {
        lcm.handle();
      }
      fd.revents = 0;
    }
  };

  const std::int64_t start_us = MonotonicUs();
  auto over = [&] {
    return wbcd::StopRequested() ||
           (args.duration_s > 0.0 && MonotonicUs() - start_us >= args.duration_s * 1e6);
  };
  std::fprintf(stderr, "wbcd-planner: %s mission, waiting for %s\n",
               wbcd::sim::ToString(scenario.mission), config.lcm.state_channel.c_str());
  while (listener.received == 0 && !over()) {
    poll(&fd, 1, 100);
    drain();
  }
  if (listener.received == 0) return 0;  // stopped before the daemon spoke

  std::unique_ptr<wbcd::planner::Mission> mission =
      MakeMission(config, robot.model, scenario, listener.state);
  wbc::ControllerReference ref;
  ref.posture = config.robot.nominal_posture;
  const wbcd::WheelModes drive_modes = {
      wbcd::reference_t::WHEEL_DRIVE, wbcd::reference_t::WHEEL_DRIVE,
      wbcd::reference_t::WHEEL_DRIVE, wbcd::reference_t::WHEEL_DRIVE};
  wbcd::reference_t msg{};
  msg.validity_us = static_cast<std::int32_t>(std::lround(args.horizon_s * 1e6));
  std::int64_t seq = MonotonicUs();
  std::int64_t mission_start_us = -1;    // robot_state_t.utime of the first ACTIVE state [us]
  std::int64_t mission_start_tick = -1;  // robot_state_t.tick of the same state [-]
  std::int64_t published = 0;
  const long period_ns = std::lround(1e9 / args.rate_hz);
  std::fprintf(stderr,
               "wbcd-planner: mission built at base (%.3f, %.3f, %.3f) m; %.0f Hz, "
               "horizon %.0f ms\n",
               listener.state.p_WB[0], listener.state.p_WB[1], listener.state.p_WB[2], args.rate_hz,
               args.horizon_s * 1e3);
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  // A stall (SIGSTOP, a swapped-out process, a debugger): the periods it missed are skipped,
  // never published back to back, and a stall longer than the horizon (the daemon then held the
  // robot on its own) pauses the mission clock by its length: the mission resumes where the
  // robot was left, not where it would have been (docs/planner.md, "The planner process").
  std::int64_t skipped_periods = 0;
  std::int64_t paused_us = 0;
  const std::int64_t period_us = period_ns / 1000;
  while (!over()) {
    next = AddNs(next, period_ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) != 0 && !over()) {
    }
    const std::int64_t late_us = MonotonicUs() - ToUs(next);
    if (late_us >= period_us) {
      skipped_periods += late_us / period_us;
      clock_gettime(CLOCK_MONOTONIC, &next);  // re-phase: the next period starts now
      if (late_us > msg.validity_us && mission_start_us >= 0) {
        paused_us += late_us;
        std::fprintf(stderr,
                     "wbcd-planner: stalled for %.0f ms (%lld periods skipped): the mission "
                     "clock pauses\n",
                     static_cast<double>(late_us) * 1e-3,
                     static_cast<long long>(late_us / period_us));
      }
    }
    drain();
    const std::int64_t now = MonotonicUs();
    // Mission time is the robot's clock (robot_state_t.utime): CLOCK_MONOTONIC on the robot,
    // simulated time on the sim backend, which falls behind the wall clock when the daemon's
    // ticks overrun. A wall-clock mission would then run ahead of the robot.
    if (mission_start_us < 0 && listener.state.mode == wbcd::wbc_status_t::MODE_ACTIVE) {
      mission_start_us = listener.state.utime;
      mission_start_tick = listener.state.tick;
      std::fprintf(stderr, "wbcd-planner: the daemon is ACTIVE: mission time starts\n");
    }
    // --tick-clock: the daemon's ticks as the clock, for a world that steps once per tick and
    // runs slower than the wall clock (wbcd-rig in the VM test: its world steps once per SYNC).
    const double elapsed_s =
        args.tick_clock_s > 0.0
            ? static_cast<double>(listener.state.tick - mission_start_tick) * args.tick_clock_s
            : static_cast<double>(listener.state.utime - mission_start_us) * 1e-6;
    const double t = mission_start_us < 0
                         ? 0.0
                         : std::max(0.0, elapsed_s - static_cast<double>(paused_us) * 1e-6);
    mission->Reference(std::min(t, scenario.duration_s), &ref);
    wbcd::ToLcm(ref, drive_modes, &msg);
    msg.utime = now;
    msg.seq = ++seq;
    lcm.publish(config.lcm.reference_channel, &msg);
    ++published;
  }
  std::fprintf(stderr,
               "wbcd-planner: stopped; %lld references published, %lld states read, %lld periods "
               "skipped\n",
               static_cast<long long>(published), static_cast<long long>(listener.received),
               static_cast<long long>(skipped_periods));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return wbcd::cli::Main("wbcd-planner", [&] { return Run(argc, argv); });
}
