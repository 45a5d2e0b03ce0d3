#pragma once
// The simulated robot as the daemon and wbcd-rig start it: standing in the nominal posture at
// the origin, one physics step per control period, on flat ground with ideal sensors and
// actuators, or in the world, sensors and actuators of a wbcd-sim scenario file.

#include <Eigen/Core>
#include <string>

#include "sim_backend/sim_backend.h"
#include "wbc/model.h"

namespace wbcd::sim {

/// The base starts at wbc::StandingStartHeightM of the nominal posture: the wheels on the ground.
/// \param nominal_posture  config robot.nominal_posture (na) [rad]
/// \param sim_world        a scenario file (config/scenarios/*.yaml) whose world, sensors and
///                         actuators to use; "" for flat ground, ideal sensors and actuators
SimBackendParams StandingRobotParams(const wbc::Model& model,
                                     const Eigen::VectorXd& nominal_posture, double period_s,
                                     double wheel_radius_m, const std::string& sim_world);

}  // namespace wbcd::sim
