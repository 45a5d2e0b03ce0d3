#pragma once
// DeviceMaster: the goal and fault-reset machine that the CiA 402 master and the hydraulic joint
// master share (docs/can-devices.md, "Conventions common to every profile"). Each cycle it takes
// the latest status word and returns the command word to send: a level, computed from the goal
// and the state. A FAULT is left only after RequestFaultReset(), by an edge of the profile's
// reset bit (one cycle low, then high until the node leaves FAULT); a request still unanswered
// after kFaultResetTimeoutCycles is dropped (reset_failed()), and a request made while the node
// was not in fault is dropped too, so that it can never reset a later fault.
//
// The profile gives its states, goals and commands as a traits type:
//
//   using State = ...;  using Goal = ...;
//   static constexpr State kInitialState;  static constexpr Goal kInitialGoal;
//   static constexpr std::uint16_t kCmdDisable;     // sent in FAULT and while it stops
//   static constexpr std::uint16_t kCmdFaultReset;  // the reset bit high
//   static State Decode(std::uint16_t status_word) noexcept;
//   static bool IsFault(State) noexcept;          // the reset edge acts here
//   static bool IsFaultReaction(State) noexcept;  // stopping on its own: the edge starts again
//   static std::uint16_t Command(Goal, State, std::uint16_t status_word) noexcept;  // no fault
//   static bool GoalReached(Goal, State) noexcept;
//   static bool TorqueApplied(Goal, State) noexcept;
//   static bool PassesSetpoint(Goal, State) noexcept;
//
// Everything is noexcept and allocation-free; one instance per node.

#include <cstdint>

namespace hal::devices {

template <typename Traits>
class DeviceMaster {
 public:
  using State = typename Traits::State;
  using Goal = typename Traits::Goal;

  /// Cycles to keep the reset bit high after the edge while waiting for the node to leave FAULT.
  static constexpr int kFaultResetTimeoutCycles = 50;

  void set_goal(Goal goal) noexcept { goal_ = goal; }
  Goal goal() const noexcept { return goal_; }

  /// Asks for one fault reset (effective only while the node reports FAULT).
  void RequestFaultReset() noexcept {
    if (phase_ == Phase::kIdle) phase_ = Phase::kRequested;
    reset_failed_ = false;
  }

  /// Takes the latest status word and returns the command word to send.
  std::uint16_t Update(std::uint16_t status_word) noexcept {
    state_ = Traits::Decode(status_word);
    if (Traits::IsFault(state_)) {
      command_ = FaultCommand();
    } else if (Traits::IsFaultReaction(state_)) {
      // Still stopping; a reset asked now is carried out once the node reports FAULT. An edge
      // already sent is lost to the new fault, so start the edge again.
      if (phase_ != Phase::kIdle) phase_ = Phase::kRequested;
      command_ = Traits::kCmdDisable;
    } else {
      // Out of FAULT: a finished reset ends here, a stale request is dropped.
      phase_ = Phase::kIdle;
      command_ = Traits::Command(goal_, state_, status_word);
    }
    return command_;
  }

  /// The setpoint to send with the last command: `desired` where the profile passes it (the
  /// goal asks for torque and the state takes it), else 0.
  std::int16_t Setpoint(std::int16_t desired) const noexcept {
    return Traits::PassesSetpoint(goal_, state_) ? desired : std::int16_t{0};
  }

  /// The state decoded from the last status word.
  State state() const noexcept { return state_; }
  /// Whether the node applies the setpoint's torque (its enabled state with the torque goal).
  bool torque_applied() const noexcept { return Traits::TorqueApplied(goal_, state_); }
  /// Whether the node reports FAULT (or is on its way there).
  bool in_fault() const noexcept {
    return Traits::IsFault(state_) || Traits::IsFaultReaction(state_);
  }
  bool goal_reached() const noexcept { return Traits::GoalReached(goal_, state_); }
  bool fault_reset_pending() const noexcept { return phase_ != Phase::kIdle; }
  /// The last reset request timed out with the node still in FAULT.
  bool reset_failed() const noexcept { return reset_failed_; }
  /// The last command word returned by Update.
  std::uint16_t command() const noexcept { return command_; }

 private:
  enum class Phase : std::uint8_t { kIdle, kRequested, kLow, kHigh };

  std::uint16_t FaultCommand() noexcept {
    switch (phase_) {
      case Phase::kIdle:
        return Traits::kCmdDisable;
      case Phase::kRequested:
        phase_ = Phase::kLow;
        return Traits::kCmdDisable;
      case Phase::kLow:
        phase_ = Phase::kHigh;
        wait_cycles_ = 0;
        return Traits::kCmdFaultReset;
      case Phase::kHigh:
        if (++wait_cycles_ > kFaultResetTimeoutCycles) {
          phase_ = Phase::kIdle;
          reset_failed_ = true;
          return Traits::kCmdDisable;
        }
        return Traits::kCmdFaultReset;
    }
    return Traits::kCmdDisable;
  }

  Goal goal_ = Traits::kInitialGoal;
  State state_ = Traits::kInitialState;
  Phase phase_ = Phase::kIdle;
  int wait_cycles_ = 0;
  bool reset_failed_ = false;
  std::uint16_t command_ = Traits::kCmdDisable;
};

}  // namespace hal::devices
