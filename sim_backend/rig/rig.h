#pragma once
// Rig: the vcan loopback test rig's engine (docs/can.md, "The rig"). Every node of the CAN map
// on the buses given, and the Bullet world behind them (sim::SimBackend, lockstep).
//
// The rig is paced by the daemon's SYNCs (the daemon sends its RPDOs, then a SYNC on every
// bus): the first SYNC of a round runs the devices one cycle on the RPDOs received so far,
// steps the physics one control period with the torques they apply (joints without torque are
// held by a stiff spring-damper: closed valves, brakes), writes the new measurements into the
// nodes' objects, and every SYNC then makes its bus's nodes send their TPDOs. No SYNC, no time:
// the robot stands frozen while the daemon starts, and stays frozen when it dies (the drives
// fault by heartbeat).
//
// Single-threaded: Poll() from one loop. Log lines go to the log callback, each with the
// CLOCK_MONOTONIC time, so a test can measure the daemon's reactions against them.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hal/can/bus.h"
#include "hal/can_backend/can_map.h"
#include "sim_backend/rig/fault_script.h"
#include "sim_backend/rig/rig_node.h"
#include "sim_backend/sim_backend.h"
#include "wbc/model.h"

namespace rig {

struct RigOptions {
  hal::CanMap map;
  double period_s = 1e-3;           ///< the daemon's control period [s]
  wbcd::sim::SimBackendParams sim;  ///< the world and the standing robot
  /// Per map bus: the socket. The rig sends on it and reads every frame from it.
  std::vector<std::unique_ptr<hal::can::Bus>> buses;
  /// Emulates the controller's error frames on a bus (bus-off, restarted); may be empty.
  std::function<void(int bus, bool bus_off)> inject_error;
  std::function<void(const std::string& line)> log;
  double hydraulic_bandwidth_hz = 30.0;
};

class Rig {
 public:
  /// Keeps `model`. Builds the world and the nodes (throws on a bad map or world).
  Rig(const wbc::Model& model, RigOptions options);
  ~Rig();

  /// Powers every node on (boot-up heartbeats).
  void Start(std::int64_t now_us);
  /// Reads every pending frame, runs a cycle per SYNC round, ticks the nodes (heartbeats,
  /// consumer timeouts), sends pending EMCYs and flood frames.
  void Poll(std::int64_t now_us);
  /// Applies one fault command (throws std::runtime_error for an unknown node or bus).
  void Apply(const FaultCommand& command, std::int64_t now_us);

  double sim_time_s() const { return static_cast<double>(cycles_) * options_.period_s; }
  std::int64_t cycles() const { return cycles_; }
  /// The world's truth (base position etc.) after the last step.
  const hal::State& state() const { return state_; }
  /// A summary for the end of a run: one line per node.
  std::vector<std::string> Report() const;

 private:
  int FindNode(const std::string& name) const;
  int FindBus(const std::string& name) const;
  void Log(std::int64_t now_us, const std::string& what) const;
  void ResetWorld();
  void Cycle(std::int64_t now_us);
  void Dispatch(int bus, const hal::can::Frame& frame, std::int64_t now_us);

  const wbc::Model& model_;
  RigOptions options_;
  std::unique_ptr<wbcd::sim::SimBackend> sim_;
  hal::State state_;
  hal::Command command_;
  std::vector<std::unique_ptr<RigNode>> nodes_;
  std::vector<std::vector<int>> nodes_of_bus_;
  std::vector<std::int64_t> syncs_;  // SYNCs received per bus
  std::vector<bool> sync_pending_;   // a SYNC whose TPDOs are still to be sent
  std::vector<bool> bus_off_;
  std::vector<std::int64_t> flood_until_us_;
  int substeps_ = 1;                     // physics steps per SYNC
  std::vector<bool> actuated_;           // per joint: the actuator applies torque this cycle
  std::vector<double> hold_kp_;          // per joint: hold stiffness [N m/rad]
  std::vector<double> hold_kd_;          // per joint: hold damping [N m s/rad]
  std::vector<double> hold_q_;           // per joint: where it is held [rad]
  std::vector<bool> holding_;            // per joint: a hold is active
  std::vector<double> held_tau_;         // per joint: the hold's torque [N m]
  std::vector<std::string> last_state_;  // per node: for logging changes
  std::int64_t cycles_ = 0;
  std::int64_t cycle_us_sum_ = 0;  // wall time of Cycle() [us]
  std::int64_t cycle_us_max_ = 0;
  std::int64_t period_us_ = 1000;
  std::int64_t last_cycle_us_ = 0;  // CLOCK_MONOTONIC of the last cycle [us]
  std::int64_t last_look_us_ = 0;   // the last look at the nodes' states for the log [us]
  bool all_enabled_logged_ = false;
};

}  // namespace rig
