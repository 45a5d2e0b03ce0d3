#pragma once
// The base position node (the paper's "GPS": the position and velocity of the base frame origin
// Bo in the world frame W, z up): its cyclic objects, scaling and codec. Manufacturer objects
// 0x2300-0x23FF (docs/can-devices.md, "Base position node"). The node only sends.
//
//   object   sub  type        meaning                       LSB / range
//   0x2300   1-3  INTEGER32   p_WBo, x y z                  1e-4 m (0.1 mm), +-214.7 km
//   0x2301   1-3  INTEGER16   v_WBo in W, x y z             1e-3 m/s, +-32.767 m/s
//   0x2302   0    UNSIGNED16  status (sensor_status.h)      flags | sequence << 8
//
// 20 bytes: three classical TPDOs (p_x p_y; p_z v_x v_y; v_z status).

#include <array>
#include <cstdint>

#include "hal/devices/object_ref.h"
#include "hal/devices/sensor_status.h"

namespace hal::devices {

namespace base_position {

inline constexpr std::uint16_t kPosition = 0x2300;
inline constexpr std::uint16_t kVelocity = 0x2301;
inline constexpr std::uint16_t kStatus = 0x2302;

inline constexpr double kPositionLsb = 1e-4;  ///< [m] per LSB of 0x2300
inline constexpr double kVelocityLsb = 1e-3;  ///< [m/s] per LSB of 0x2301

inline constexpr std::array<ObjectRef, 7> kTpdoObjects = {{
    {kPosition, 1, 32},
    {kPosition, 2, 32},
    {kPosition, 3, 32},
    {kVelocity, 1, 16},
    {kVelocity, 2, 16},
    {kVelocity, 3, 16},
    {kStatus, 0, 16},
}};
inline constexpr std::array<ObjectRef, 0> kRpdoObjects = {};

}  // namespace base_position

struct BasePositionObjects {
  std::array<std::int32_t, 3> p_WBo_W{};
  std::array<std::int16_t, 3> v_WBo_W{};
  std::uint16_t status = 0;
};

struct BasePositionSample {
  std::array<double, 3> p_WBo_W = {0.0, 0.0, 0.0};  ///< [m]
  std::array<double, 3> v_WBo_W = {0.0, 0.0, 0.0};  ///< [m/s]
  SensorStatus status;
};

/// Sample -> object values, saturating (kSensorSaturated is then set in the status).
BasePositionObjects EncodeBasePosition(const BasePositionSample& sample) noexcept;
/// Object values -> sample.
BasePositionSample DecodeBasePosition(const BasePositionObjects& objects) noexcept;

}  // namespace hal::devices
