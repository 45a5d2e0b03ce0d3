// wbcd-rig --config config/wbcd.yaml [--set key=value ...] [--set-can key=value ...]
//          [--sim-world SCENARIO.yaml] [--faults SCRIPT] [--duration S]
//
// The vcan loopback test rig (docs/can.md, "The rig"): emulates every node of the CAN
// map (config can_map) on its interfaces (vcan in tests, named as the map names them), with the
// Bullet world behind them: CiA 402 drives with their state machines and fault reactions,
// hydraulic joint nodes with actuator dynamics, the IMU and the base-position node. wbcd with
// backend: can then drives the simulated robot through real SocketCAN frames. --set takes the
// daemon's configuration keys (control_period_s must be the daemon's), --set-can the map's.
//
// Faults come from --faults (timed, simulated time) or stdin (one command per line, at once):
// see sim_backend/rig/fault_script.h. Every event is logged to stderr with CLOCK_MONOTONIC; at
// the end (SIGTERM, SIGINT, --duration of wall time, or "quit") a per-node report.
// Exit (docs/tools.md) 0 after a clean run; 1 for a bad configuration or script, or a CAN
// interface that cannot be opened; 2 for a bad command line.

#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "common/command_line.h"
#include "common/stop_signal.h"
#include "daemon/config/can_map_loader.h"
#include "daemon/config/config.h"
#include "hal/can/error_frame.h"
#include "hal/can/socketcan_bus.h"
#include "hal/clock.h"
#include "scenario/standing_robot.h"
#include "sim_backend/rig/fault_script.h"
#include "sim_backend/rig/rig.h"
#include "wbc/errors.h"

namespace {

struct Args : wbcd::cli::SharedOptions {
  std::string faults;  // --faults SCRIPT
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw wbc::ConfigError(path + ": cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int Run(int argc, char** argv) {
  Args args;
  wbcd::cli::CommandLine line(
      "wbcd-rig", "--config FILE [options]",
      "The CAN test rig (docs/can.md, \"The rig\"): emulates every node of the configuration's "
      "CAN map on its interfaces (vcan in tests) with the Bullet world behind them, so that wbcd "
      "with backend: can drives a simulated robot through real SocketCAN frames. Fault commands "
      "also come from stdin, one per line (sim_backend/rig/fault_script.h).");
  wbcd::cli::AddSharedOptions(&line, &args);
  line.Text("--faults", "SCRIPT", &args.faults,
            "a fault script: timed commands in simulated time [s] (sim_backend/rig/"
            "fault_script.h); default: none");
  line.Epilog(
      "exit status: 0 after a clean run (SIGTERM, SIGINT, --duration or \"quit\"); 1 for a bad "
      "configuration, CAN map or script, or a CAN interface that cannot be opened; 2 for a bad "
      "command line.");
  if (line.Parse(argc, argv) != wbcd::cli::Outcome::kRun) return 0;
  const wbcd::LoadedRobot robot = wbcd::LoadConfigAndModel(args.config, nullptr, args.overrides);
  const wbcd::Config& config = robot.config;
  if (config.can_map_path.empty()) throw wbc::ConfigError(args.config + ": no can_map");
  rig::RigOptions o;
  o.map = wbcd::LoadCanMap(config.can_map_path, config.robot.joints, args.can_overrides);
  o.period_s = config.control_period_s;
  o.sim = wbcd::sim::StandingRobotParams(robot.model, config.robot.nominal_posture,
                                         config.control_period_s, config.robot.wheel_radius_m,
                                         args.sim_world);
  std::vector<rig::FaultCommand> script;
  if (!args.faults.empty()) script = rig::ParseFaultScript(ReadFile(args.faults), args.faults);

  std::vector<hal::can::SocketCanBus*> sockets;
  for (const hal::CanBusConfig& b : o.map.buses) {
    hal::can::SocketCanOptions so;
    so.interface = b.interface;
    so.fd = b.fd;
    so.receive_errors = false;
    so.receive_buffer_bytes = 1 << 20;  // a 1 kHz burst of 8 buses without drops
    auto bus = std::make_unique<hal::can::SocketCanBus>(so);
    sockets.push_back(bus.get());
    o.buses.push_back(std::move(bus));
  }
  o.inject_error = [&sockets](int bus, bool bus_off) {
    hal::can::SocketCanBus& s = *sockets[static_cast<std::size_t>(bus)];
    s.InjectErrorFrame(bus_off ? hal::can::MakeBusOffErrorFrame()
                               : hal::can::MakeRestartedErrorFrame());
  };
  o.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  rig::Rig rig(robot.model, std::move(o));

  wbcd::InstallStopSignals();
  std::vector<pollfd> fds;
  for (hal::can::SocketCanBus* s : sockets) fds.push_back({s->fd_handle(), POLLIN, 0});
  fds.push_back({STDIN_FILENO, POLLIN, 0});
  bool stdin_open = true;  // until EOF (a closed or /dev/null stdin ends at once)

  const std::int64_t start = hal::MonotonicUs();
  rig.Start(start);
  std::size_t next = 0;
  bool quit = false;
  std::string pending_line;
  while (!wbcd::StopRequested() && !quit) {
    fds.back().fd = stdin_open ? STDIN_FILENO : -1;
    poll(fds.data(), fds.size(), 1);  // 1 ms: the heartbeats' resolution
    const std::int64_t now = hal::MonotonicUs();
    if (args.duration_s > 0.0 && now - start >= args.duration_s * 1e6) break;
    if (stdin_open && (fds.back().revents & (POLLIN | POLLHUP)) != 0) {
      char buf[256];
      const ssize_t n = read(STDIN_FILENO, buf, sizeof(buf));
      if (n <= 0) {
        stdin_open = false;
      } else {
        pending_line.append(buf, static_cast<std::size_t>(n));
        for (std::size_t nl; (nl = pending_line.find('\n')) != std::string::npos;) {
          const std::string line = pending_line.substr(0, nl);
          pending_line.erase(0, nl + 1);
          if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
          try {
            const rig::FaultCommand c = rig::ParseFaultCommand(line, false, "stdin");
            if (c.action == rig::FaultAction::kQuit) quit = true;
            rig.Apply(c, now);
          } catch (const std::exception& e) {
            std::fprintf(stderr, "wbcd-rig: %s\n", e.what());
          }
        }
      }
    }
    rig.Poll(now);
    while (next < script.size() && script[next].at_s <= rig.sim_time_s()) {
      if (script[next].action == rig::FaultAction::kQuit) quit = true;
      rig.Apply(script[next++], now);
    }
  }
  for (const std::string& line : rig.Report()) std::fprintf(stderr, "wbcd-rig: %s\n", line.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return wbcd::cli::Main("wbcd-rig", [&] { return Run(argc, argv); });
}
