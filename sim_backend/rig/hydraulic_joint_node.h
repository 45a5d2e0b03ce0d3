#pragma once
// rig: the hydraulic_joint profile's node side: a hydraulic joint node (HydraulicJointDevice)
// (docs/can-devices.md; node_device.h).

#include "sim_backend/rig/node_device.h"

namespace rig {

extern const RigProfile kHydraulicJointNodeProfile;

}  // namespace rig
