#include "hal/can_backend/profiles/cia402_drive.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hal/can_backend/profiles/joint_device.h"
#include "hal/devices/cia402.h"

namespace hal {
namespace {

namespace cia402 = devices::cia402;
using devices::Cia402State;

class Cia402Drive final : public JointCanDevice<devices::Cia402Master> {
 public:
  explicit Cia402Drive(const CanDeviceSetup& setup)
      : JointCanDevice(setup,
                       {cia402::kTpdoObjects[0], cia402::kTpdoObjects[1], cia402::kTpdoObjects[2],
                        cia402::kTpdoObjects[3], cia402::kRpdoObjects[0], cia402::kRpdoObjects[1]}),
        rated_torque_nm_(setup.config.scaling.rated_torque_nm) {}

  // CST (0x6060 = 10, read back from 0x6061) and the rated torque 0x6076 the map's per-mille
  // values refer to.
  void Configure(const CanSdo& sdo) const override {
    canopen::SdoWriteValue<std::int8_t>(sdo.bus, sdo.node_id, cia402::kModesOfOperation, 0,
                                        cia402::kModeCst, sdo.options);
    const std::int8_t mode = canopen::SdoReadValue<std::int8_t>(
        sdo.bus, sdo.node_id, cia402::kModesOfOperationDisplay, 0, sdo.options);
    if (mode != cia402::kModeCst) {
      throw std::runtime_error("mode of operation display 0x6061 is " + std::to_string(mode) +
                               " after writing 10 (CST) to 0x6060");
    }
    const double rated_nm = canopen::SdoReadValue<std::uint32_t>(
                                sdo.bus, sdo.node_id, cia402::kRatedTorque, 0, sdo.options) *
                            1e-3;
    if (std::abs(rated_nm - rated_torque_nm_) > 1e-3 * rated_torque_nm_) {
      throw std::runtime_error("the drive's rated torque 0x6076 is " + std::to_string(rated_nm) +
                               " N m, the map says " + std::to_string(rated_torque_nm_));
    }
  }

  CanDeviceReading Decode(const CanDecodeContext& /*context*/, State* state) noexcept override {
    SetJoint(state, devices::TorqueFromPermille(scaling_, torque_value()));
    const Cia402State s = devices::DecodeStatusword(status_word());
    const bool fault = s == Cia402State::kFault || s == Cia402State::kFaultReactionActive;
    const DeviceHealth health = fault                                 ? DeviceHealth::kFault
                                : s == Cia402State::kOperationEnabled ? DeviceHealth::kEnabled
                                                                      : DeviceHealth::kDisabled;
    return {health, fault, false};
  }

  // Torque off: disabled (the drive's brake holds the joint).
  void Encode(const Command* command) noexcept override {
    master_.set_goal(command != nullptr ? devices::Cia402Goal::kEnabled
                                        : devices::Cia402Goal::kDisabled);
    Send(devices::PermilleFromTorque(scaling_, CommandTorque(command)));
  }

 private:
  double rated_torque_nm_;
};

std::unique_ptr<CanDevice> Make(const CanDeviceSetup& setup) {
  return std::make_unique<Cia402Drive>(setup);
}

constexpr CanProfileKey kKeys[] = {
    {"rated_torque_nm", 1e-3, 1e4, &JointScalingConfig::rated_torque_nm},
};

}  // namespace

// 0x1000 device type: CiA 402 (0x0192), servo drive (0x0002 in the high word).
const CanProfile kCia402DriveProfile = {
    "cia402_drive", true, 0x00020192u, cia402::kTpdoObjects, cia402::kRpdoObjects, kKeys, &Make,
};

}  // namespace hal
