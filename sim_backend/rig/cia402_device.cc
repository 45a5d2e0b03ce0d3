#include "sim_backend/rig/cia402_device.h"

#include <algorithm>

namespace rig {

using hal::devices::Cia402State;
namespace cia402 = hal::devices::cia402;

namespace {

// The device control commands of CiA 402, decoded from controlword bits 0-3 and 7.
enum class Command : std::uint8_t {
  kNone,  // bit 7 high: fault reset (only its edge acts), no other command
  kShutdown,
  kSwitchOn,  // also "disable operation" (the same bits)
  kEnableOperation,
  kDisableVoltage,
  kQuickStop,
};

Command Decode(std::uint16_t cw) {
  if (cw & cia402::kCwFaultReset) return Command::kNone;
  if (!(cw & cia402::kCwEnableVoltage)) return Command::kDisableVoltage;  // xxxx xx0x
  if (!(cw & cia402::kCwQuickStop)) return Command::kQuickStop;           // xxxx x01x
  if (!(cw & cia402::kCwSwitchOn)) return Command::kShutdown;             // xxxx x110
  if (!(cw & cia402::kCwEnableOperation)) return Command::kSwitchOn;      // xxxx 0111
  return Command::kEnableOperation;                                       // xxxx 1111
}

}  // namespace

Cia402Device::Cia402Device(const Config& config) noexcept
    : EmulatedJointNode(cia402::kCwFaultReset), config_(config) {
  config_.fault_reaction_cycles = std::max(config_.fault_reaction_cycles, 1);
  config_.quick_stop_ramp_cycles = std::max(config_.quick_stop_ramp_cycles, 0);
  // 0x6072 is UNSIGNED16 but the torques are INTEGER16: the limit cannot exceed INT16_MAX.
  config_.max_torque_permille = std::min<std::uint16_t>(config_.max_torque_permille, 32767);
}

std::uint16_t Cia402Device::statusword() const noexcept {
  std::uint16_t sw = hal::devices::StatuswordBits(state_);
  if (state_ != Cia402State::kNotReadyToSwitchOn) {
    // The rig's DC link is always up once the drive has initialised; the drive is always under
    // bus control.
    sw |= cia402::kSwVoltageEnabled | cia402::kSwRemote;
  }
  if (state_ == Cia402State::kOperationEnabled && mode_ == cia402::kModeCst) {
    sw |= cia402::kSwTargetFollowed;
  }
  if (limit_active_) sw |= cia402::kSwInternalLimitActive;
  return sw;
}

std::int16_t Cia402Device::torque_actual() const noexcept {
  const double r = applied_permille_ >= 0.0 ? applied_permille_ + 0.5 : applied_permille_ - 0.5;
  return static_cast<std::int16_t>(r);  // |applied| <= 0x6072 <= INT16_MAX by UpdateTorque
}

bool Cia402Device::torque_enabled() const noexcept {
  return (state_ == Cia402State::kOperationEnabled && mode_ == cia402::kModeCst) ||
         (state_ == Cia402State::kQuickStopActive && applied_permille_ != 0.0);
}

void Cia402Device::InjectFault(std::uint16_t error_code, FaultPersistence persistence) noexcept {
  RecordFault(error_code, persistence);
  // Transition 13 from any state; a fault during the reaction or in FAULT updates the code only.
  if (state_ != Cia402State::kFaultReactionActive && state_ != Cia402State::kFault) {
    state_ = Cia402State::kFaultReactionActive;
    fault_reaction_left_ = config_.fault_reaction_cycles;
  }
}

void Cia402Device::Step() noexcept {
  // Autonomous transitions first; a cycle that takes one ignores the command (one transition per
  // cycle, as the master expects).
  bool moved = false;
  switch (state_) {
    case Cia402State::kNotReadyToSwitchOn:
      state_ = Cia402State::kSwitchOnDisabled;  // transition 1: initialisation done
      moved = true;
      break;
    case Cia402State::kFaultReactionActive:
      // The fault reaction (0x605E) of the emulation is "disable drive": the torque is off at
      // once, the state stays for the configured cycles (transition 14).
      if (--fault_reaction_left_ <= 0) state_ = Cia402State::kFault;
      moved = true;
      break;
    case Cia402State::kQuickStopActive:
      // Options 0..4: when the stop ramp is done, on to SWITCH ON DISABLED (transition 12).
      if (config_.quick_stop_option_code <= 4 &&
          quick_stop_cycles_ >= config_.quick_stop_ramp_cycles) {
        state_ = Cia402State::kSwitchOnDisabled;
        moved = true;
      }
      break;
    default:
      break;
  }
  if (!moved) ApplyCommand();
  EndStep();
  UpdateTorque();
}

void Cia402Device::ApplyCommand() noexcept {
  const Command cmd = Decode(command_word());
  switch (state_) {
    case Cia402State::kSwitchOnDisabled:
      if (cmd == Command::kShutdown) state_ = Cia402State::kReadyToSwitchOn;  // 2
      break;
    case Cia402State::kReadyToSwitchOn:
      if (cmd == Command::kSwitchOn || cmd == Command::kEnableOperation) {
        // 3; with enable operation the drive goes on to OPERATION ENABLED (4) next cycle.
        state_ = Cia402State::kSwitchedOn;
      } else if (cmd == Command::kDisableVoltage || cmd == Command::kQuickStop) {
        state_ = Cia402State::kSwitchOnDisabled;  // 7
      }
      break;
    case Cia402State::kSwitchedOn:
      if (cmd == Command::kEnableOperation) {
        state_ = Cia402State::kOperationEnabled;  // 4
      } else if (cmd == Command::kShutdown) {
        state_ = Cia402State::kReadyToSwitchOn;  // 6
      } else if (cmd == Command::kDisableVoltage || cmd == Command::kQuickStop) {
        state_ = Cia402State::kSwitchOnDisabled;  // 10
      }
      break;
    case Cia402State::kOperationEnabled:
      if (cmd == Command::kSwitchOn) {
        state_ = Cia402State::kSwitchedOn;  // 5 (disable operation)
      } else if (cmd == Command::kShutdown) {
        state_ = Cia402State::kReadyToSwitchOn;  // 8
      } else if (cmd == Command::kDisableVoltage) {
        state_ = Cia402State::kSwitchOnDisabled;  // 9
      } else if (cmd == Command::kQuickStop) {
        state_ = Cia402State::kQuickStopActive;  // 11
        quick_stop_cycles_ = 0;
        quick_stop_start_permille_ = applied_permille_;
      }
      break;
    case Cia402State::kQuickStopActive:
      if (cmd == Command::kDisableVoltage) {
        state_ = Cia402State::kSwitchOnDisabled;  // 12
      } else if (cmd == Command::kEnableOperation && config_.quick_stop_option_code >= 5 &&
                 config_.quick_stop_option_code <= 8) {
        state_ = Cia402State::kOperationEnabled;  // 16
      }
      break;
    case Cia402State::kFault:
      // A latched cause refuses the reset: the drive stays in FAULT and says so again.
      if (TakeResetEdge()) state_ = Cia402State::kSwitchOnDisabled;  // 15
      break;
    default:
      break;
  }
}

void Cia402Device::UpdateTorque() noexcept {
  limit_active_ = false;
  if (state_ == Cia402State::kOperationEnabled && mode_ == cia402::kModeCst) {
    const double max = config_.max_torque_permille;
    double t = target_permille_;
    if (t > max || t < -max) {
      t = std::clamp(t, -max, max);
      limit_active_ = true;
    }
    applied_permille_ = t;
  } else if (state_ == Cia402State::kQuickStopActive) {
    // Linear ramp to zero over quick_stop_ramp_cycles (the emulated quick-stop deceleration).
    ++quick_stop_cycles_;
    const int n = config_.quick_stop_ramp_cycles;
    const double left =
        n > 0 ? std::max(0.0, 1.0 - static_cast<double>(quick_stop_cycles_) / n) : 0.0;
    applied_permille_ = quick_stop_start_permille_ * left;
  } else {
    applied_permille_ = 0.0;
  }
}

}  // namespace rig
