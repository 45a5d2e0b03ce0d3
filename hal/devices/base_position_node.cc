#include "hal/devices/base_position_node.h"

#include "hal/devices/saturate.h"

namespace hal::devices {

BasePositionObjects EncodeBasePosition(const BasePositionSample& sample) noexcept {
  BasePositionObjects o;
  bool saturated = false;
  for (int i = 0; i < 3; ++i) {
    o.p_WBo_W[i] =
        EncodeScaled<std::int32_t>(sample.p_WBo_W[i], base_position::kPositionLsb, &saturated);
    o.v_WBo_W[i] =
        EncodeScaled<std::int16_t>(sample.v_WBo_W[i], base_position::kVelocityLsb, &saturated);
  }
  o.status = PackSensorStatus(sample.status, saturated);
  return o;
}

BasePositionSample DecodeBasePosition(const BasePositionObjects& o) noexcept {
  BasePositionSample s;
  for (int i = 0; i < 3; ++i) {
    s.p_WBo_W[i] = o.p_WBo_W[i] * base_position::kPositionLsb;
    s.v_WBo_W[i] = o.v_WBo_W[i] * base_position::kVelocityLsb;
  }
  s.status = UnpackSensorStatus(o.status);
  return s;
}

}  // namespace hal::devices
