#pragma once
// hal::devices::JointScaling: how one joint's device values (encoder counts, counts/s, CiA 402
// per-mille torque, hydraulic INT16 torque) map to the model's joint values (rad, rad/s, N m).
//
// Convention (docs/can-devices.md, "Scaling"): the device and the model may count a joint in
// opposite senses and from different zeros, so
//
//   q_model   = direction * q_device + offset_rad        q_device = counts / counts_per_rad
//   qd_model  = direction * qd_device                    (the offset does not enter velocity)
//   tau_model = direction * tau_device                   (the same sign flip as the position,
//                                                         so that power tau * qd is the same)
//
// counts_per_rad includes the gear: encoder counts per radian of the joint, not of the motor.
// Torques are joint torques (after the gear): rated_torque_nm is the drive's rated torque 0x6076
// referred to the joint (motor rated torque * gear ratio), the base of the per-mille values.
//
// Every conversion is noexcept; values out of the target type's range saturate (never wrap), and
// NaN becomes 0. Validate a scaling once at configure time with IsValid().

#include <cstdint>

namespace hal::devices {

struct JointScaling {
  double counts_per_rad = 1.0;  ///< encoder counts per joint radian, gear included (> 0)
  int direction = 1;            ///< +1 or -1: the sign of the model's sense in the device's
  double offset_rad = 0.0;      ///< model position at device position 0 [rad]
  /// CiA 402: the rated torque (0x6076) referred to the joint [N m] (> 0); per-mille base.
  double rated_torque_nm = 1.0;
  /// Commands saturate at +-max_torque_nm [N m] (> 0), before the INT16 saturation.
  double max_torque_nm = 1.0;
  /// Hydraulic nodes: joint torque per LSB of the INT16 torque objects [N m] (> 0).
  double nm_per_lsb = 0.01;
};

/// Whether the fields are usable: positive finite factors, direction +-1, finite offset.
bool IsValid(const JointScaling& s) noexcept;

/// Device position (0x6064 / hydraulic position actual) [counts] -> model position [rad].
double PositionFromCounts(const JointScaling& s, std::int32_t counts) noexcept;
/// Model position [rad] -> device counts, saturated at INT32 (used by the rig's devices).
std::int32_t CountsFromPosition(const JointScaling& s, double q_rad) noexcept;

/// Device velocity (0x606C / hydraulic velocity actual) [counts/s] -> model velocity [rad/s].
double VelocityFromCounts(const JointScaling& s, std::int32_t counts_per_s) noexcept;
/// Model velocity [rad/s] -> device velocity [counts/s], saturated at INT32.
std::int32_t CountsFromVelocity(const JointScaling& s, double qd_rad_s) noexcept;

/// Model torque [N m] -> CiA 402 target torque (0x6071) [per-mille of rated], clamped to
/// +-max_torque_nm and then to INT16.
std::int16_t PermilleFromTorque(const JointScaling& s, double tau_nm) noexcept;
/// CiA 402 torque (0x6071 / 0x6077) [per-mille] -> model torque [N m].
double TorqueFromPermille(const JointScaling& s, std::int16_t permille) noexcept;

/// Model torque [N m] -> hydraulic INT16 torque [LSB of nm_per_lsb], clamped to +-max_torque_nm
/// and to INT16.
std::int16_t Int16FromTorque(const JointScaling& s, double tau_nm) noexcept;
/// Hydraulic INT16 torque (setpoint or load cell) -> model torque [N m].
double TorqueFromInt16(const JointScaling& s, std::int16_t value) noexcept;

/// Device-side torque [N m, the device's sense] <-> model torque [N m] (the direction only).
inline double ModelTorqueFromDevice(const JointScaling& s, double tau_device_nm) noexcept {
  return s.direction * tau_device_nm;
}
inline double DeviceTorqueFromModel(const JointScaling& s, double tau_model_nm) noexcept {
  return s.direction * tau_model_nm;
}

}  // namespace hal::devices
