#pragma once
// The cia402_drive profile: an electric drive in CiA 402 cyclic synchronous torque (the wheels
// and the arm joints; docs/can-devices.md, "CiA 402 drives").

#include "hal/can_backend/can_profile.h"

namespace hal {

extern const CanProfile kCia402DriveProfile;

}  // namespace hal
