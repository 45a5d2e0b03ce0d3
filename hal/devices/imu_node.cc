#include "hal/devices/imu_node.h"

#include <cmath>

#include "hal/devices/saturate.h"

namespace hal::devices {

ImuObjects EncodeImu(const ImuSample& sample) noexcept {
  ImuObjects o;
  bool saturated = false;
  for (int i = 0; i < 4; ++i) {
    o.q_WB_wxyz[i] =
        EncodeScaled<std::int16_t>(sample.q_WB_wxyz[i], imu::kQuaternionLsb, &saturated);
  }
  for (int i = 0; i < 3; ++i) {
    o.w_WB_B[i] =
        EncodeScaled<std::int16_t>(sample.w_WB_B[i], imu::kAngularVelocityLsb, &saturated);
  }
  o.status = PackSensorStatus(sample.status, saturated);
  return o;
}

ImuSample DecodeImu(const ImuObjects& o) noexcept {
  ImuSample s;
  s.status = UnpackSensorStatus(o.status);
  double norm2 = 0.0;
  std::array<double, 4> q{};
  for (int i = 0; i < 4; ++i) {
    q[i] = o.q_WB_wxyz[i] * imu::kQuaternionLsb;
    norm2 += q[i] * q[i];
  }
  if (norm2 < 0.25) {
    // Not a rotation (e.g. a node that sends zeros before its filter has converged).
    s.q_WB_wxyz = {1.0, 0.0, 0.0, 0.0};
    s.status.flags = static_cast<std::uint8_t>(s.status.flags & ~kSensorValid);
  } else {
    const double inv = 1.0 / std::sqrt(norm2);
    for (int i = 0; i < 4; ++i) s.q_WB_wxyz[i] = q[i] * inv;
  }
  for (int i = 0; i < 3; ++i) s.w_WB_B[i] = o.w_WB_B[i] * imu::kAngularVelocityLsb;
  return s;
}

}  // namespace hal::devices
