#include "hal/devices/cia402.h"

namespace hal::devices {

using cia402::kCmdDisableVoltage;
using cia402::kCmdEnableOperation;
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

bool Cia402Traits::GoalReached(Goal goal, State state) noexcept {
  switch (goal) {
    case Cia402Goal::kDisabled:
      return state == Cia402State::kSwitchOnDisabled;
    case Cia402Goal::kEnabled:
      return state == Cia402State::kOperationEnabled;
    case Cia402Goal::kQuickStop:
      return state == Cia402State::kQuickStopActive || state == Cia402State::kSwitchOnDisabled;
  }
  return false;
}

std::uint16_t Cia402Traits::Command(Goal goal, State state, std::uint16_t /*sw*/) noexcept {
  switch (goal) {
    case Cia402Goal::kDisabled:
      // Disable voltage is a valid command in every state but FAULT (transitions 7, 9, 10, 12)
      // and goes straight to SWITCH ON DISABLED.
      return kCmdDisableVoltage;
    case Cia402Goal::kQuickStop:
      // OPERATION ENABLED -> QUICK STOP ACTIVE (11); READY / SWITCHED ON -> SWITCH ON DISABLED
      // (7, 10); elsewhere it changes nothing.
      return kCmdQuickStop;
    case Cia402Goal::kEnabled:
      break;
  }
  switch (state) {
    case Cia402State::kSwitchOnDisabled:
      return kCmdShutdown;  // transition 2
    case Cia402State::kReadyToSwitchOn:
      return kCmdSwitchOn;  // transition 3
    case Cia402State::kSwitchedOn:
    case Cia402State::kOperationEnabled:
      return kCmdEnableOperation;  // transition 4, then hold
    case Cia402State::kQuickStopActive:
      // Back through SWITCH ON DISABLED (12) rather than transition 16, which only some
      // quick-stop option codes (5..8) allow.
      return kCmdDisableVoltage;
    default:
      // NOT READY (the drive moves on by itself) or an unknown statusword.
      return kCmdDisableVoltage;
  }
}

}  // namespace hal::devices
