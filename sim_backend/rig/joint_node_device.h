#pragma once
// rig::JointNodeDevice: what the node sides of the two joint profiles share (a CiA 402 drive, a
// hydraulic joint node): the joint and its scaling, the encoder counts from the world's joint
// state, and the fault hooks forwarded to the emulation (an EmulatedJointNode).

#include "hal/devices/joint_scaling.h"
#include "sim_backend/rig/node_device.h"

namespace rig {

template <typename Device>
class JointNodeDevice : public NodeDevice {
 public:
  bool TakeEmcy(hal::devices::Emcy* out) noexcept override { return device_.TakeEmcy(out); }
  bool InjectFault(std::uint16_t code) noexcept override {
    device_.InjectFault(code);
    return true;
  }
  void OnMasterHeartbeatLost() noexcept override { device_.OnMasterHeartbeatLost(); }
  void set_stuck(bool stuck) noexcept override { device_.StickPositionSensor(stuck); }
  std::string State() const override { return hal::devices::ToString(device_.state()); }

 protected:
  JointNodeDevice(const NodeDeviceSetup& setup, const typename Device::Config& config)
      : joint_(setup.config.joint), scaling_(setup.scaling), device_(config) {}

  /// The world's joint position and velocity into the encoder (device counts).
  void MeasureEncoder(const hal::State& state) noexcept {
    device_.SetPositionActual(
        hal::devices::CountsFromPosition(scaling_, state.joint_position(joint_)));
    device_.SetVelocityActual(
        hal::devices::CountsFromVelocity(scaling_, state.joint_velocity(joint_)));
  }

  Eigen::Index joint_;
  hal::devices::JointScaling scaling_;
  Device device_;
};

}  // namespace rig
