#pragma once
// rig::NodeDevice: the device behind one emulated node, the node side of a CAN device profile
// (hal/can_backend/can_profile.h is the master side; docs/can-devices.md, "Adding a device").
// It puts its objects into the node's dictionary, runs one cycle on the RPDO values the node
// received (joints: what the joint gets), writes the world's measurements into its TPDO objects,
// and takes the fault hooks of the rig's command line. Each profile's node side is registered
// once, by the profile's name, in RigProfiles() (node_devices.cc); RigNode iterates over none of
// them: it asks for its node's by name.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "hal/backend.h"
#include "hal/can_backend/can_map.h"
#include "hal/devices/emergency.h"
#include "hal/devices/joint_scaling.h"
#include "sim_backend/rig/object_dictionary.h"

namespace rig {

/// What a joint gets this cycle.
struct Actuation {
  bool torque = false;  ///< true: `tau_nm`; false: held (brake, closed valve), the rig holds it
  double tau_nm = 0.0;  ///< joint torque, model sense [N m]
};

/// What a node's device is made from.
struct NodeDeviceSetup {
  const hal::CanDeviceConfig& config;
  hal::devices::JointScaling scaling;  ///< joint nodes: the map's scaling, the effort limit
  double period_s = 1e-3;              ///< one SYNC round [s]
  double hydraulic_bandwidth_hz = 30.0;
};

class NodeDevice {
 public:
  virtual ~NodeDevice() = default;
  /// The profile's objects into the node's dictionary (PDO-mappable where the profile maps
  /// them), with the hooks an SDO write needs.
  virtual void AddObjects(ObjectDictionary& od) = 0;
  /// The RPDO values into the device and one device cycle. Sensors: nothing, no torque.
  virtual Actuation Actuate(const ObjectDictionary& od) noexcept {
    (void)od;
    return {};
  }
  /// The world's measurements into the TPDO objects. `held_tau_nm`: the torque the rig's hold
  /// applied to the joint [N m, model sense].
  virtual void Measure(const hal::State& state, double held_tau_nm,
                       ObjectDictionary& od) noexcept = 0;
  /// Pops a pending EMCY the device raised.
  virtual bool TakeEmcy(hal::devices::Emcy* out) noexcept {
    (void)out;
    return false;
  }
  /// Faults the device with `code`; false: it has no fault state (a sensor), its fault is the
  /// EMCY alone.
  virtual bool InjectFault(std::uint16_t code) noexcept {
    (void)code;
    return false;
  }
  /// The node's heartbeat consumer lost the master (0x1016): a joint faults (0x8130).
  virtual void OnMasterHeartbeatLost() noexcept {}
  /// Freezes (true) or releases its sensor: a joint's encoder, a sensor's whole sample.
  virtual void set_stuck(bool stuck) noexcept = 0;
  /// The device's state for the log ("OPERATION ENABLED", "ACTIVE", "sampling").
  virtual std::string State() const = 0;
  /// Whether it applies torque (enabled drive, active hydraulic node); sensors: true.
  virtual bool enabled() const noexcept { return true; }
};

struct RigProfile {
  const char* name;  ///< the hal profile's name (hal::CanProfile::name)
  std::unique_ptr<NodeDevice> (*make)(const NodeDeviceSetup& setup);
};

/// Every registered node side, in registration order.
std::span<const RigProfile* const> RigProfiles() noexcept;
/// The node side of the profile `name`, or nullptr.
const RigProfile* FindRigProfile(std::string_view name) noexcept;

}  // namespace rig
