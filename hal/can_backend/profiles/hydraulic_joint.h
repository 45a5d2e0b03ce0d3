#pragma once
// The hydraulic_joint profile: a leg joint's servo-valve node, CiA 408-inspired, closing the
// joint torque loop (docs/can-devices.md, "Hydraulic joint nodes").

#include "hal/can_backend/can_profile.h"

namespace hal {

extern const CanProfile kHydraulicJointProfile;

}  // namespace hal
