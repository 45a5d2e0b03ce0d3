#pragma once
// JointCanDevice: what the two joint profiles' drivers share (a CiA 402 drive, a hydraulic
// joint node): the joint's scaling, the slots of the status word, position, velocity and torque
// it reads and of the command word and setpoint it writes, and its master (a DeviceMaster,
// hal/devices/device_master.h). Each profile adds its torque unit, its health and its goals.

#include <cstdint>

#include "hal/can_backend/can_map.h"
#include "hal/can_backend/can_profile.h"

namespace hal {

template <typename Master>
class JointCanDevice : public CanDevice {
 public:
  /// The objects, in the profile's terms: four it reads, two it writes.
  struct Objects {
    devices::ObjectRef status, position, velocity, torque;
    devices::ObjectRef command, setpoint;
  };

  JointCanDevice(const CanDeviceSetup& setup, const Objects& o)
      : image_(setup.image),
        scaling_(JointScalingOf(setup.config, setup.max_torque_nm)),
        joint_(static_cast<Eigen::Index>(setup.config.joint)),
        status_(ResolveSlot(image_, o.status, setup, "TPDO")),
        position_(ResolveSlot(image_, o.position, setup, "TPDO")),
        velocity_(ResolveSlot(image_, o.velocity, setup, "TPDO")),
        torque_(ResolveSlot(image_, o.torque, setup, "TPDO")),
        command_(ResolveSlot(image_, o.command, setup, "RPDO")),
        setpoint_(ResolveSlot(image_, o.setpoint, setup, "RPDO")) {
    if (!devices::IsValid(scaling_)) throw std::runtime_error(setup.where + ": invalid scaling");
  }

  void OnFaultResetWindow() noexcept override {
    if (master_.in_fault() && !master_.fault_reset_pending()) master_.RequestFaultReset();
  }

 protected:
  std::uint16_t status_word() const noexcept {
    return static_cast<std::uint16_t>(image_.value(status_));
  }
  std::int16_t torque_value() const noexcept {
    return static_cast<std::int16_t>(image_.value(torque_));
  }
  /// The joint's position and velocity from the counts, and `tau_nm`, into the state.
  void SetJoint(State* state, double tau_nm) const noexcept {
    state->joint_position(joint_) =
        devices::PositionFromCounts(scaling_, static_cast<std::int32_t>(image_.value(position_)));
    state->joint_velocity(joint_) =
        devices::VelocityFromCounts(scaling_, static_cast<std::int32_t>(image_.value(velocity_)));
    state->joint_torque(joint_) = tau_nm;
  }
  /// The command's torque for this joint [N m, model]; 0 without a command.
  double CommandTorque(const Command* command) const noexcept {
    return command != nullptr ? command->joint_torque(joint_) : 0.0;
  }
  /// One master cycle on the latest status word; `setpoint` passes where the master lets it.
  void Send(std::int16_t setpoint) noexcept {
    image_.set_value(command_, master_.Update(status_word()));
    image_.set_value(setpoint_, master_.Setpoint(setpoint));
  }

  canopen::ProcessImage& image_;
  devices::JointScaling scaling_;
  Eigen::Index joint_;
  Master master_;

 private:
  canopen::ProcessImage::Slot status_, position_, velocity_, torque_, command_, setpoint_;
};

}  // namespace hal
