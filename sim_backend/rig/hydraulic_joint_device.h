#pragma once
// rig::HydraulicJointDevice: the emulated hydraulic joint node of the vcan test rig (the 12 leg
// joints), the other side of hal::devices::HydraulicJointMaster. It runs the node's FSM
// (hal/devices/hydraulic_joint.h, docs/can-devices.md "Hydraulic joint nodes") and a small model
// of the actuator: in ACTIVE the joint torque follows the setpoint through a first-order lag of
// the configured bandwidth; in every other state the valve is closed and the joint is held (the
// rig applies a stiff joint hold when joint_mode() is kHeld, and reports the torque the hold
// carries with SetHeldTorque). The chamber pressures are those that carry the joint torque:
//
//   p_A - p_B = tau / (A * r),  p_A + p_B = 2 * p_mean,  p_mean = supply / 2,  each in [0, supply]
//
// with A the piston area and r a constant lever arm (a real cylinder's lever arm varies with the
// joint angle; constant is enough for a protocol emulation).

#include <cstdint>

#include "hal/devices/emergency.h"
#include "hal/devices/hydraulic_joint.h"
#include "sim_backend/rig/emulated_joint_node.h"

namespace rig {

class HydraulicJointDevice : public EmulatedJointNode {
 public:
  struct Config {
    double cycle_s = 1e-3;              ///< Step() period [s]
    double torque_bandwidth_hz = 30.0;  ///< -3 dB bandwidth of the torque response [Hz]
    double nm_per_lsb = 0.01;           ///< 0x2111 [N m per LSB of 0x2110 / 0x2122]
    double max_torque_nm = 250.0;       ///< 0x2112 [N m]: setpoints saturate here
    double piston_area_m2 = 3.0e-4;     ///< A [m^2] (equal for both chambers)
    double lever_arm_m = 0.045;         ///< r [m]
    double supply_pressure_mpa = 20.0;  ///< [MPa]
    int init_cycles = 1;                ///< cycles in INIT before DISABLED (>= 1)
  };

  /// How the rig's world must treat the joint.
  enum class JointMode : std::uint8_t {
    kHeld,    ///< valve closed: apply a stiff hold at the current position
    kTorque,  ///< ACTIVE: apply actuator_torque_nm()
  };

  HydraulicJointDevice() noexcept : HydraulicJointDevice(Config{}) {}
  explicit HydraulicJointDevice(const Config& config) noexcept;

  // --- From the master (RPDO values, applied at the SYNC) ---
  /// Control word 0x2100. A 0 -> 1 change of bit 3 between two calls is a fault reset edge.
  void OnControlWord(std::uint16_t control_word) noexcept { TakeCommandWord(control_word); }
  /// Torque setpoint 0x2110 [LSB of 0x2111], in the device's sense.
  void OnTorqueSetpoint(std::int16_t value) noexcept { setpoint_lsb_ = value; }

  /// One SYNC period: at most one FSM transition, then the actuator model.
  void Step() noexcept;

  // --- From the rig's world (device sense) ---
  // SetPositionActual (0x2120) and SetVelocityActual (0x2121): EmulatedJointNode.
  /// The torque the hold carries while kHeld [N m] (what the load cell then measures).
  void SetHeldTorque(double tau_nm) noexcept { held_torque_nm_ = tau_nm; }

  // --- To the master (TPDO values, EMCY) ---
  std::uint16_t status_word() const noexcept;
  hal::devices::HydraulicState state() const noexcept { return state_; }
  /// Load-cell joint torque 0x2122 [LSB of 0x2111], saturated at INT16.
  std::int16_t torque_actual() const noexcept;
  std::uint16_t pressure_a() const noexcept;       ///< 0x2130 [0.01 MPa]
  std::uint16_t pressure_b() const noexcept;       ///< 0x2131 [0.01 MPa]
  std::uint16_t supply_pressure() const noexcept;  ///< 0x2132 [0.01 MPa]
  const Config& config() const noexcept { return config_; }

  // --- To the rig's world ---
  JointMode joint_mode() const noexcept {
    return state_ == hal::devices::HydraulicState::kActive ? JointMode::kTorque : JointMode::kHeld;
  }
  /// The actuator torque in ACTIVE [N m, device sense]; the held torque otherwise.
  double actuator_torque_nm() const noexcept { return torque_nm_; }
  double pressure_a_mpa() const noexcept { return pressure_a_mpa_; }
  double pressure_b_mpa() const noexcept { return pressure_b_mpa_; }

  // --- Fault hooks (the rig's command line) ---
  /// Internal fault: FAULT at once (the valve closes, the joint is held); an EMCY is queued.
  void InjectFault(std::uint16_t error_code,
                   FaultPersistence persistence = FaultPersistence::kTransient) noexcept;
  /// The master's heartbeat timed out: fault 0x8130.
  void OnMasterHeartbeatLost() noexcept { InjectFault(hal::devices::kErrorHeartbeat); }

 private:
  void ApplyCommand() noexcept;
  void UpdateActuator() noexcept;

  Config config_;
  double alpha_ = 1.0;  ///< first-order lag factor per cycle, 1 - exp(-2 pi f dt)
  hal::devices::HydraulicState state_ = hal::devices::HydraulicState::kInit;
  int init_left_ = 1;
  std::int16_t setpoint_lsb_ = 0;
  bool limit_active_ = false;
  double torque_nm_ = 0.0;       ///< joint torque [N m]: the actuator's in ACTIVE, held otherwise
  double held_torque_nm_ = 0.0;  ///< from the rig while kHeld
  double pressure_a_mpa_ = 0.0;
  double pressure_b_mpa_ = 0.0;
};

}  // namespace rig
