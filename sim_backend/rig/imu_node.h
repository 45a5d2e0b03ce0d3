#pragma once
// rig: the imu profile's node side: the IMU sampling the world's base orientation and rate
// (docs/can-devices.md; node_device.h).

#include "sim_backend/rig/node_device.h"

namespace rig {

extern const RigProfile kImuNodeProfile;

}  // namespace rig
