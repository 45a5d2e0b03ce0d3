#pragma once
// The IMU node (on the trunk, axes those of the base frame B): its cyclic objects, their
// scaling, and the codec between object values and SI values. Manufacturer objects
// 0x2200-0x22FF (docs/can-devices.md, "IMU node"). The node sends, it receives nothing cyclic.
//
//   object        sub  type        meaning                                  LSB / range
//   0x2200        1-4  INTEGER16   orientation quaternion R_WB, w x y z     2^-14, +-1.99994
//   0x2201        1-3  INTEGER16   angular velocity w_WB in B, x y z        1e-3 rad/s, +-32.767
//   0x2202        0    UNSIGNED16  status (sensor_status.h)                 flags | sequence << 8
//
// 2^-14 represents |q_i| <= 1 with a margin of 2 (a unit quaternion never saturates) at a
// resolution of 6.1e-5 (about 0.007 deg). +-32.767 rad/s covers the trunk's rotation rates with
// room to spare (falls stay well below 10 rad/s); beyond it the value saturates and the
// kSensorSaturated flag is set. Two classical TPDOs of 8 bytes each: the quaternion, then the
// angular velocity and the status.

#include <array>
#include <cstdint>

#include "hal/devices/object_ref.h"
#include "hal/devices/sensor_status.h"

namespace hal::devices {

namespace imu {

inline constexpr std::uint16_t kOrientation = 0x2200;
inline constexpr std::uint16_t kAngularVelocity = 0x2201;
inline constexpr std::uint16_t kStatus = 0x2202;

inline constexpr double kQuaternionLsb = 1.0 / 16384.0;  ///< per LSB of 0x2200 (2^-14)
inline constexpr double kAngularVelocityLsb = 1e-3;      ///< [rad/s] per LSB of 0x2201

inline constexpr std::array<ObjectRef, 8> kTpdoObjects = {{
    {kOrientation, 1, 16},
    {kOrientation, 2, 16},
    {kOrientation, 3, 16},
    {kOrientation, 4, 16},
    {kAngularVelocity, 1, 16},
    {kAngularVelocity, 2, 16},
    {kAngularVelocity, 3, 16},
    {kStatus, 0, 16},
}};
inline constexpr std::array<ObjectRef, 0> kRpdoObjects = {};

}  // namespace imu

/// The object values as they travel (0x2200 sub 1-4, 0x2201 sub 1-3, 0x2202).
struct ImuObjects {
  std::array<std::int16_t, 4> q_WB_wxyz{};
  std::array<std::int16_t, 3> w_WB_B{};
  std::uint16_t status = 0;
};

/// The same sample in SI units.
struct ImuSample {
  std::array<double, 4> q_WB_wxyz = {1.0, 0.0, 0.0, 0.0};  ///< R_WB as w x y z
  std::array<double, 3> w_WB_B = {0.0, 0.0, 0.0};          ///< [rad/s], in B
  SensorStatus status;
};

/// Sample -> object values, saturating each value at INT16 (kSensorSaturated is then set in the
/// status). The quaternion is encoded as given (normalise it first).
ImuObjects EncodeImu(const ImuSample& sample) noexcept;

/// Object values -> sample. The decoded quaternion is renormalised (removes the quantisation
/// error); one with a norm below 0.5 is not a rotation: the identity is returned and
/// kSensorValid cleared.
ImuSample DecodeImu(const ImuObjects& objects) noexcept;

}  // namespace hal::devices
