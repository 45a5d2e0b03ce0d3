#pragma once
// `wbcd-model info`: a human-readable and a JSON description of a model.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <ostream>

#include "wbc/model.h"

namespace wbcd::tools {

/// The JSON document of `wbcd-model info --json` (docs/robot-model.md lists its fields).
/// \param posture joint positions in velocity order [rad] for the CoM figures (size
///                model.num_joints()), or empty for the zero posture.
nlohmann::json ModelInfoJson(const wbc::Model& model, const Eigen::VectorXd& posture);

/// The same facts as a table for people.
void PrintModelInfo(const wbc::Model& model, const Eigen::VectorXd& posture, std::ostream& out);

}  // namespace wbcd::tools
