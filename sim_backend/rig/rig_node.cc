#include "sim_backend/rig/rig_node.h"

#include <stdexcept>

#include "hal/can_backend/can_profile.h"
#include "hal/devices/emergency.h"

namespace rig {

RigNode::RigNode(const hal::CanDeviceConfig& config, hal::can::Bus* bus, bool fd, double period_s,
                 double max_torque_nm, double bandwidth_hz)
    : config_(config), gate_(bus) {
  const RigProfile* profile =
      config.profile != nullptr ? FindRigProfile(config.profile->name) : nullptr;
  if (profile == nullptr) {
    throw std::runtime_error("wbcd-rig: node " + config.name + ": no emulation of profile " +
                             (config.profile != nullptr ? config.profile->name : "(none)"));
  }
  CanopenSlaveOptions o;
  o.device_name = "wbcd-rig " + config.name;
  o.fd = fd;
  o.device_type = config.profile->device_type;
  slave_ = std::make_unique<CanopenSlave>(&gate_, config.node_id, o);
  device_ =
      profile->make({config, hal::JointScalingOf(config, max_torque_nm), period_s, bandwidth_hz});
  device_->AddObjects(slave_->od());
  // The daemon is gone (or cannot reach us): the drive faults, the valve closes.
  slave_->set_on_master_heartbeat_lost([this] { device_->OnMasterHeartbeatLost(); });
}

Actuation RigNode::Actuate() noexcept { return device_->Actuate(slave_->od()); }

void RigNode::Measure(const hal::State& state, double held_tau_nm) noexcept {
  device_->Measure(state, held_tau_nm, slave_->od());
}

void RigNode::FlushEmcy() {
  hal::devices::Emcy e;
  while (device_->TakeEmcy(&e)) slave_->SendEmcy(e.error_code, e.error_register);
}

void RigNode::InjectFault(std::uint16_t code) {
  if (!device_->InjectFault(code)) SendEmcy(code);  // a sensor node's fault is its EMCY
}

void RigNode::SendEmcy(std::uint16_t code) {
  slave_->SendEmcy(code, hal::devices::ErrorRegisterFor(code));
}

void RigNode::set_stuck(bool stuck) { device_->set_stuck(stuck); }

void RigNode::set_silent(bool silent) {
  silent_ = silent;
  gate_.set_closed(silent_ || bus_off_);
}

void RigNode::set_bus_off(bool off) {
  bus_off_ = off;
  gate_.set_closed(silent_ || bus_off_);
}

std::string RigNode::DeviceState() const { return device_->State(); }

bool RigNode::enabled() const { return device_->enabled(); }

}  // namespace rig
