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

bool HydraulicTraits::GoalReached(Goal goal, State state) noexcept {
  switch (goal) {
    case HydraulicGoal::kDisabled:
      return state == HydraulicState::kDisabled;
    case HydraulicGoal::kHold:
      return state == HydraulicState::kHold;
    case HydraulicGoal::kActive:
      return state == HydraulicState::kActive;
  }
  return false;
}

std::uint16_t HydraulicTraits::Command(Goal goal, State state, std::uint16_t status_word) noexcept {
  switch (state) {
    case HydraulicState::kDisabled: {
      // Leave DISABLED only for a node that says it is ready.
      const bool ready = (status_word & hydraulic::kSwReady) != 0;
      return goal != HydraulicGoal::kDisabled && ready ? hydraulic::kCmdHold
                                                       : hydraulic::kCmdDisable;
    }
    case HydraulicState::kHold:
    case HydraulicState::kActive:
      return goal == HydraulicGoal::kActive ? hydraulic::kCmdActive
             : goal == HydraulicGoal::kHold ? hydraulic::kCmdHold
                                            : hydraulic::kCmdDisable;
    default:
      // INIT (the node moves on by itself) or a corrupt status word: the command that locks the
      // joint in every state.
      return hydraulic::kCmdDisable;
  }
}

}  // namespace hal::devices
