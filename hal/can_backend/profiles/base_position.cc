#include "hal/can_backend/profiles/base_position.h"

#include "hal/can_backend/profiles/sensor_device.h"
#include "hal/devices/base_position_node.h"

namespace hal {
namespace {

namespace base_position = devices::base_position;

class BasePosition final : public SensorCanDevice<base_position::kTpdoObjects.size()> {
 public:
  explicit BasePosition(const CanDeviceSetup& setup)
      : SensorCanDevice(setup, base_position::kTpdoObjects) {}

  CanDeviceReading Decode(const CanDecodeContext& context, State* state) noexcept override {
    // The values follow base_position::kTpdoObjects: p_WBo x y z, v_WBo x y z, status.
    devices::BasePositionObjects o;
    for (std::size_t k = 0; k < 3; ++k) {
      o.p_WBo_W[k] = static_cast<std::int32_t>(Value(k));
      o.v_WBo_W[k] = static_cast<std::int16_t>(Value(3 + k));
    }
    o.status = static_cast<std::uint16_t>(Value(6));
    const devices::BasePositionSample s = devices::DecodeBasePosition(o);
    state->base_position_W = {s.p_WBo_W[0], s.p_WBo_W[1], s.p_WBo_W[2]};
    state->base_velocity_W = {s.v_WBo_W[0], s.v_WBo_W[1], s.v_WBo_W[2]};
    return Reading(context, s.status);
  }
};

std::unique_ptr<CanDevice> Make(const CanDeviceSetup& setup) {
  return std::make_unique<BasePosition>(setup);
}

}  // namespace

const CanProfile kBasePositionProfile = {
    "base_position", false, 0u, base_position::kTpdoObjects, base_position::kRpdoObjects, {}, &Make,
};

}  // namespace hal
