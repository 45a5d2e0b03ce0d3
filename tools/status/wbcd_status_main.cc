// wbcd-status [--config FILE] [--rate HZ] [--once [--timeout S]] [--duration S]
//
// The daemon's state in a terminal (docs/tools.md, "The status view"): what wbcd publishes on
// its state port (wbc_status_t, robot_state_t, hal_status_t on lcm.state_url), a page refreshed
// at --rate, for the robot PC over ssh where lcm-spy has no desktop. --once prints one JSON
// object and exits, for scripts. Reads LCM only; publishes nothing. LCM only inside a private
// network namespace in tests (scripts/lcm-netns).

#include <poll.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "common/command_line.h"
#include "common/stop_signal.h"
#include "common/tsan_lcm_suppressions.h"
#include "daemon/config/can_map_loader.h"
#include "daemon/config/config.h"
#include "daemon/lcm_udp_receiver.h"
#include "hal/clock.h"
#include "lcmtypes/decode.h"
#include "tools/status/status_view.h"

namespace {

using hal::MonotonicUs;  // hal/clock.h

// Decodes into `in`; a message that does not decode is counted, never shown.
struct Listener {
  wbcd::status::StatusInputs in;
  template <typename T, typename F>
  void On(const void* data, std::uint32_t size, F store) {
    T m;
    if (!wbcd::DecodeLcm(data, size, &m)) {
      ++in.malformed;
      return;
    }
    store(m);
  }
  void Status(const void* d, std::uint32_t n) {
    On<wbcd::wbc_status_t>(d, n, [&](const auto& m) { in.OnStatus(m, MonotonicUs()); });
  }
  void State(const void* d, std::uint32_t n) {
    On<wbcd::robot_state_t>(d, n, [&](const auto& m) { in.OnState(m, MonotonicUs()); });
  }
  void Hal(const void* d, std::uint32_t n) {
    On<wbcd::hal_status_t>(d, n, [&](const auto& m) { in.OnHal(m, MonotonicUs()); });
  }
  static void StatusC(const lcm_recv_buf_t* b, const char*, void* self) noexcept {
    static_cast<Listener*>(self)->Status(b->data, b->data_size);
  }
  static void StateC(const lcm_recv_buf_t* b, const char*, void* self) noexcept {
    static_cast<Listener*>(self)->State(b->data, b->data_size);
  }
  static void HalC(const lcm_recv_buf_t* b, const char*, void* self) noexcept {
    static_cast<Listener*>(self)->Hal(b->data, b->data_size);
  }
};

int TerminalWidth() {
  winsize w{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  return 0;
}

int Run(int argc, char** argv) {
  std::string config_path = "/etc/wbcd/wbcd.yaml";
  double rate_hz = 4.0;
  double timeout_s = 3.0;
  double duration_s = 0.0;
  bool once = false;
  wbcd::cli::CommandLine line(
      "wbcd-status", "[--config FILE] [--rate HZ] [--once [--timeout S]] [--duration S]",
      "The daemon's state in a terminal, refreshed at --rate: the mode and the last "
      "transition's reason, the faults with their node and bus, the reference's age and "
      "counters, the QP's status and time, tick-time percentiles, LCM and CAN bus counters, and "
      "every joint's position, velocity and torque against its limits ('!' beyond 90 %). Reads "
      "wbc_status_t, robot_state_t and hal_status_t on lcm.state_url; publishes nothing.");
  line.Text("--config", "FILE", &config_path,
            "the daemon's configuration (LCM URL and channels, the joints and their limits); "
            "default /etc/wbcd/wbcd.yaml");
  line.Number("--rate", "HZ", &rate_hz, "refresh rate of the page [Hz]; default 4");
  line.Flag("--once", &once,
            "print one JSON object once the daemon's status and state have come, and exit");
  line.Number("--timeout", "S", &timeout_s,
              "--once: how long to wait for them [s] before exit 1; default 3");
  line.Number("--duration", "S", &duration_s,
              "stop after S seconds [s]; default: until Ctrl-C (SIGINT) or SIGTERM");
  line.Epilog(
      "exit status: 0 after Ctrl-C, SIGTERM, --duration or a --once that printed; 1 for a bad "
      "configuration, an unusable LCM, or a --once that heard nothing within --timeout; 2 for "
      "a bad command line.");
  if (line.Parse(argc, argv) != wbcd::cli::Outcome::kRun) return 0;
  if (rate_hz > 100.0) throw wbcd::cli::UsageError("--rate: at most 100 Hz");

  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(config_path);
  const wbcd::Config& config = robot.config;
  wbcd::status::RobotInfo joints;
  joints.names = config.robot.joints;
  auto to_vector = [](const Eigen::VectorXd& v) {
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  joints.lower = to_vector(robot.model.JointLowerLimits());
  joints.upper = to_vector(robot.model.JointUpperLimits());
  joints.velocity = to_vector(robot.model.JointVelocityLimits());
  joints.effort = to_vector(robot.model.JointEffortLimits());
  if (!config.can_map_path.empty()) {
    // Each node's bus, for the faults line; the daemon checked the map at its start
    // (a map that does not load here only costs the bus names).
    try {
      const hal::CanMap map = wbcd::LoadCanMap(config.can_map_path, config.robot.joints);
      for (const hal::CanDeviceConfig& d : map.devices) {
        joints.device_bus[d.name] = map.buses[static_cast<std::size_t>(d.bus)].name;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "wbcd-status: no bus names: %s\n", e.what());
    }
  }

  const std::string& url = config.lcm.state_url;
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    throw std::runtime_error("LCM at " + url +
                             " is not usable (no multicast route? scripts/lcm-netns)");
  }
  Listener listener;
  // On udpm the socket is read by the daemon's own receiver (daemon/lcm_udp_receiver.h), as the
  // planner does; elsewhere (memq, tests) liblcm's.
  std::unique_ptr<wbcd::LcmUdpReceiver> udp = wbcd::LcmUdpReceiver::Open(url);
  if (udp != nullptr) {
    udp->Subscribe(config.lcm.status_channel,
                   [&](const void* d, std::uint32_t n) { listener.Status(d, n); });
    udp->Subscribe(config.lcm.state_channel,
                   [&](const void* d, std::uint32_t n) { listener.State(d, n); });
    udp->Subscribe(config.lcm.hal_status_channel,
                   [&](const void* d, std::uint32_t n) { listener.Hal(d, n); });
  } else {
    lcm_t* raw = lcm.getUnderlyingLCM();
    lcm_subscribe(raw, config.lcm.status_channel.c_str(), &Listener::StatusC, &listener);
    lcm_subscribe(raw, config.lcm.state_channel.c_str(), &Listener::StateC, &listener);
    lcm_subscribe(raw, config.lcm.hal_status_channel.c_str(), &Listener::HalC, &listener);
  }
  pollfd fd{udp != nullptr ? udp->fd() : lcm.getFileno(), POLLIN, 0};
  // Reads what came until `until_us` (CLOCK_MONOTONIC), waiting in poll.
  auto read_until = [&](std::int64_t until_us) {
    for (std::int64_t now = MonotonicUs(); now < until_us && !wbcd::StopRequested();
         now = MonotonicUs()) {
      const int wait_ms = static_cast<int>(std::max<std::int64_t>(1, (until_us - now) / 1000));
      fd.revents = 0;
      if (poll(&fd, 1, wait_ms) <= 0 || (fd.revents & POLLIN) == 0) continue;
      if (udp != nullptr) {
        udp->Drain(512);
      } else {
        lcm.handle();
      }
    }
  };

  wbcd::InstallStopSignals();
  const std::int64_t start = MonotonicUs();
  const wbcd::status::StatusInputs& in = listener.in;
  if (once) {
    const std::int64_t deadline = start + static_cast<std::int64_t>(timeout_s * 1e6);
    while ((in.statuses == 0 || in.states == 0) && MonotonicUs() < deadline &&
           !wbcd::StopRequested()) {
      read_until(std::min(deadline, MonotonicUs() + 50'000));
    }
    if (in.statuses == 0 || in.states == 0) {
      throw std::runtime_error(
          "no " +
          std::string(in.statuses == 0 ? config.lcm.status_channel : config.lcm.state_channel) +
          " on " + url + " within " + std::to_string(timeout_s).substr(0, 4) +
          " s: is wbcd running?");
    }
    read_until(MonotonicUs() + 200'000);  // the hal status, published at the status rate
    std::printf("%s\n", wbcd::status::ToJson(in, joints, MonotonicUs()).dump(2).c_str());
    return 0;
  }
  const bool tty = isatty(STDOUT_FILENO) != 0;
  const auto period_us = static_cast<std::int64_t>(1e6 / rate_hz);
  for (std::int64_t next = start; !wbcd::StopRequested(); next += period_us) {
    if (duration_s > 0.0 && MonotonicUs() - start >= static_cast<std::int64_t>(duration_s * 1e6)) {
      break;
    }
    read_until(next);
    const std::string page =
        wbcd::status::FormatText(in, joints, url, MonotonicUs(), tty ? TerminalWidth() : 0);
    // On a terminal the page replaces the last one (cursor home, clear to the end); in a pipe
    // the pages follow each other, one blank line apart.
    std::fputs(tty ? "\033[H\033[J" : "\n", stdout);
    std::fputs(page.c_str(), stdout);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return wbcd::cli::Main("wbcd-status", [&] { return Run(argc, argv); });
}
