#pragma once
// Helpers of the simulation tests: the robot of config/wbcd.yaml, its nominal standing state, and
// the trivial "estimator" of ideal sensors (hal::State -> wbc state), which the daemon will own.

#include <Eigen/Geometry>
#include <string>

#include "daemon/config/config.h"
#include "hal/backend.h"
#include "wbc/dynamics/standing_posture.h"
#include "wbc/model.h"

namespace wbcd::test {

inline const std::string kSimConfig = std::string(WBCD_SOURCE_DIR) + "/config/wbcd.yaml";

/// The standing start (wbc::StandingConfiguration), the base `lift_m` higher.
inline Eigen::VectorXd NominalStandingQ(const LoadedRobot& robot, double lift_m = 0.0) {
  Eigen::VectorXd q = wbc::StandingConfiguration(robot.model, robot.config.robot.nominal_posture,
                                                 robot.config.robot.wheel_radius_m);
  q(2) += lift_m;
  return q;
}

/// Tilt of the base z axis from the world z axis [rad].
inline double BaseTilt(const Eigen::Quaterniond& R_WB) {
  const double c = (R_WB * Eigen::Vector3d::UnitZ()).z();
  return std::acos(std::min(1.0, std::max(-1.0, c)));
}

}  // namespace wbcd::test
