#pragma once
// RigNode: one node of the CAN map as wbcd-rig emulates it: a CANopen slave (NMT, SDO, PDOs,
// heartbeat, EMCY) with the profile's objects in its dictionary, and behind them the device its
// profile's node side makes (node_device.h, registered by name in RigProfiles(): a CiA 402
// drive, a hydraulic joint node, the IMU or the base-position node; docs/can.md, "The rig";
// docs/can-devices.md for the objects).
//
// Each control cycle (one SYNC round) the rig calls Actuate() before the physics step (the RPDO
// values go into the device, which runs one cycle and says what the joint gets) and Measure()
// after it (the simulated measurements go into the TPDO objects the SYNC then sends).

#include <cstdint>
#include <memory>
#include <string>

#include "hal/backend.h"
#include "hal/can_backend/can_map.h"
#include "hal/devices/joint_scaling.h"
#include "sim_backend/rig/canopen_slave.h"
#include "sim_backend/rig/gated_bus.h"
#include "sim_backend/rig/node_device.h"

namespace rig {

class RigNode {
 public:
  /// \param bus            the socket of the node's bus (shared by its nodes)
  /// \param max_torque_nm  the joint's effort limit (joint nodes) [N m]
  /// \param bandwidth_hz   hydraulic torque bandwidth [Hz]
  RigNode(const hal::CanDeviceConfig& config, hal::can::Bus* bus, bool fd, double period_s,
          double max_torque_nm, double bandwidth_hz);

  const hal::CanDeviceConfig& config() const { return config_; }
  CanopenSlave& slave() { return *slave_; }
  const CanopenSlave& slave() const { return *slave_; }
  bool is_joint() const { return config_.joint >= 0; }

  /// The RPDO values into the device and one device cycle. Joints only.
  Actuation Actuate() noexcept;
  /// The measurements after the physics step into the TPDO objects. `held_tau_nm` is the torque
  /// the rig's hold applied (the hydraulic load cell reads it) [N m, model sense].
  void Measure(const hal::State& state, double held_tau_nm) noexcept;
  /// EMCYs the device raised, onto the bus.
  void FlushEmcy();

  // Fault injection (docs/can.md, "The rig").
  void InjectFault(std::uint16_t code);
  void SendEmcy(std::uint16_t code);
  void set_stuck(bool stuck);
  void set_silent(bool silent);
  bool silent() const { return silent_; }
  /// The bus-off gate (shared by the nodes of a bus): closes the node's sending side.
  void set_bus_off(bool off);
  /// The device's state for the log ("OPERATION ENABLED", "ACTIVE", "ok").
  std::string DeviceState() const;
  /// Whether the device applies torque (enabled drive, active hydraulic node); sensors: true.
  bool enabled() const;

 private:
  hal::CanDeviceConfig config_;
  GatedBus gate_;
  std::unique_ptr<CanopenSlave> slave_;
  std::unique_ptr<NodeDevice> device_;
  bool silent_ = false;
  bool bus_off_ = false;
};

}  // namespace rig
