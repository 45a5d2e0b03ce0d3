#pragma once
// `wbcd-model info`: a human-readable and a JSON description of a model.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <ostream>

#include "wbc/model.h"

namespace wbcd::tools {

/// Where the quadruped stands in a posture: its CoM relative to the base, and, with the wheels on
/// flat ground, the heights of the base and of the CoM.
struct StandingPosture {
  Eigen::Vector3d com_B = Eigen::Vector3d::Zero();  ///< quadruped CoM in the base frame [m]
  double base_height_m = 0.0;  ///< base origin above the ground, lowest wheel touching it
  double com_height_m = 0.0;   ///< quadruped CoM above the ground [m]
};

/// \param posture joint positions in velocity order [rad] (model.num_joints())
/// \param wheel_radius_m rolling radius of the wheels; the wheels are the continuous joints
StandingPosture ComputeStandingPosture(const wbc::Model& model, const Eigen::VectorXd& posture,
                                       double wheel_radius_m);

/// The JSON document of `wbcd-model info --json` (docs/robot-model.md lists its fields).
/// \param standing the posture figures, or nullptr when no configuration was given.
nlohmann::json ModelInfoJson(const wbc::Model& model, const StandingPosture* standing);

/// The same facts as a table for people.
void PrintModelInfo(const wbc::Model& model, const StandingPosture* standing, std::ostream& out);

}  // namespace wbcd::tools
