#include "hal/devices/cia402.h"

namespace hal::devices {

using cia402::kCmdDisableVoltage;
using cia402::kCmdEnableOperation;
using cia402::kCmdFaultReset;
using cia402::kCmdQuickStop;
using cia402::kCmdShutdown;
using cia402::kCmdSwitchOn;

const char* ToString(Cia402State state) noexcept {
  switch (state) {
    case Cia402State::kNotReadyToSwitchOn:
      return "NOT READY TO SWITCH ON";
    case Cia402State::kSwitchOnDisabled:
      return "SWITCH ON DISABLED";
    case Cia402State::kReadyToSwitchOn:
      return "READY TO SWITCH ON";
    case Cia402State::kSwitchedOn:
      return "SWITCHED ON";
    case Cia402State::kOperationEnabled:
      return "OPERATION ENABLED";
    case Cia402State::kQuickStopActive:
      return "QUICK STOP ACTIVE";
    case Cia402State::kFaultReactionActive:
      return "FAULT REACTION ACTIVE";
    case Cia402State::kFault:
      return "FAULT";
    case Cia402State::kUnknown:
      break;
  }
  return "UNKNOWN";
}

Cia402State DecodeStatusword(std::uint16_t sw) noexcept {
  // CiA 402 statusword decoding: bits 0-3, 5 and 6. The states in which the quick stop bit 5 is
  // undefined are tested with mask 0x4F, the others with 0x6F.
  const std::uint16_t m4f = sw & 0x4F;
  const std::uint16_t m6f = sw & 0x6F;
  if (m4f == 0x00) return Cia402State::kNotReadyToSwitchOn;
  if (m4f == 0x40) return Cia402State::kSwitchOnDisabled;
  if (m6f == 0x21) return Cia402State::kReadyToSwitchOn;
  if (m6f == 0x23) return Cia402State::kSwitchedOn;
  if (m6f == 0x27) return Cia402State::kOperationEnabled;
  if (m6f == 0x07) return Cia402State::kQuickStopActive;
  if (m4f == 0x0F) return Cia402State::kFaultReactionActive;
  if (m4f == 0x08) return Cia402State::kFault;
  return Cia402State::kUnknown;
}

std::uint16_t StatuswordBits(Cia402State state) noexcept {
  switch (state) {
    case Cia402State::kNotReadyToSwitchOn:
      return 0x00;
    case Cia402State::kSwitchOnDisabled:
      return 0x40;
    case Cia402State::kReadyToSwitchOn:
      return 0x21;
    case Cia402State::kSwitchedOn:
      return 0x23;
    case Cia402State::kOperationEnabled:
      return 0x27;
    case Cia402State::kQuickStopActive:
      return 0x07;
    case Cia402State::kFaultReactionActive:
      return 0x0F;
    case Cia402State::kFault:
      return 0x08;
    case Cia402State::kUnknown:
      break;
  }
  // Not a state: bits that match no mask (switch on disabled together with fault).
  return 0x48;
}

void Cia402Master::RequestFaultReset() noexcept {
  if (reset_phase_ == ResetPhase::kIdle) reset_phase_ = ResetPhase::kRequested;
  reset_failed_ = false;
}

bool Cia402Master::goal_reached() const noexcept {
  switch (goal_) {
    case Cia402Goal::kDisabled:
      return state_ == Cia402State::kSwitchOnDisabled;
    case Cia402Goal::kEnabled:
      return state_ == Cia402State::kOperationEnabled;
    case Cia402Goal::kQuickStop:
      return state_ == Cia402State::kQuickStopActive || state_ == Cia402State::kSwitchOnDisabled;
  }
  return false;
}

std::uint16_t Cia402Master::FaultCommand() noexcept {
  // The fault reset acts on a rising edge of bit 7 (CiA 402 transition 15): one cycle with the
  // bit low, then high until the drive leaves FAULT or the wait times out.
  switch (reset_phase_) {
    case ResetPhase::kIdle:
      return kCmdDisableVoltage;
    case ResetPhase::kRequested:
      reset_phase_ = ResetPhase::kLow;
      return kCmdDisableVoltage;
    case ResetPhase::kLow:
      reset_phase_ = ResetPhase::kHigh;
      reset_wait_cycles_ = 0;
      return kCmdFaultReset;
    case ResetPhase::kHigh:
      if (++reset_wait_cycles_ > kFaultResetTimeoutCycles) {
        reset_phase_ = ResetPhase::kIdle;
        reset_failed_ = true;
        return kCmdDisableVoltage;
      }
      return kCmdFaultReset;
  }
  return kCmdDisableVoltage;
}

std::uint16_t Cia402Master::Update(std::uint16_t statusword) noexcept {
  state_ = DecodeStatusword(statusword);

  if (state_ == Cia402State::kFault) {
    controlword_ = FaultCommand();
    return controlword_;
  }
  if (state_ == Cia402State::kFaultReactionActive) {
    // The drive is still stopping; a reset asked now is carried out once it reports FAULT. An
    // edge already sent is lost to the new fault, so start the edge again.
    if (reset_phase_ != ResetPhase::kIdle) reset_phase_ = ResetPhase::kRequested;
    controlword_ = kCmdDisableVoltage;
    return controlword_;
  }
  // Out of FAULT: a finished reset ends here; a request made while the drive was not in FAULT is
  // dropped, so that it can never reset a later fault without being asked again.
  reset_phase_ = ResetPhase::kIdle;

  switch (goal_) {
    case Cia402Goal::kDisabled:
      // Disable voltage is a valid command in every state but FAULT (transitions 7, 9, 10, 12)
      // and goes straight to SWITCH ON DISABLED.
      controlword_ = kCmdDisableVoltage;
      break;
    case Cia402Goal::kQuickStop:
      // OPERATION ENABLED -> QUICK STOP ACTIVE (11); READY / SWITCHED ON -> SWITCH ON DISABLED
      // (7, 10); elsewhere it changes nothing.
      controlword_ = kCmdQuickStop;
      break;
    case Cia402Goal::kEnabled:
      switch (state_) {
        case Cia402State::kSwitchOnDisabled:
          controlword_ = kCmdShutdown;  // transition 2
          break;
        case Cia402State::kReadyToSwitchOn:
          controlword_ = kCmdSwitchOn;  // transition 3
          break;
        case Cia402State::kSwitchedOn:
        case Cia402State::kOperationEnabled:
          controlword_ = kCmdEnableOperation;  // transition 4, then hold
          break;
        case Cia402State::kQuickStopActive:
          // Back through SWITCH ON DISABLED (12) rather than transition 16, which only some
          // quick-stop option codes (5..8) allow.
          controlword_ = kCmdDisableVoltage;
          break;
        default:
          // NOT READY (the drive moves on by itself) or an unknown statusword.
          controlword_ = kCmdDisableVoltage;
          break;
      }
      break;
  }
  return controlword_;
}

}  // namespace hal::devices
