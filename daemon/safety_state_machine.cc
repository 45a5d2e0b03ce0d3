#include "daemon/safety_state_machine.h"

#include <wbcd/command_t.hpp>
#include <wbcd/wbc_status_t.hpp>

namespace wbcd {

// The enumerations are the LCM constants: a renumbering in the .lcm files must fail here.
static_assert(static_cast<int>(Mode::kInit) == wbc_status_t::MODE_INIT);
static_assert(static_cast<int>(Mode::kStandby) == wbc_status_t::MODE_STANDBY);
static_assert(static_cast<int>(Mode::kActive) == wbc_status_t::MODE_ACTIVE);
static_assert(static_cast<int>(Mode::kDamping) == wbc_status_t::MODE_DAMPING);
static_assert(static_cast<int>(Mode::kFault) == wbc_status_t::MODE_FAULT);
static_assert(static_cast<int>(Mode::kEstop) == wbc_status_t::MODE_ESTOP);
static_assert(static_cast<int>(Reason::kStartupDone) == wbc_status_t::REASON_STARTUP_DONE);
static_assert(static_cast<int>(Reason::kShutdown) == wbc_status_t::REASON_SHUTDOWN);
static_assert(static_cast<int>(Reason::kDampingDone) == wbc_status_t::REASON_DAMPING_DONE);
static_assert(static_cast<int>(Reason::kBackendReadFailed) ==
              wbc_status_t::REASON_BACKEND_READ_FAILED);
static_assert(static_cast<int>(Reason::kStaleReference) == wbc_status_t::REASON_STALE_REFERENCE);
static_assert(static_cast<int>(Reason::kOverrunStreak) == wbc_status_t::REASON_OVERRUN_STREAK);
static_assert(static_cast<int>(Reason::kCommandReleaseEstop) ==
              wbc_status_t::REASON_COMMAND_RELEASE_ESTOP);
static_assert(static_cast<int>(Request::kEnable) == command_t::REQUEST_ENABLE);
static_assert(static_cast<int>(Request::kDamp) == command_t::REQUEST_DAMP);
static_assert(static_cast<int>(Request::kEstop) == command_t::REQUEST_ESTOP);
static_assert(static_cast<int>(Request::kClearFault) == command_t::REQUEST_CLEAR_FAULT);
static_assert(static_cast<int>(Request::kReleaseEstop) == command_t::REQUEST_RELEASE_ESTOP);
static_assert(kNumRequests == command_t::REQUEST_RELEASE_ESTOP + 1);

const char* ToString(Mode mode) noexcept {
  switch (mode) {
    case Mode::kInit:
      return "INIT";
    case Mode::kStandby:
      return "STANDBY";
    case Mode::kActive:
      return "ACTIVE";
    case Mode::kDamping:
      return "DAMPING";
    case Mode::kFault:
      return "FAULT";
    case Mode::kEstop:
      return "ESTOP";
  }
  return "?";
}

const char* ToString(Reason reason) noexcept {
  switch (reason) {
    case Reason::kNone:
      return "none";
    case Reason::kStartupDone:
      return "startup_done";
    case Reason::kCommandEnable:
      return "command_enable";
    case Reason::kCommandDamp:
      return "command_damp";
    case Reason::kCommandEstop:
      return "command_estop";
    case Reason::kCommandClearFault:
      return "command_clear_fault";
    case Reason::kShutdown:
      return "shutdown";
    case Reason::kDampingDone:
      return "damping_done";
    case Reason::kSensorTimeout:
      return "sensor_timeout";
    case Reason::kDriveTimeout:
      return "drive_timeout";
    case Reason::kDriveFault:
      return "drive_fault";
    case Reason::kCanBusOff:
      return "can_bus_off";
    case Reason::kCanErrorPassive:
      return "can_error_passive";
    case Reason::kBackendReadFailed:
      return "backend_read_failed";
    case Reason::kBackendWriteFailed:
      return "backend_write_failed";
    case Reason::kInvalidState:
      return "invalid_state";
    case Reason::kQpFailure:
      return "qp_failure";
    case Reason::kStaleReference:
      return "stale_reference";
    case Reason::kJointLimit:
      return "joint_limit";
    case Reason::kTorqueLimit:
      return "torque_limit";
    case Reason::kOverrunStreak:
      return "overrun_streak";
    case Reason::kCommandReleaseEstop:
      return "command_release_estop";
  }
  return "?";
}

SafetyStateMachine::SafetyStateMachine(std::int64_t damping_duration_us,
                                       std::int64_t dwell_us) noexcept
    : damping_duration_us_(damping_duration_us), dwell_us_(dwell_us) {}

void SafetyStateMachine::Enter(Mode to, Reason reason, Reason cause, std::int64_t tick,
                               std::int64_t now_us) noexcept {
  recent_[Slot(transitions_)] = Transition{mode_, to, reason, cause, tick, now_us, detail_};
  detail_ = {};
  if (to != mode_ && reason != Reason::kStartupDone) {
    mode_changed_ = true;
    last_change_us_ = now_us;
  }
  mode_ = to;
  ++transitions_;
}

void SafetyStateMachine::StartDamping(Reason reason, Reason cause, std::int64_t tick,
                                      std::int64_t now_us) noexcept {
  fault_cause_ = cause;
  fault_detail_ = detail_;
  damping_end_us_ = now_us + damping_duration_us_;
  Enter(Mode::kDamping, reason, cause, tick, now_us);
}

bool SafetyStateMachine::StartupDone(std::int64_t tick, std::int64_t now_us) noexcept {
  if (mode_ != Mode::kInit) return false;
  Enter(Mode::kStandby, Reason::kStartupDone, Reason::kStartupDone, tick, now_us);
  return true;
}

bool SafetyStateMachine::Enable(std::int64_t tick, std::int64_t now_us) noexcept {
  if (shutdown_) return false;
  if (mode_ == Mode::kStandby || (mode_ == Mode::kDamping && fault_cause_ == Reason::kNone)) {
    Enter(Mode::kActive, Reason::kCommandEnable, Reason::kCommandEnable, tick, now_us);
    return true;
  }
  return false;
}

bool SafetyStateMachine::Autostart(std::int64_t tick, std::int64_t now_us) noexcept {
  return Enable(tick, now_us);
}

bool SafetyStateMachine::Apply(Request request, bool healthy, std::int64_t tick,
                               std::int64_t now_us) noexcept {
  // Requests towards more torque wait for the dwell time after a mode change.
  const bool raises = request == Request::kEnable || request == Request::kClearFault ||
                      request == Request::kReleaseEstop;
  if (raises && Debounced(now_us)) {
    ++debounced_;
    ++refused_;
    return false;
  }
  switch (request) {
    case Request::kNone:
      return false;
    case Request::kEstop:
      if (mode_ == Mode::kEstop) return false;  // already latched: nothing to do, not refused
      // The damping phase only makes sense where torque was on.
      estop_damping_ = torque_on();
      damping_end_us_ = now_us + damping_duration_us_;
      Enter(Mode::kEstop, Reason::kCommandEstop, Reason::kCommandEstop, tick, now_us);
      return true;
    case Request::kEnable:
      if (healthy && Enable(tick, now_us)) return true;
      break;
    case Request::kDamp:
      if (mode_ == Mode::kActive) {
        StartDamping(Reason::kCommandDamp, Reason::kNone, tick, now_us);
        return true;
      }
      break;
    case Request::kClearFault:
      // Only once torque is off, and only if what faulted works again. Not out of ESTOP.
      if (healthy && !shutdown_ && mode_ == Mode::kFault) {
        fault_cause_ = Reason::kNone;
        Enter(Mode::kStandby, Reason::kCommandClearFault, Reason::kCommandClearFault, tick, now_us);
        return true;
      }
      break;
    case Request::kReleaseEstop:
      if (healthy && !shutdown_ && mode_ == Mode::kEstop && !estop_damping_) {
        fault_cause_ = Reason::kNone;
        Enter(Mode::kStandby, Reason::kCommandReleaseEstop, Reason::kCommandReleaseEstop, tick,
              now_us);
        return true;
      }
      break;
  }
  ++refused_;
  return false;
}

bool SafetyStateMachine::Fault(Reason reason, std::int64_t tick, std::int64_t now_us,
                               FaultDetail detail) noexcept {
  switch (mode_) {
    case Mode::kActive:
      detail_ = detail;
      StartDamping(reason, reason, tick, now_us);
      return true;
    case Mode::kDamping:
      // Already damping (commanded or shutdown): the phase now ends in FAULT. The first fault
      // is the one reported.
      if (fault_cause_ == Reason::kNone) {
        fault_cause_ = reason;
        fault_detail_ = detail;
      }
      return false;
    case Mode::kInit:
    case Mode::kStandby:
      // No torque on: nothing to damp.
      detail_ = detail;
      Enter(Mode::kFault, reason, reason, tick, now_us);
      return true;
    case Mode::kFault:
    case Mode::kEstop:
      return false;  // already safe; the first cause stays the reported one
  }
  return false;
}

void SafetyStateMachine::Report(Reason reason, std::int64_t tick, std::int64_t now_us) noexcept {
  Enter(mode_, reason, reason, tick, now_us);
}

void SafetyStateMachine::Shutdown(std::int64_t tick, std::int64_t now_us) noexcept {
  if (shutdown_) return;
  shutdown_ = true;
  if (mode_ == Mode::kActive) StartDamping(Reason::kShutdown, Reason::kNone, tick, now_us);
}

void SafetyStateMachine::Advance(std::int64_t tick, std::int64_t now_us) noexcept {
  if (mode_ == Mode::kDamping && now_us >= damping_end_us_) {
    if (fault_cause_ != Reason::kNone) {
      detail_ = fault_detail_;
      Enter(Mode::kFault, Reason::kDampingDone, fault_cause_, tick, now_us);
    } else {
      const Reason reason = shutdown_ ? Reason::kShutdown : Reason::kDampingDone;
      Enter(Mode::kStandby, reason, reason, tick, now_us);
    }
  } else if (mode_ == Mode::kEstop && estop_damping_ && now_us >= damping_end_us_) {
    estop_damping_ = false;  // torque off; still ESTOP (latched), no mode change
  }
}

}  // namespace wbcd
