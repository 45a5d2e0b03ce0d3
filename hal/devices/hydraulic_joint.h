#pragma once
// The hydraulic joint node protocol (TowrISIR's 12 leg joints: a servo valve, a cylinder, an
// encoder, a load cell and two chamber pressure sensors on one CANopen node), master side.
//
// Inspired by CiA 408 (fluid power: one finite state automaton driven by a device control word
// and reported in a device status word; the control/status word bits 1-3 follow the CiA 408 low
// bits HoldEnable / DeviceModeActiveEnable / Reset as Beckhoff TF8560 documents them). It departs
// from CiA 408 on purpose: the node closes a joint *torque* loop (not a spool, pressure or
// position loop), and its objects live in the manufacturer range 0x2100-0x21FF so that they can
// never be mistaken for CiA 402 or CiA 408 objects. docs/can-devices.md, "Hydraulic joint nodes",
// is the reference: objects, FSM table, fault reactions.
//
// FSM: INIT -> DISABLED -> HOLD -> ACTIVE, and FAULT from anywhere.
//   DISABLED  valve amplifier off, spool centred: the cylinder is locked by the trapped oil.
//   HOLD      valve powered and closed, pressure on: the joint is held, ready to follow.
//   ACTIVE    the joint torque follows the bus setpoint (0x2110).
//   FAULT     valve closed (joint held); left only by a fault reset edge, to DISABLED.

#include <array>
#include <cstdint>

#include "hal/devices/device_master.h"
#include "hal/devices/object_ref.h"

namespace hal::devices {

namespace hydraulic {

// Objects (all sub-index 0).
inline constexpr std::uint16_t kControlWord = 0x2100;  ///< UNSIGNED16, master -> node
inline constexpr std::uint16_t kStatusWord = 0x2101;   ///< UNSIGNED16, node -> master
inline constexpr std::uint16_t kErrorCode = 0x2102;    ///< UNSIGNED16, last fault (as 0x603F)
/// INTEGER16, joint torque setpoint [LSB of 0x2111].
inline constexpr std::uint16_t kTorqueSetpoint = 0x2110;
/// UNSIGNED16, joint torque per LSB of 0x2110 / 0x2122 [mN m] (read-only; SDO, configure time).
inline constexpr std::uint16_t kTorqueLsb = 0x2111;
/// UNSIGNED16, maximum |torque| the node applies [LSB of 0x2111]; larger setpoints saturate.
inline constexpr std::uint16_t kMaxTorque = 0x2112;
inline constexpr std::uint16_t kPositionActual = 0x2120;  ///< INTEGER32 [counts]
inline constexpr std::uint16_t kVelocityActual = 0x2121;  ///< INTEGER32 [counts/s]
inline constexpr std::uint16_t kTorqueActual = 0x2122;    ///< INTEGER16 load cell [LSB of 0x2111]
inline constexpr std::uint16_t kPressureA = 0x2130;       ///< UNSIGNED16 chamber A [0.01 MPa]
inline constexpr std::uint16_t kPressureB = 0x2131;       ///< UNSIGNED16 chamber B [0.01 MPa]
inline constexpr std::uint16_t kSupplyPressure = 0x2132;  ///< UNSIGNED16 supply [0.01 MPa]

/// Pressure LSB of 0x2130-0x2132 [MPa]: 0.01 MPa (0.1 bar), 0..655.35 MPa.
inline constexpr double kPressureMpaPerLsb = 0.01;

// Control word bits (0x2100).
inline constexpr std::uint16_t kCwHoldEnable = 1u << 1;    ///< leave DISABLED: HOLD
inline constexpr std::uint16_t kCwActiveEnable = 1u << 2;  ///< with bit 1: ACTIVE
inline constexpr std::uint16_t kCwFaultReset = 1u << 3;    ///< rising edge: FAULT -> DISABLED

// Control word commands.
inline constexpr std::uint16_t kCmdDisable = 0x0000;
inline constexpr std::uint16_t kCmdHold = kCwHoldEnable;
inline constexpr std::uint16_t kCmdActive = kCwHoldEnable | kCwActiveEnable;
inline constexpr std::uint16_t kCmdFaultReset = kCwFaultReset;  ///< after a cycle with bit 3 low

// Status word bits (0x2101). Bits 0, 1, 2 and 4 are one-hot (exactly one set, none in INIT).
// Bits 9, 11 and 12 sit where the CiA 402 statusword has the same meaning.
inline constexpr std::uint16_t kSwDisabled = 1u << 0;
inline constexpr std::uint16_t kSwHold = 1u << 1;
inline constexpr std::uint16_t kSwActive = 1u << 2;
inline constexpr std::uint16_t kSwReady = 1u << 3;  ///< initialised, no fault: may leave DISABLED
inline constexpr std::uint16_t kSwFault = 1u << 4;
inline constexpr std::uint16_t kSwRemote = 1u << 9;        ///< the node obeys the bus control word
inline constexpr std::uint16_t kSwLimitActive = 1u << 11;  ///< setpoint clipped at 0x2112
inline constexpr std::uint16_t kSwSetpointFollowed = 1u << 12;  ///< ACTIVE, follows 0x2110
inline constexpr std::uint16_t kSwStateMask = kSwDisabled | kSwHold | kSwActive | kSwFault;

/// Objects the master writes every cycle (the node's RPDO).
inline constexpr std::array<ObjectRef, 2> kRpdoObjects = {{
    {kControlWord, 0, 16},
    {kTorqueSetpoint, 0, 16},
}};
/// Objects the node sends every cycle (its TPDOs; two classical 8-byte TPDOs exactly:
/// status + position + torque, and velocity + pressures A and B).
inline constexpr std::array<ObjectRef, 6> kTpdoObjects = {{
    {kStatusWord, 0, 16},
    {kPositionActual, 0, 32},
    {kTorqueActual, 0, 16},
    {kVelocityActual, 0, 32},
    {kPressureA, 0, 16},
    {kPressureB, 0, 16},
}};

/// Chamber pressure [MPa] <-> object value [0.01 MPa], saturated at [0, 65535].
std::uint16_t EncodePressure(double p_mpa) noexcept;
double DecodePressure(std::uint16_t value) noexcept;

}  // namespace hydraulic

enum class HydraulicState : std::uint8_t { kInit, kDisabled, kHold, kActive, kFault, kUnknown };

const char* ToString(HydraulicState state) noexcept;

/// The state the status word shows: kInit with no state bit, kUnknown with more than one.
HydraulicState DecodeHydraulicStatus(std::uint16_t status_word) noexcept;

/// The one-hot state bit of `state` (0 for kInit and kUnknown).
std::uint16_t HydraulicStateBit(HydraulicState state) noexcept;

enum class HydraulicGoal : std::uint8_t {
  kDisabled,  ///< DISABLED (valve amplifier off, joint locked)
  kHold,      ///< HOLD (pressure on, joint held)
  kActive,    ///< ACTIVE (torque follows the setpoint)
};

/// The hydraulic side of DeviceMaster (device_master.h): the commands of the table in
/// docs/can-devices.md, "The master (HydraulicJointMaster)". There is no fault-reaction state.
///
/// Unlike the CiA 402 master, the setpoint passes in HOLD as well as in ACTIVE (when the goal is
/// kActive): the node ignores the setpoint in HOLD, and the setpoint it finds when it enters
/// ACTIVE is the controller's, not a zero that would drop a loaded leg.
struct HydraulicTraits {
  using State = HydraulicState;
  using Goal = HydraulicGoal;
  static constexpr State kInitialState = HydraulicState::kUnknown;
  static constexpr Goal kInitialGoal = HydraulicGoal::kDisabled;
  static constexpr std::uint16_t kCmdDisable = hydraulic::kCmdDisable;
  static constexpr std::uint16_t kCmdFaultReset = hydraulic::kCmdFaultReset;
  static State Decode(std::uint16_t status_word) noexcept {
    return DecodeHydraulicStatus(status_word);
  }
  static bool IsFault(State s) noexcept { return s == HydraulicState::kFault; }
  static bool IsFaultReaction(State) noexcept { return false; }
  static std::uint16_t Command(Goal goal, State state, std::uint16_t status_word) noexcept;
  static bool GoalReached(Goal goal, State state) noexcept;
  static bool TorqueApplied(Goal goal, State state) noexcept {
    return state == HydraulicState::kActive && goal == HydraulicGoal::kActive;
  }
  static bool PassesSetpoint(Goal goal, State state) noexcept {
    return goal == HydraulicGoal::kActive &&
           (state == HydraulicState::kHold || state == HydraulicState::kActive);
  }
};

/// Drives one hydraulic joint node to its goal, one transition per cycle: Update(status word
/// 0x2101) returns the control word (0x2100), Setpoint(desired LSB) the torque setpoint (0x2110).
using HydraulicJointMaster = DeviceMaster<HydraulicTraits>;

}  // namespace hal::devices
