#pragma once
// rig: the base_position profile's node side: the base origin's position and velocity in W
// (docs/can-devices.md; node_device.h).

#include "sim_backend/rig/node_device.h"

namespace rig {

extern const RigProfile kBasePositionNodeProfile;

}  // namespace rig
