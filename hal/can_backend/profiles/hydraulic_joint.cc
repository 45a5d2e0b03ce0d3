#include "hal/can_backend/profiles/hydraulic_joint.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hal/can_backend/profiles/joint_device.h"
#include "hal/devices/hydraulic_joint.h"

namespace hal {
namespace {

namespace hydraulic = devices::hydraulic;
using devices::HydraulicState;

class HydraulicJoint final : public JointCanDevice<devices::HydraulicJointMaster> {
 public:
  explicit HydraulicJoint(const CanDeviceSetup& setup)
      : JointCanDevice(setup, {{hydraulic::kStatusWord, 0, 16},
                               {hydraulic::kPositionActual, 0, 32},
                               {hydraulic::kVelocityActual, 0, 32},
                               {hydraulic::kTorqueActual, 0, 16},
                               {hydraulic::kControlWord, 0, 16},
                               {hydraulic::kTorqueSetpoint, 0, 16}}),
        torque_lsb_nm_(setup.config.scaling.torque_lsb_nm) {}

  // The torque LSB 0x2111 the map's torques assume.
  void Configure(const CanSdo& sdo) const override {
    const double lsb_nm = canopen::SdoReadValue<std::uint16_t>(
                              sdo.bus, sdo.node_id, hydraulic::kTorqueLsb, 0, sdo.options) *
                          1e-3;
    if (std::abs(lsb_nm - torque_lsb_nm_) > 1e-6) {
      throw std::runtime_error("the node's torque LSB 0x2111 is " + std::to_string(lsb_nm) +
                               " N m, the map says " + std::to_string(torque_lsb_nm_));
    }
  }

  CanDeviceReading Decode(const CanDecodeContext& /*context*/, State* state) noexcept override {
    SetJoint(state, devices::TorqueFromInt16(scaling_, torque_value()));
    const HydraulicState s = devices::DecodeHydraulicStatus(status_word());
    const bool fault = s == HydraulicState::kFault;
    const DeviceHealth health = fault                          ? DeviceHealth::kFault
                                : s == HydraulicState::kActive ? DeviceHealth::kEnabled
                                                               : DeviceHealth::kDisabled;
    return {health, fault, false};
  }

  // Torque off: HOLD (the closed valve holds the joint, pressure on, ready to follow).
  void Encode(const Command* command) noexcept override {
    master_.set_goal(command != nullptr ? devices::HydraulicGoal::kActive
                                        : devices::HydraulicGoal::kHold);
    Send(devices::Int16FromTorque(scaling_, CommandTorque(command)));
  }

 private:
  double torque_lsb_nm_;
};

std::unique_ptr<CanDevice> Make(const CanDeviceSetup& setup) {
  return std::make_unique<HydraulicJoint>(setup);
}

constexpr CanProfileKey kKeys[] = {
    {"torque_lsb_nm", 1e-5, 10.0, &JointScalingConfig::torque_lsb_nm},
};

}  // namespace

const CanProfile kHydraulicJointProfile = {
    "hydraulic_joint", true, 0u, hydraulic::kTpdoObjects, hydraulic::kRpdoObjects, kKeys, &Make,
};

}  // namespace hal
