#pragma once
// A CAN device profile as one unit (docs/can-devices.md, "Adding a device"): what the map loader,
// the backend's start-up and tick, and wbcd-rig need to know of one kind of node. A profile is a
// CanProfile (its name in the map, its objects, its map keys, its driver's factory) and a
// CanDevice, the driver one node of that profile gets: the SDO configuration beyond the PDO
// layout, the decode of its TPDO values into the hal::State, the encode of the hal::Command into
// its RPDO values, and its master state machine. Every profile is registered once, by name, in
// CanProfiles() (can_profiles.cc); everything else iterates over it.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "hal/backend.h"
#include "hal/can/bus.h"
#include "hal/canopen/pdo.h"
#include "hal/canopen/sdo_client.h"
#include "hal/devices/joint_scaling.h"
#include "hal/devices/object_ref.h"
#include "hal/health.h"

namespace hal {

struct CanDeviceConfig;
struct JointScalingConfig;

/// What the tick tells a driver's Decode beyond its objects.
struct CanDecodeContext {
  std::int64_t syncs = 0;       ///< SYNCs sent on the node's bus so far
  int stale_periods = 3;        ///< a sensor's sample counter unchanged longer: stale [SYNCs]
  std::uint16_t emcy_code = 0;  ///< the node's last EMCY code (0: none, or acknowledged)
};

/// What a driver's Decode found.
struct CanDeviceReading {
  DeviceHealth health = DeviceHealth::kUnknown;
  bool fault = false;  ///< the node reports a fault (kDeviceFault with its EMCY code)
  bool stale = false;  ///< a sensor repeats an old sample (kSensorStale)
};

/// The SDO channel to one node at start-up (blocking; SdoError on an abort or a timeout).
struct CanSdo {
  can::Bus& bus;
  std::uint8_t node_id;
  const canopen::SdoOptions& options;
};

/// One node's driver. Decode, Encode and OnFaultResetWindow run in the tick: noexcept, no
/// allocation, no lock. Configure runs at start-up and may throw.
class CanDevice {
 public:
  virtual ~CanDevice() = default;
  /// The profile's SDO configuration after the heartbeat and PDO layout (a drive's mode of
  /// operation, the read-backs of the scaling the map assumes). Throws SdoError, or
  /// std::runtime_error naming the object and both values.
  virtual void Configure(const CanSdo& sdo) const { (void)sdo; }
  /// The node's latest TPDO values into `state` (its joint, or its sensor's fields).
  virtual CanDeviceReading Decode(const CanDecodeContext& context, State* state) noexcept = 0;
  /// One master cycle: the command into the RPDO values; nullptr: torque off (drives disabled
  /// with their brakes, hydraulic nodes in HOLD, zero torque).
  virtual void Encode(const Command* command) noexcept { (void)command; }
  /// Called every cycle of the CLEAR_FAULT window: a master in FAULT asks for its reset edge.
  virtual void OnFaultResetWindow() noexcept {}
};

/// What a driver is made from: the node's map entry, its process image (the objects of its PDO
/// layout; the driver keeps the image and its slots), the joint's effort limit, and the name for
/// errors ("config/can/towrisir.yaml: node 4 (lf_wheel) on bus leg_lf").
struct CanDeviceSetup {
  const CanDeviceConfig& config;
  canopen::ProcessImage& image;
  double max_torque_nm = 1e9;
  std::string where;
};

/// A profile-specific key of a device entry in the map: a number in [min, max] into one field
/// of JointScalingConfig.
struct CanProfileKey {
  const char* key;
  double min;
  double max;
  double JointScalingConfig::*field;
};

struct CanProfile {
  /// The name in the map (`profiles:` and each device's `profile:`).
  const char* name;
  /// A joint node: drives the model joint of its name (keys counts_per_rad, direction,
  /// offset_rad). Otherwise a sensor node: exactly one per map, named as its profile.
  bool joint;
  /// CiA 301 0x1000 device type the rig's node reports.
  std::uint32_t device_type;
  /// The objects the driver reads from the TPDOs and writes into the RPDOs: the map's layout
  /// must map them (checked at start-up, and the loader names a missing one).
  std::span<const devices::ObjectRef> tpdo_objects;
  std::span<const devices::ObjectRef> rpdo_objects;
  /// The profile's own required keys of a device entry.
  std::span<const CanProfileKey> keys;
  /// The node's driver (throws std::runtime_error naming setup.where on a bad setup).
  std::unique_ptr<CanDevice> (*make)(const CanDeviceSetup& setup);
};

/// The entry of a registry named `name`, or nullptr.
template <typename P>
const P* FindByName(std::span<const P* const> registry, std::string_view name) noexcept {
  for (const P* p : registry) {
    if (name == p->name) return p;
  }
  return nullptr;
}

/// Every registered profile, in registration order.
std::span<const CanProfile* const> CanProfiles() noexcept;
/// The profile named `name`, or nullptr.
const CanProfile* FindCanProfile(std::string_view name) noexcept;

/// The slot of each of `objects` in `image`, in order; throws naming `where`, the profile, the
/// object and `direction` ("TPDO", "RPDO") when the layout lacks one.
template <std::size_t N>
std::array<canopen::ProcessImage::Slot, N> ResolveSlots(
    const canopen::ProcessImage& image, const std::array<devices::ObjectRef, N>& objects,
    const CanDeviceSetup& setup, const char* direction);
canopen::ProcessImage::Slot ResolveSlot(const canopen::ProcessImage& image,
                                        const devices::ObjectRef& object,
                                        const CanDeviceSetup& setup, const char* direction);

template <std::size_t N>
std::array<canopen::ProcessImage::Slot, N> ResolveSlots(
    const canopen::ProcessImage& image, const std::array<devices::ObjectRef, N>& objects,
    const CanDeviceSetup& setup, const char* direction) {
  std::array<canopen::ProcessImage::Slot, N> slots{};
  for (std::size_t k = 0; k < N; ++k) slots[k] = ResolveSlot(image, objects[k], setup, direction);
  return slots;
}

/// The JointScaling of a joint node: the map's scaling with the joint's effort limit [N m].
devices::JointScaling JointScalingOf(const CanDeviceConfig& config, double max_torque_nm) noexcept;

}  // namespace hal
