#pragma once
// The imu profile: the trunk's IMU node, R_WB and w_WB in B (docs/can-devices.md, "IMU node").

#include "hal/can_backend/can_profile.h"

namespace hal {

extern const CanProfile kImuProfile;

}  // namespace hal
