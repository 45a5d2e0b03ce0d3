#pragma once
// SafetyStateMachine: the daemon's modes and every transition between them (docs/daemon.md,
// "The safety state machine", which has the table):
//
//   INIT --startup--> STANDBY --enable--> ACTIVE <--enable / damp--> DAMPING --done--> FAULT
//                        ^ ^                                    (commanded: --done--> STANDBY)
//                        | +------------- clear fault ---------- FAULT
//                        +--------------- release estop -------- ESTOP (torque off)
//   ESTOP from anywhere: a damping phase if torque was on, then torque off, latched. Only
//   RELEASE_ESTOP leaves it (CLEAR_FAULT does not: a fault-clearing loop must not undo an E-stop).
//
// Debounce: ENABLE, CLEAR_FAULT and RELEASE_ESTOP are refused within safety.command_dwell_s of
// the latest mode change (start-up aside), so a storm of requests makes at most one
// torque-raising transition per dwell time; DAMP and ESTOP (towards less torque) are never
// delayed.
//
// A fault in ACTIVE starts a damping phase (safety.damping_duration_s) that ends in FAULT; a
// fault in INIT or STANDBY (no torque on) goes to FAULT at once. A commanded damp ends in
// STANDBY, from which ENABLE re-activates; ENABLE during a commanded damping phase returns to
// ACTIVE. Shutdown (SIGTERM, SIGINT) damps like a commanded damp and then reports
// shutdown_complete().
//
// Tick-side only: every method is noexcept and allocation-free. The RT thread owns the object;
// the LCM thread learns of transitions from the snapshots (the transition counter and the last
// transition travel in each one).

#include <array>
#include <cstddef>
#include <cstdint>

namespace wbcd {

/// Values of wbc_status_t.MODE_* (lcmtypes/wbc_status_t.lcm); a static_assert in the .cc file
/// checks that they agree.
enum class Mode : std::int8_t { kInit = 0, kStandby, kActive, kDamping, kFault, kEstop };

/// Values of wbc_status_t.REASON_*.
enum class Reason : std::int16_t {
  kNone = 0,
  kStartupDone = 1,
  kCommandEnable = 2,
  kCommandDamp = 3,
  kCommandEstop = 4,
  kCommandClearFault = 5,
  kShutdown = 6,
  kDampingDone = 7,
  kSensorTimeout = 8,
  kDriveTimeout = 9,
  kDriveFault = 10,
  kCanBusOff = 11,
  kCanErrorPassive = 12,
  kBackendReadFailed = 13,
  kBackendWriteFailed = 14,
  kInvalidState = 15,
  kQpFailure = 16,
  kStaleReference = 17,
  kJointLimit = 18,
  kTorqueLimit = 19,
  kOverrunStreak = 20,
  kCommandReleaseEstop = 21,
};

/// Requests of command_t.REQUEST_*.
enum class Request : std::int8_t { kNone = 0, kEnable, kDamp, kEstop, kClearFault, kReleaseEstop };

/// Number of Request values (the size of the command counts).
inline constexpr std::size_t kNumRequests = 6;

const char* ToString(Mode mode) noexcept;
const char* ToString(Reason reason) noexcept;

/// Which device or bus a fault is about (the backend's device_names() / bus_names() indices),
/// and its error code: carried with the fault's transitions so that the report names the node.
struct FaultDetail {
  std::int16_t device = -1;
  std::int16_t bus = -1;
  std::uint32_t code = 0;
  std::int16_t joint = -1;  ///< model joint of a joint-limit fault
};

/// One transition (or, for a stale reference, a report in ACTIVE without a mode change).
struct Transition {
  Mode from = Mode::kInit;
  Mode to = Mode::kInit;
  Reason reason = Reason::kNone;
  /// The fault behind it: for DAMPING -> FAULT (reason kDampingDone) the fault that started the
  /// damping phase; otherwise equal to `reason`.
  Reason cause = Reason::kNone;
  std::int64_t tick = 0;     ///< control tick of the transition [-]
  std::int64_t time_us = 0;  ///< CLOCK_MONOTONIC [us]
  FaultDetail detail{};      ///< of `cause`, when it is a device or bus fault
};

class SafetyStateMachine {
 public:
  /// \param damping_duration_us  length of every damping phase [us] (safety.damping_duration_s)
  /// \param dwell_us  ENABLE, CLEAR_FAULT, RELEASE_ESTOP refused this long after a mode change
  ///                  [us] (safety.command_dwell_s)
  explicit SafetyStateMachine(std::int64_t damping_duration_us, std::int64_t dwell_us = 0) noexcept;

  /// INIT -> STANDBY (the backend is up and the first read was good).
  bool StartupDone(std::int64_t tick, std::int64_t now_us) noexcept;
  /// A command. `healthy`: the backend reads and the state is valid now (ENABLE, CLEAR_FAULT and
  /// RELEASE_ESTOP need it; for ENABLE the RT loop also requires every joint inside its limits).
  /// Returns true if it caused a transition; a refused request is counted in refused() (debounced
  /// ones also in debounced()).
  bool Apply(Request request, bool healthy, std::int64_t tick, std::int64_t now_us) noexcept;
  /// The autostart's ENABLE right after start-up (the demo): not an operator request, so not
  /// debounced.
  bool Autostart(std::int64_t tick, std::int64_t now_us) noexcept;
  /// A fault (one of the fault reasons). Returns true if it caused a transition.
  bool Fault(Reason reason, std::int64_t tick, std::int64_t now_us,
             FaultDetail detail = {}) noexcept;
  /// Records a report that changes no mode (the stale reference while ACTIVE): it is published
  /// like a transition, from and to the current mode.
  void Report(Reason reason, std::int64_t tick, std::int64_t now_us) noexcept;
  /// SIGTERM / SIGINT: damp if torque is on, then shutdown_complete().
  void Shutdown(std::int64_t tick, std::int64_t now_us) noexcept;
  /// Ends damping phases whose time is up. Call once per tick, after the events.
  void Advance(std::int64_t tick, std::int64_t now_us) noexcept;

  Mode mode() const noexcept { return mode_; }
  /// ACTIVE: the controller's torque is applied.
  bool controller_active() const noexcept { return mode_ == Mode::kActive; }
  /// A damping phase: joint damping torques only (DAMPING, or ESTOP before torque off).
  bool damping() const noexcept {
    return mode_ == Mode::kDamping || (mode_ == Mode::kEstop && estop_damping_);
  }
  /// Any torque at all (otherwise the tick writes nothing: torque off, brakes on).
  bool torque_on() const noexcept { return controller_active() || damping(); }
  bool shutdown_requested() const noexcept { return shutdown_; }
  /// Shutdown was requested and the robot is torque-off: the loop may end.
  bool shutdown_complete() const noexcept { return shutdown_ && !torque_on(); }

  const Transition& last() const noexcept { return recent_[Slot(transitions_ - 1)]; }
  /// Transition number n (0-based), if it is one of the last kRecent; otherwise the oldest
  /// still kept.
  const Transition& recent(std::int32_t n) const noexcept {
    return recent_[Slot(n < transitions_ - kRecent ? transitions_ - kRecent : n)];
  }
  /// How many of the latest transitions recent() keeps: a tick makes at most three (start-up,
  /// autostart enable, stale report), so a reader that looks once per tick misses none.
  static constexpr std::int32_t kRecent = 8;
  /// Transitions and reports so far [-].
  std::int32_t transitions() const noexcept { return transitions_; }
  /// Requests refused in the current mode so far [-].
  std::int64_t refused() const noexcept { return refused_; }
  /// Of those, refused for coming within the dwell time of a mode change [-].
  std::int64_t debounced() const noexcept { return debounced_; }

 private:
  void Enter(Mode to, Reason reason, Reason cause, std::int64_t tick, std::int64_t now_us) noexcept;
  void StartDamping(Reason reason, Reason cause, std::int64_t tick, std::int64_t now_us) noexcept;

  bool Enable(std::int64_t tick, std::int64_t now_us) noexcept;
  bool Debounced(std::int64_t now_us) const noexcept {
    return mode_changed_ && now_us - last_change_us_ < dwell_us_;
  }

  std::int64_t damping_duration_us_;
  std::int64_t dwell_us_;
  Mode mode_ = Mode::kInit;
  bool mode_changed_ = false;        // a mode change other than start-up happened
  std::int64_t last_change_us_ = 0;  // of the latest one [us]
  static std::size_t Slot(std::int32_t n) noexcept {
    return static_cast<std::size_t>((n < 0 ? 0 : n) % kRecent);
  }
  std::array<Transition, kRecent> recent_{};
  std::int32_t transitions_ = 0;
  std::int64_t refused_ = 0;
  std::int64_t debounced_ = 0;
  std::int64_t damping_end_us_ = 0;
  bool estop_damping_ = false;          // ESTOP still in its damping phase
  Reason fault_cause_ = Reason::kNone;  // the fault of the current damping phase, if any
  FaultDetail fault_detail_{};          // and its device or bus
  FaultDetail detail_{};                // detail of the transition being entered
  bool shutdown_ = false;
};

}  // namespace wbcd
