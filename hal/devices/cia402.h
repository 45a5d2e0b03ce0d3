#pragma once
// CiA 402 (IEC 61800-7-201) drive profile, master side, in cyclic synchronous torque mode (CST):
// the objects, the state machine as the statusword shows it, the controlword commands, and
// Cia402Master, which walks one drive to the state the daemon asks for. Plain values only (the
// controlword and statusword as they travel in the PDOs); the CANopen layer packs the frames.
// docs/can-devices.md, "CiA 402 drives", is the reference for everything here.

#include <array>
#include <cstdint>

#include "hal/devices/device_master.h"
#include "hal/devices/object_ref.h"

namespace hal::devices {

namespace cia402 {

// Objects used in CST (CiA 402 / Beckhoff object pages). All sub-index 0.
inline constexpr std::uint16_t kControlword = 0x6040;              ///< UNSIGNED16
inline constexpr std::uint16_t kStatusword = 0x6041;               ///< UNSIGNED16
inline constexpr std::uint16_t kQuickStopOptionCode = 0x605A;      ///< INTEGER16
inline constexpr std::uint16_t kModesOfOperation = 0x6060;         ///< INTEGER8
inline constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;  ///< INTEGER8
inline constexpr std::uint16_t kPositionActual = 0x6064;           ///< INTEGER32 [counts]
inline constexpr std::uint16_t kVelocityActual = 0x606C;           ///< INTEGER32 [counts/s]
inline constexpr std::uint16_t kTargetTorque = 0x6071;  ///< INTEGER16 [per-mille of 0x6076]
inline constexpr std::uint16_t kMaxTorque = 0x6072;     ///< UNSIGNED16 [per-mille of 0x6076]
inline constexpr std::uint16_t kRatedTorque = 0x6076;   ///< UNSIGNED32 [mN m]
inline constexpr std::uint16_t kTorqueActual = 0x6077;  ///< INTEGER16 [per-mille of 0x6076]
inline constexpr std::uint16_t kErrorCode = 0x603F;     ///< UNSIGNED16 (last fault)

/// Modes of operation (0x6060 / 0x6061): cyclic synchronous torque.
inline constexpr std::int8_t kModeCst = 10;

// Controlword bits (0x6040).
inline constexpr std::uint16_t kCwSwitchOn = 1u << 0;
inline constexpr std::uint16_t kCwEnableVoltage = 1u << 1;
inline constexpr std::uint16_t kCwQuickStop = 1u << 2;  ///< active low: 0 requests a quick stop
inline constexpr std::uint16_t kCwEnableOperation = 1u << 3;
inline constexpr std::uint16_t kCwFaultReset = 1u << 7;  ///< acts on its rising edge
inline constexpr std::uint16_t kCwHalt = 1u << 8;

// Controlword commands (the low byte; CiA 402 device control commands).
inline constexpr std::uint16_t kCmdShutdown = 0x0006;
inline constexpr std::uint16_t kCmdSwitchOn = 0x0007;
inline constexpr std::uint16_t kCmdDisableOperation = 0x0007;  ///< same bits as switch on
inline constexpr std::uint16_t kCmdEnableOperation = 0x000F;
inline constexpr std::uint16_t kCmdDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCmdQuickStop = 0x0002;
inline constexpr std::uint16_t kCmdFaultReset = 0x0080;  ///< after a cycle with bit 7 low

// Statusword bits (0x6041).
inline constexpr std::uint16_t kSwReadyToSwitchOn = 1u << 0;
inline constexpr std::uint16_t kSwSwitchedOn = 1u << 1;
inline constexpr std::uint16_t kSwOperationEnabled = 1u << 2;
inline constexpr std::uint16_t kSwFault = 1u << 3;
inline constexpr std::uint16_t kSwVoltageEnabled = 1u << 4;
inline constexpr std::uint16_t kSwQuickStop = 1u << 5;  ///< active low: 0 while quick stop active
inline constexpr std::uint16_t kSwSwitchOnDisabled = 1u << 6;
inline constexpr std::uint16_t kSwWarning = 1u << 7;
inline constexpr std::uint16_t kSwRemote = 1u << 9;
inline constexpr std::uint16_t kSwInternalLimitActive = 1u << 11;
inline constexpr std::uint16_t kSwTargetFollowed = 1u << 12;  ///< CST: target torque followed

/// Objects the master writes every cycle (RPDO of the drive).
inline constexpr std::array<ObjectRef, 2> kRpdoObjects = {{
    {kControlword, 0, 16},
    {kTargetTorque, 0, 16},
}};
/// Objects the drive sends every cycle (its TPDOs).
inline constexpr std::array<ObjectRef, 4> kTpdoObjects = {{
    {kStatusword, 0, 16},
    {kPositionActual, 0, 32},
    {kVelocityActual, 0, 32},
    {kTorqueActual, 0, 16},
}};

}  // namespace cia402

/// The eight states of the CiA 402 power drive system, plus kUnknown for a statusword that
/// matches none of them.
enum class Cia402State : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
  kUnknown,
};

const char* ToString(Cia402State state) noexcept;

/// The state the statusword shows, by the CiA 402 masks (0x4F for the states in which bit 5 is
/// "don't care", 0x6F for the others).
Cia402State DecodeStatusword(std::uint16_t statusword) noexcept;

/// The statusword state bits of `state` (the value of the decode mask), for the device side and
/// tests: quick stop bit 5 set where the masks require it, no other bit.
std::uint16_t StatuswordBits(Cia402State state) noexcept;

/// What the daemon wants of a drive.
enum class Cia402Goal : std::uint8_t {
  kDisabled,   ///< power stage off (SWITCH ON DISABLED), no torque
  kEnabled,    ///< OPERATION ENABLED, target torque passed through
  kQuickStop,  ///< QUICK STOP ACTIVE (or SWITCH ON DISABLED if the drive goes on there), no torque
};

/// The CiA 402 side of DeviceMaster (device_master.h): the commands of the state table in
/// docs/can-devices.md, "The master (Cia402Master)".
struct Cia402Traits {
  using State = Cia402State;
  using Goal = Cia402Goal;
  static constexpr State kInitialState = Cia402State::kUnknown;
  static constexpr Goal kInitialGoal = Cia402Goal::kDisabled;
  static constexpr std::uint16_t kCmdDisable = cia402::kCmdDisableVoltage;
  static constexpr std::uint16_t kCmdFaultReset = cia402::kCmdFaultReset;
  static State Decode(std::uint16_t statusword) noexcept { return DecodeStatusword(statusword); }
  static bool IsFault(State s) noexcept { return s == Cia402State::kFault; }
  static bool IsFaultReaction(State s) noexcept { return s == Cia402State::kFaultReactionActive; }
  static std::uint16_t Command(Goal goal, State state, std::uint16_t statusword) noexcept;
  static bool GoalReached(Goal goal, State state) noexcept;
  /// Torque passes only in OPERATION ENABLED with the goal kEnabled, so that the drive never
  /// enables onto a stale torque: the enable command always goes out with a zero target.
  static bool TorqueApplied(Goal goal, State state) noexcept {
    return state == Cia402State::kOperationEnabled && goal == Cia402Goal::kEnabled;
  }
  static bool PassesSetpoint(Goal goal, State state) noexcept { return TorqueApplied(goal, state); }
};

/// Drives one CiA 402 drive to its goal, one state transition per cycle: Update(statusword)
/// returns the controlword (0x6040), Setpoint(desired per-mille) the target torque (0x6071).
using Cia402Master = DeviceMaster<Cia402Traits>;

}  // namespace hal::devices
