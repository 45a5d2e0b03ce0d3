#pragma once
// TowrISIR's layout facts that the message types, the CAN map, the simulator and the controller
// are all sized by, written once (docs/robot-model.md): four wheels, LF RF LH RH, and the names
// of their joints in config/towrisir.urdf. Everything else about the robot (joint order, arm
// offset, masses, limits) comes from the URDF and config/wbcd.yaml at start-up.

#include <array>
#include <string_view>

namespace wbcd::common {

inline constexpr int kNumWheels = 4;  ///< LF RF LH RH

/// The wheel joints' names in the URDF, LF RF LH RH: the default of every setup that names them.
inline constexpr std::array<std::string_view, kNumWheels> kWheelJointNames = {
    "lf_wheel", "rf_wheel", "lh_wheel", "rh_wheel"};

}  // namespace wbcd::common
