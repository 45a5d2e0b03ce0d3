#pragma once
// Where the robot stands on flat ground in a posture: the one computation of the standing
// height, used by wbcd-model's report, the simulated robot's standing start and the tests.
// Start-up code: it sizes a Workspace (allocates), never call it in the tick.

#include <Eigen/Core>

#include "wbc/model.h"

namespace wbc {

/// The quadruped's CoM relative to the base and, with the wheels on flat ground, the heights of
/// the base and of the CoM.
struct StandingPosture {
  Eigen::Vector3d com_B = Eigen::Vector3d::Zero();  ///< quadruped CoM in the base frame [m]
  double base_height_m = 0.0;  ///< base origin above the ground, lowest wheel touching it
  double com_height_m = 0.0;   ///< quadruped CoM above the ground [m]
};

/// \param posture joint positions in velocity order [rad] (model.num_joints())
/// \param wheel_radius_m rolling radius of the wheels; the wheels are the continuous joints
StandingPosture ComputeStandingPosture(const Model& model, const Eigen::VectorXd& posture,
                                       double wheel_radius_m);

/// The base height a standing start puts the robot at [m]: ComputeStandingPosture's
/// base_height_m rounded to 0.1 mm. A start is a rest state the robot settles from; the rounding
/// keeps it independent of the last bits of the kinematics (a reordered sum does not move every
/// simulated run), and 0.1 mm is far below what the settling corrects.
double StandingStartHeightM(const Model& model, const Eigen::VectorXd& posture,
                            double wheel_radius_m);

/// The standing start (nq): at the world origin, upright, the base at StandingStartHeightM, the
/// joints in `posture`.
Eigen::VectorXd StandingConfiguration(const Model& model, const Eigen::VectorXd& posture,
                                      double wheel_radius_m);

}  // namespace wbc
