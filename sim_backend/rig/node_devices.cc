// The registry of the rig's node devices (docs/can-devices.md, "Adding a device"): the node side
// of every CAN device profile once, by the profile's name.

#include <array>
#include <string_view>

#include "hal/can_backend/can_profile.h"
#include "sim_backend/rig/base_position_node.h"
#include "sim_backend/rig/cia402_node.h"
#include "sim_backend/rig/hydraulic_joint_node.h"
#include "sim_backend/rig/imu_node.h"
#include "sim_backend/rig/node_device.h"

namespace rig {
namespace {

constexpr std::array<const RigProfile*, 4> kProfiles = {
    &kCia402NodeProfile,
    &kHydraulicJointNodeProfile,
    &kImuNodeProfile,
    &kBasePositionNodeProfile,
};

}  // namespace

std::span<const RigProfile* const> RigProfiles() noexcept { return kProfiles; }

const RigProfile* FindRigProfile(std::string_view name) noexcept {
  return hal::FindByName(RigProfiles(), name);
}

}  // namespace rig
