// The registry of the CAN device profiles (docs/can-devices.md, "Adding a device"): every
// profile once, by name. The map loader, the backend and wbcd-rig iterate over this list.

#include <array>
#include <string_view>

#include "hal/can_backend/can_profile.h"
#include "hal/can_backend/profiles/base_position.h"
#include "hal/can_backend/profiles/cia402_drive.h"
#include "hal/can_backend/profiles/hydraulic_joint.h"
#include "hal/can_backend/profiles/imu.h"

namespace hal {
namespace {

constexpr std::array<const CanProfile*, 4> kProfiles = {
    &kCia402DriveProfile,
    &kHydraulicJointProfile,
    &kImuProfile,
    &kBasePositionProfile,
};

}  // namespace

std::span<const CanProfile* const> CanProfiles() noexcept { return kProfiles; }

const CanProfile* FindCanProfile(std::string_view name) noexcept {
  return FindByName(CanProfiles(), name);
}

}  // namespace hal
