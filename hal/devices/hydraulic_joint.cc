#include "hal/devices/hydraulic_joint.h"

#include "hal/devices/saturate.h"

namespace hal::devices {

namespace hydraulic {

std::uint16_t EncodePressure(double p_mpa) noexcept {
  return SaturateToUint16(p_mpa / kPressureMpaPerLsb);
}

double DecodePressure(std::uint16_t value) noexcept { return value * kPressureMpaPerLsb; }

}  // namespace hydraulic

const char* ToString(HydraulicState state) noexcept {
  switch (state) {
    case HydraulicState::kInit:
      return "INIT";
    case HydraulicState::kDisabled:
      return "DISABLED";
    case HydraulicState::kHold:
      return "HOLD";
    case HydraulicState::kActive:
      return "ACTIVE";
    case HydraulicState::kFault:
      return "FAULT";
    case HydraulicState::kUnknown:
      break;
  }
  return "UNKNOWN";
}

HydraulicState DecodeHydraulicStatus(std::uint16_t status_word) noexcept {
  switch (status_word & hydraulic::kSwStateMask) {
    case 0:
      return HydraulicState::kInit;
    case hydraulic::kSwDisabled:
      return HydraulicState::kDisabled;
    case hydraulic::kSwHold:
      return HydraulicState::kHold;
    case hydraulic::kSwActive:
      return HydraulicState::kActive;
    case hydraulic::kSwFault:
      return HydraulicState::kFault;
    default:
      return HydraulicState::kUnknown;  // more than one state bit: a corrupt status word
  }
}

std::uint16_t HydraulicStateBit(HydraulicState state) noexcept {
  switch (state) {
    case HydraulicState::kDisabled:
      return hydraulic::kSwDisabled;
    case HydraulicState::kHold:
      return hydraulic::kSwHold;
    case HydraulicState::kActive:
      return hydraulic::kSwActive;
    case HydraulicState::kFault:
      return hydraulic::kSwFault;
    default:
      return 0;
  }
}

void HydraulicJointMaster::RequestFaultReset() noexcept {
  if (reset_phase_ == ResetPhase::kIdle) reset_phase_ = ResetPhase::kRequested;
  reset_failed_ = false;
}

bool HydraulicJointMaster::goal_reached() const noexcept {
  switch (goal_) {
    case HydraulicGoal::kDisabled:
      return state_ == HydraulicState::kDisabled;
    case HydraulicGoal::kHold:
      return state_ == HydraulicState::kHold;
    case HydraulicGoal::kActive:
      return state_ == HydraulicState::kActive;
  }
  return false;
}

std::uint16_t HydraulicJointMaster::Update(std::uint16_t status_word) noexcept {
  state_ = DecodeHydraulicStatus(status_word);

  if (state_ == HydraulicState::kFault) {
    // Reset edge on bit 3: one cycle low, then high until the node leaves FAULT (or time-out).
    switch (reset_phase_) {
      case ResetPhase::kIdle:
        control_word_ = hydraulic::kCmdDisable;
        break;
      case ResetPhase::kRequested:
        reset_phase_ = ResetPhase::kLow;
        control_word_ = hydraulic::kCmdDisable;
        break;
      case ResetPhase::kLow:
        reset_phase_ = ResetPhase::kHigh;
        reset_wait_cycles_ = 0;
        control_word_ = hydraulic::kCmdFaultReset;
        break;
      case ResetPhase::kHigh:
        if (++reset_wait_cycles_ > kFaultResetTimeoutCycles) {
          reset_phase_ = ResetPhase::kIdle;
          reset_failed_ = true;
          control_word_ = hydraulic::kCmdDisable;
        } else {
          control_word_ = hydraulic::kCmdFaultReset;
        }
        break;
    }
    return control_word_;
  }
  // Out of FAULT: a finished reset ends; a stale request is dropped (see Cia402Master).
  reset_phase_ = ResetPhase::kIdle;

  const bool ready = (status_word & hydraulic::kSwReady) != 0;
  switch (state_) {
    case HydraulicState::kDisabled:
      // Leave DISABLED only for a node that says it is ready.
      control_word_ = (goal_ != HydraulicGoal::kDisabled && ready) ? hydraulic::kCmdHold
                                                                   : hydraulic::kCmdDisable;
      break;
    case HydraulicState::kHold:
    case HydraulicState::kActive:
      control_word_ = goal_ == HydraulicGoal::kActive ? hydraulic::kCmdActive
                      : goal_ == HydraulicGoal::kHold ? hydraulic::kCmdHold
                                                      : hydraulic::kCmdDisable;
      break;
    default:
      // INIT (the node moves on by itself) or a corrupt status word: the command that locks the
      // joint in every state.
      control_word_ = hydraulic::kCmdDisable;
      break;
  }
  return control_word_;
}

}  // namespace hal::devices
