#pragma once
// rig::Cia402Device: the emulated CiA 402 drive of the vcan test rig (wheels and arm joints), the
// other side of hal::devices::Cia402Master. It runs the CiA 402 power drive state machine on
// plain object values: the integrator feeds it the RPDO values (controlword 0x6040, target
// torque 0x6071) and 0x6060 written by SDO, calls Step() once per SYNC, and sends statusword()
// and the actual values in the TPDOs, and TakeEmcy() results as EMCY frames.
// docs/can-devices.md, "CiA 402 drives", has the state table this implements.
//
// What the emulation does not model: modes other than CST (their targets are ignored, no torque),
// the halt bit, the warning bit, and torque dynamics (the torque loop of an electric drive is much
// faster than the 1 ms cycle: the target applies at the next Step).

#include <cstdint>

#include "hal/devices/cia402.h"
#include "hal/devices/emergency.h"
#include "sim_backend/rig/emulated_joint_node.h"

namespace rig {

class Cia402Device : public EmulatedJointNode {
 public:
  struct Config {
    /// Quick-stop option code 0x605A: 0..4 end in SWITCH ON DISABLED after the stop, 5..8 stay
    /// in QUICK STOP ACTIVE (and allow transition 16 back to OPERATION ENABLED).
    std::int16_t quick_stop_option_code = 2;
    /// Cycles over which the torque ramps to zero in QUICK STOP ACTIVE (0: at once).
    int quick_stop_ramp_cycles = 10;
    /// Cycles spent in FAULT REACTION ACTIVE before FAULT (>= 1).
    int fault_reaction_cycles = 2;
    /// Max torque 0x6072 [per-mille of rated]: the target saturates here (statusword bit 11).
    std::uint16_t max_torque_permille = 3000;
    /// Rated torque 0x6076 [mN m] (served by SDO; the emulation itself works in per-mille).
    std::uint32_t rated_torque_mnm = 1000;
  };

  Cia402Device() noexcept : Cia402Device(Config{}) {}
  explicit Cia402Device(const Config& config) noexcept;

  // --- From the master (RPDO values, applied at the SYNC; 0x6060 by SDO) ---
  /// Controlword 0x6040. A 0 -> 1 change of bit 7 between two calls is a fault reset edge.
  void OnControlword(std::uint16_t controlword) noexcept { TakeCommandWord(controlword); }
  /// Target torque 0x6071 [per-mille of rated].
  void OnTargetTorque(std::int16_t permille) noexcept { target_permille_ = permille; }
  /// Modes of operation 0x6060; the display 0x6061 follows at once.
  void OnModesOfOperation(std::int8_t mode) noexcept { mode_ = mode; }

  /// One SYNC period: the autonomous transitions (1, 13->14, the end of a quick stop), then at most
  /// one transition commanded by the latest controlword, then the applied torque.
  void Step() noexcept;

  // From the rig's world (device sense, counts): SetPositionActual (0x6064) and
  // SetVelocityActual (0x606C), EmulatedJointNode.

  // --- To the master (TPDO values, EMCY) ---
  std::uint16_t statusword() const noexcept;
  hal::devices::Cia402State state() const noexcept { return state_; }
  std::int8_t modes_of_operation_display() const noexcept { return mode_; }
  /// Torque actual 0x6077 [per-mille of rated]: the applied torque.
  std::int16_t torque_actual() const noexcept;
  const Config& config() const noexcept { return config_; }

  // --- To the rig's world ---
  /// Whether the power stage produces torque: OPERATION ENABLED in CST, or QUICK STOP ACTIVE
  /// while the stop ramp runs.
  bool torque_enabled() const noexcept;
  /// The applied torque as a fraction of the rated torque 0x6076, in the device's sense (0 when
  /// not torque_enabled()). Joint torque = fraction * rated joint torque (JointScaling).
  double applied_torque_fraction() const noexcept { return applied_permille_ / 1000.0; }

  // --- Fault hooks (the rig's command line) ---
  /// Internal fault with `error_code` (CiA 402 transition 13): FAULT REACTION ACTIVE, then
  /// FAULT; an EMCY is queued.
  void InjectFault(std::uint16_t error_code,
                   FaultPersistence persistence = FaultPersistence::kTransient) noexcept;
  /// The master's heartbeat timed out (0x1016 consumer): fault 0x8130.
  void OnMasterHeartbeatLost() noexcept { InjectFault(hal::devices::kErrorHeartbeat); }

 private:
  void ApplyCommand() noexcept;
  void UpdateTorque() noexcept;

  Config config_;
  hal::devices::Cia402State state_ = hal::devices::Cia402State::kNotReadyToSwitchOn;
  std::int16_t target_permille_ = 0;
  std::int8_t mode_ = 0;  ///< 0x6060 / 0x6061; 0 = no mode until the master sets one
  double applied_permille_ = 0.0;
  double quick_stop_start_permille_ = 0.0;
  int quick_stop_cycles_ = 0;    ///< cycles since QUICK STOP ACTIVE was entered
  int fault_reaction_left_ = 0;  ///< cycles left in FAULT REACTION ACTIVE
  bool limit_active_ = false;    ///< the target was clipped at 0x6072 (statusword bit 11)
};

}  // namespace rig
