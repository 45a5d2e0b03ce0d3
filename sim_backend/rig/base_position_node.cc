#include "sim_backend/rig/base_position_node.h"

#include "hal/devices/base_position_node.h"
#include "sim_backend/rig/sensor_node.h"

namespace rig {
namespace {

namespace base_position = hal::devices::base_position;

class BasePositionNode final : public SensorNode {
 public:
  void AddObjects(ObjectDictionary& od) override {
    for (std::uint8_t k = 1; k <= 3; ++k) {
      od.Add(base_position::kPosition, k, ObjectType::kI32, 0, Access::kReadOnly, true);
      od.Add(base_position::kVelocity, k, ObjectType::kI16, 0, Access::kReadOnly, true);
    }
    od.Add(base_position::kStatus, 0, ObjectType::kU16, 0, Access::kReadOnly, true);
  }

  void Measure(const hal::State& state, double /*held_tau_nm*/,
               ObjectDictionary& od) noexcept override {
    hal::devices::BasePositionSample s;
    if (!NextSample(&s.status)) return;
    for (int k = 0; k < 3; ++k) {
      s.p_WBo_W[static_cast<std::size_t>(k)] = state.base_position_W(k);
      s.v_WBo_W[static_cast<std::size_t>(k)] = state.base_velocity_W(k);
    }
    const hal::devices::BasePositionObjects o = hal::devices::EncodeBasePosition(s);
    for (std::uint8_t k = 0; k < 3; ++k) {
      od.Set(base_position::kPosition, k + 1, o.p_WBo_W[k]);
      od.Set(base_position::kVelocity, k + 1, o.v_WBo_W[k]);
    }
    od.Set(base_position::kStatus, 0, o.status);
  }
};

std::unique_ptr<NodeDevice> Make(const NodeDeviceSetup& /*setup*/) {
  return std::make_unique<BasePositionNode>();
}

}  // namespace

const RigProfile kBasePositionNodeProfile = {"base_position", &Make};

}  // namespace rig
