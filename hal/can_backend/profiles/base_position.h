#pragma once
// The base_position profile: the base origin's position and velocity in the world frame (the
// paper's "GPS"; docs/can-devices.md, "Base position node").

#include "hal/can_backend/can_profile.h"

namespace hal {

extern const CanProfile kBasePositionProfile;

}  // namespace hal
