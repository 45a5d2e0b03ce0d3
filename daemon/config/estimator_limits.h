#pragma once
// safety.estimator of config/wbcd.yaml (docs/configuration.md): when the estimator calls a state
// unusable (invalid_state) or a joint beyond its limits (joint_limit; docs/daemon.md, "Faults and
// what the robot does"). Plain data, apart from config.h so that the estimator needs nothing
// else.

namespace wbcd {

struct EstimatorLimits {
  double max_speed = 100.0;            ///< largest |v| entry [rad/s, m/s]
  double joint_limit_margin = 0.1;     ///< allowed excursion beyond a position limit [rad]
  double velocity_limit_factor = 1.5;  ///< allowed |qd| as a multiple of the URDF limit [-]
};

}  // namespace wbcd
