#include "sim_backend/rig/imu_node.h"

#include "hal/devices/imu_node.h"
#include "sim_backend/rig/sensor_node.h"

namespace rig {
namespace {

namespace imu = hal::devices::imu;

class ImuNode final : public SensorNode {
 public:
  void AddObjects(ObjectDictionary& od) override {
    for (std::uint8_t k = 1; k <= 4; ++k) {
      od.Add(imu::kOrientation, k, ObjectType::kI16, 0, Access::kReadOnly, true);
    }
    for (std::uint8_t k = 1; k <= 3; ++k) {
      od.Add(imu::kAngularVelocity, k, ObjectType::kI16, 0, Access::kReadOnly, true);
    }
    od.Add(imu::kStatus, 0, ObjectType::kU16, 0, Access::kReadOnly, true);
  }

  void Measure(const hal::State& state, double /*held_tau_nm*/,
               ObjectDictionary& od) noexcept override {
    hal::devices::ImuSample s;
    if (!NextSample(&s.status)) return;
    const Eigen::Quaterniond q = state.imu_orientation_WB.normalized();
    s.q_WB_wxyz = {q.w(), q.x(), q.y(), q.z()};
    for (int k = 0; k < 3; ++k)
      s.w_WB_B[static_cast<std::size_t>(k)] = state.imu_angular_velocity_B(k);
    const hal::devices::ImuObjects o = hal::devices::EncodeImu(s);
    for (std::uint8_t k = 0; k < 4; ++k) od.Set(imu::kOrientation, k + 1, o.q_WB_wxyz[k]);
    for (std::uint8_t k = 0; k < 3; ++k) od.Set(imu::kAngularVelocity, k + 1, o.w_WB_B[k]);
    od.Set(imu::kStatus, 0, o.status);
  }
};

std::unique_ptr<NodeDevice> Make(const NodeDeviceSetup& /*setup*/) {
  return std::make_unique<ImuNode>();
}

}  // namespace

const RigProfile kImuNodeProfile = {"imu", &Make};

}  // namespace rig
