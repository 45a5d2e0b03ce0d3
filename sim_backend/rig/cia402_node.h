#pragma once
// rig: the cia402_drive profile's node side: a CiA 402 drive in CST (Cia402Device)
// (docs/can-devices.md; node_device.h).

#include "sim_backend/rig/node_device.h"

namespace rig {

extern const RigProfile kCia402NodeProfile;

}  // namespace rig
