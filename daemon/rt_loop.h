#pragma once
// RtLoop: the daemon's real-time thread (docs/daemon.md, "Threads", "The tick and its timing"). On
// CLOCK_MONOTONIC with an absolute deadline:
//
//   hal read -> estimate (start-up, state and device faults) -> commands (mailbox), shutdown,
//   overrun streak -> reference (mailbox) -> controller (ACTIVE) -> safety (advance, damping
//   torque) -> hal write (Idle with torque off) -> snapshot (SPSC ring) -> heartbeat
//
// The commands come after the read and the estimate: they are judged against this tick's health
// (ApplyCommands takes it), and a CLEAR_FAULT succeeds only on a healthy tick.
//
// Tick() is the unit under test: noexcept, allocation-free (test/daemon/rt_loop_test.cc counts),
// no lock, and no system call but the backend's own I/O (clock_gettime is the vDSO's). Run()
// paces it: clock_nanosleep(TIMER_ABSTIME) to the next deadline; a tick that ends after the
// following deadline is an overrun: counted, the schedule re-phased to "now" (no burst of
// catch-up ticks), and safety.overrun_streak of them in a row are a fault.
//
// What the tick applies, by mode (docs/daemon.md has the full table):
//   ACTIVE    the controller's torque, for the newest valid reference; with none valid within
//             its horizon, a hold reference made from the state at that moment (CoM where it
//             is, base level at its yaw, wheel rates 0: braked, end effector where it is), and
//             one report (reason stale_reference)
//   DAMPING   joint damping torque -safety.joint_damping_nms * qd on every joint, wheels too
//   ESTOP     damping for safety.damping_duration_s if torque was on, then torque off
//   INIT, STANDBY, FAULT, ESTOP after damping: no write at all: torque off, brakes on (the sim
//             backend's world does not advance without a write: the analogue of the brakes)

#include <time.h>

#include <array>
#include <cstdint>
#include <memory>

#include "daemon/config/config.h"
#include "daemon/estimator.h"
#include "daemon/latency_histogram.h"
#include "daemon/reference_governor.h"
#include "daemon/safety_state_machine.h"
#include "daemon/tick_io.h"
#include "hal/backend.h"
#include "hal/clock.h"
#include "wbc/controller/controller.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbcd {

using hal::MonotonicUs;

/// The timing of one tick, measured by Run() (or made up by a test).
struct TickTiming {
  std::int64_t wake_us = 0;         ///< CLOCK_MONOTONIC at the wake-up [us]
  double period_us = 0.0;           ///< since the previous wake-up [us]
  double wakeup_latency_us = 0.0;   ///< wake-up minus its scheduled time [us]
  std::int64_t overruns = 0;        ///< overruns so far [-]
  std::int32_t overrun_streak = 0;  ///< consecutive overruns up to the previous tick [-]
};

struct RtLoopOptions {
  bool autostart = false;  ///< ENABLE right after start-up (the demo; no command needed)
  /// The QP's time budget and the stage times on CLOCK_MONOTONIC (the daemon). Off: no clock,
  /// the QP bounded by its iterations only, every stage time 0: a test that ticks the loop on
  /// its own clock in lockstep is then deterministic.
  bool host_clock = true;
};

class RtLoop {
 public:
  /// Keeps `model`, `backend` and `channels` (all must outlive the loop). The backend must be
  /// ACTIVE (configured and activated by the caller, off the tick). Throws wbc::ConfigError for
  /// a model that is not TowrISIR's 22 actuated joints or a bad controller setup.
  RtLoop(const wbc::Model& model, const Config& config, hal::Backend* backend,
         DaemonChannels* channels, const RtLoopOptions& options = {});
  ~RtLoop();
  RtLoop(const RtLoop&) = delete;
  RtLoop& operator=(const RtLoop&) = delete;

  /// One tick at `timing` (see the file comment).
  void Tick(const TickTiming& timing) noexcept;

  /// Paces Tick() every control period until the shutdown flag is set and the damping phase
  /// is over; then sets channels.loop_done. Call on the RT thread.
  void Run() noexcept;

  const SafetyStateMachine& safety() const noexcept { return safety_; }
  std::int64_t ticks() const noexcept { return tick_; }
  const TickSnapshot& last_snapshot() const noexcept { return snap_; }
  /// Wake-up latencies of Run()'s ticks (read after Run returned).
  const LatencyHistogram& wakeup_latency() const noexcept { return wakeup_latency_; }

 private:
  void ApplyCommands(bool healthy, std::int64_t now_us) noexcept;
  void MakeHoldReference() noexcept;
  /// The governor's measurement from state_ (forward kinematics into ws_).
  void Measure() noexcept;
  /// The robot stands: base tilt below kEnableMaxTiltRad and the CoM no lower than
  /// kEnableHeightMarginM under the governor's height band. ENABLE needs it: a robot that sank
  /// during a damping phase is not one the controller can take over (docs/daemon.md).
  bool Standing() const noexcept;
  static constexpr double kEnableMaxTiltRad = 0.2;
  static constexpr double kEnableHeightMarginM = 0.05;
  void RunController() noexcept;
  /// Wheel i's measured angle as a wheel reference: less the terrain's offset [rad].
  double HereInReference(std::size_t i) const noexcept;
  void FillSnapshot(const TickTiming& timing, std::int64_t write_done_us) noexcept;

  const wbc::Model& model_;
  hal::Backend* backend_;
  DaemonChannels* ch_;
  RtLoopOptions options_;
  SafetyConfig safety_config_;
  std::int64_t period_ns_;
  Eigen::VectorXd nominal_posture_;

  wbc::Controller controller_;
  Estimator estimator_;
  SafetyStateMachine safety_;
  ReferenceGovernor governor_;
  GovernorMeasurement measured_;
  std::int64_t governor_limited_ticks_ = 0;
  std::int64_t hand_force_ticks_ = 0;  // ticks the controller ran with the hand's force row on
  bool measured_valid_ = false;        // measured_ is of this tick's state
  double wheel_radius_m_ = 0.0;
  wbc::Workspace ws_;  // for the hold reference and the governor (CoM, end-effector pose)
  int ee_frame_ = -1;
  int arm_root_body_ = -1;
  std::array<int, 4> wheel_joint_{};  // joint index of each wheel (na order)
  std::array<int, 4> wheel_body_{};   // body of each wheel

  hal::State sensors_;
  hal::Command cmd_;
  wbc::ControllerState state_;
  wbc::ControllerReference hold_;
  wbc::ControllerReference in_use_;
  double ref_age_s_ = 0.0;  // this tick's time since ref_ was accepted, 0 when stale [s]
  wbc::ControllerOutput out_;
  AcceptedReference incoming_;
  AcceptedReference ref_;
  CommandCounters commands_seen_;
  CommandCounters commands_now_;
  bool have_ref_ = false;
  bool fresh_ = false;
  bool holding_ = false;
  bool healthy_ = false;               // state usable and no device or bus fault
  bool state_ok_ = false;              // the measurements are usable (damping can use them)
  bool controlled_last_tick_ = false;  // the controller ran in the previous tick
  int limit_joint_ = -1;               // the joint of the last kJointLimit
  bool beyond_limit_ = false;          // a joint beyond its position limit now (whatever the mode)
  Eigen::VectorXd q_lower_, q_upper_;  // joint position limits [rad]
  hal::FaultReport hal_fault_{};
  // A CLEAR_FAULT that waits for the drives' fault reset (0: none) [us, CLOCK_MONOTONIC].
  static constexpr std::int64_t kClearFaultWindowUs = 1500000;  // > the CAN backend's 1 s
  std::int64_t clear_fault_until_us_ = 0;
  bool controller_ran_ = false;
  std::int64_t tick_ = 0;
  std::int64_t read_failures_ = 0;
  std::int64_t write_failures_ = 0;
  TickSnapshot snap_;
  LatencyHistogram wakeup_latency_;
};

}  // namespace wbcd
