#pragma once
// The status object of the sensor nodes (IMU 0x2202, base position 0x2302): UNSIGNED16, low byte
// flags, high byte a sequence counter that the node increments with every new sample (mod 256).
// The counter lets the master tell a sensor that keeps sending the same value (stuck, or a node
// whose TPDO repeats an old sample) from one whose measurement happens not to change.

#include <cstdint>

namespace hal::devices {

inline constexpr std::uint8_t kSensorValid = 1u << 0;  ///< the measurement is usable
inline constexpr std::uint8_t kSensorError = 1u << 1;  ///< the node reports a sensor fault
/// A value in this sample was saturated by the encoding (out of the object's range).
inline constexpr std::uint8_t kSensorSaturated = 1u << 2;

struct SensorStatus {
  std::uint8_t flags = 0;     ///< kSensor* bits
  std::uint8_t sequence = 0;  ///< new-sample counter, mod 256
};

constexpr std::uint16_t PackSensorStatus(SensorStatus s) noexcept {
  return static_cast<std::uint16_t>((s.sequence << 8) | s.flags);
}
/// As above, with kSensorSaturated added when `saturated`.
constexpr std::uint16_t PackSensorStatus(SensorStatus s, bool saturated) noexcept {
  if (saturated) s.flags = static_cast<std::uint8_t>(s.flags | kSensorSaturated);
  return PackSensorStatus(s);
}
constexpr SensorStatus UnpackSensorStatus(std::uint16_t value) noexcept {
  return SensorStatus{static_cast<std::uint8_t>(value & 0xFF),
                      static_cast<std::uint8_t>(value >> 8)};
}

}  // namespace hal::devices
