#include "sim_backend/rig/hydraulic_joint_device.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hal/devices/saturate.h"

namespace rig {

using hal::devices::HydraulicState;
namespace hydraulic = hal::devices::hydraulic;

HydraulicJointDevice::HydraulicJointDevice(const Config& config) noexcept
    : EmulatedJointNode(hydraulic::kCwFaultReset), config_(config) {
  config_.init_cycles = std::max(config_.init_cycles, 1);
  init_left_ = config_.init_cycles;
  // Exact discretisation of dtau/dt = 2 pi f (tau_sp - tau) over one cycle.
  alpha_ = 1.0 - std::exp(-2.0 * std::numbers::pi * config_.torque_bandwidth_hz * config_.cycle_s);
  UpdateActuator();
}

std::uint16_t HydraulicJointDevice::status_word() const noexcept {
  std::uint16_t sw = hal::devices::HydraulicStateBit(state_);
  if (state_ == HydraulicState::kInit) return sw;
  sw |= hydraulic::kSwRemote;
  if (state_ != HydraulicState::kFault) sw |= hydraulic::kSwReady;
  if (state_ == HydraulicState::kActive) sw |= hydraulic::kSwSetpointFollowed;
  if (limit_active_) sw |= hydraulic::kSwLimitActive;
  return sw;
}

std::int16_t HydraulicJointDevice::torque_actual() const noexcept {
  return hal::devices::SaturateToInt16(torque_nm_ / config_.nm_per_lsb);
}

std::uint16_t HydraulicJointDevice::pressure_a() const noexcept {
  return hydraulic::EncodePressure(pressure_a_mpa_);
}
std::uint16_t HydraulicJointDevice::pressure_b() const noexcept {
  return hydraulic::EncodePressure(pressure_b_mpa_);
}
std::uint16_t HydraulicJointDevice::supply_pressure() const noexcept {
  return hydraulic::EncodePressure(config_.supply_pressure_mpa);
}

void HydraulicJointDevice::InjectFault(std::uint16_t error_code,
                                       FaultPersistence persistence) noexcept {
  RecordFault(error_code, persistence);
  if (state_ != HydraulicState::kFault) {
    // The valve closes at once: no fault-reaction state (a closed valve is the safe state of a
    // loaded hydraulic joint, so there is nothing to ramp down). The hold starts from the torque
    // the joint carried.
    state_ = HydraulicState::kFault;
    held_torque_nm_ = torque_nm_;
  }
}

void HydraulicJointDevice::Step() noexcept {
  if (state_ == HydraulicState::kInit) {
    if (--init_left_ <= 0) state_ = HydraulicState::kDisabled;
  } else {
    ApplyCommand();
  }
  EndStep();
  UpdateActuator();
}

void HydraulicJointDevice::ApplyCommand() noexcept {
  const std::uint16_t cw = command_word();
  const bool hold = (cw & hydraulic::kCwHoldEnable) != 0;
  const bool active = hold && (cw & hydraulic::kCwActiveEnable) != 0;
  switch (state_) {
    case HydraulicState::kDisabled:
      if (hold) state_ = HydraulicState::kHold;  // even with bit 2: one transition per cycle
      break;
    case HydraulicState::kHold:
      if (!hold) {
        state_ = HydraulicState::kDisabled;
      } else if (active) {
        // Bumpless: the torque loop starts from the torque the hold carried.
        state_ = HydraulicState::kActive;
        torque_nm_ = held_torque_nm_;
      }
      break;
    case HydraulicState::kActive:
      if (!hold || !active) {
        state_ = hold ? HydraulicState::kHold : HydraulicState::kDisabled;
        held_torque_nm_ = torque_nm_;  // the hold takes over the load the actuator carried
      }
      break;
    case HydraulicState::kFault:
      // Always to DISABLED: the master runs the sequence again. A latched cause refuses it.
      if (TakeResetEdge()) state_ = HydraulicState::kDisabled;
      break;
    default:
      break;
  }
}

void HydraulicJointDevice::UpdateActuator() noexcept {
  limit_active_ = false;
  if (state_ == HydraulicState::kActive) {
    double setpoint = setpoint_lsb_ * config_.nm_per_lsb;
    if (std::abs(setpoint) > config_.max_torque_nm) {
      setpoint = std::clamp(setpoint, -config_.max_torque_nm, config_.max_torque_nm);
      limit_active_ = true;
    }
    torque_nm_ += alpha_ * (setpoint - torque_nm_);
  } else {
    torque_nm_ = held_torque_nm_;
  }
  // Chamber pressures that carry torque_nm_ (header comment), clamped to [0, supply]: a torque
  // beyond supply * A * r shows as one chamber at supply and the other at 0.
  const double supply = config_.supply_pressure_mpa;
  const double dp_mpa = torque_nm_ / (config_.piston_area_m2 * config_.lever_arm_m) * 1e-6;
  const double mean = 0.5 * supply;
  pressure_a_mpa_ = std::clamp(mean + 0.5 * dp_mpa, 0.0, supply);
  pressure_b_mpa_ = std::clamp(mean - 0.5 * dp_mpa, 0.0, supply);
}

}  // namespace rig
