#include "hal/can_backend/profiles/imu.h"

#include "hal/can_backend/profiles/sensor_device.h"
#include "hal/devices/imu_node.h"

namespace hal {
namespace {

namespace imu = devices::imu;

class Imu final : public SensorCanDevice<imu::kTpdoObjects.size()> {
 public:
  explicit Imu(const CanDeviceSetup& setup) : SensorCanDevice(setup, imu::kTpdoObjects) {}

  CanDeviceReading Decode(const CanDecodeContext& context, State* state) noexcept override {
    // in_ follows imu::kTpdoObjects: quaternion w x y z, angular velocity x y z, status.
    devices::ImuObjects o;
    for (std::size_t k = 0; k < 4; ++k) o.q_WB_wxyz[k] = static_cast<std::int16_t>(Value(k));
    for (std::size_t k = 0; k < 3; ++k) o.w_WB_B[k] = static_cast<std::int16_t>(Value(4 + k));
    o.status = static_cast<std::uint16_t>(Value(7));
    const devices::ImuSample s = devices::DecodeImu(o);
    state->imu_orientation_WB =
        Eigen::Quaterniond(s.q_WB_wxyz[0], s.q_WB_wxyz[1], s.q_WB_wxyz[2], s.q_WB_wxyz[3]);
    state->imu_angular_velocity_B = {s.w_WB_B[0], s.w_WB_B[1], s.w_WB_B[2]};
    return Reading(context, s.status);
  }
};

std::unique_ptr<CanDevice> Make(const CanDeviceSetup& setup) {
  return std::make_unique<Imu>(setup);
}

}  // namespace

const CanProfile kImuProfile = {
    "imu", false, 0u, imu::kTpdoObjects, imu::kRpdoObjects, {}, &Make,
};

}  // namespace hal
