#pragma once
// wbcd-model dynamics URDF --state STATE.json [--json]: the dynamics of one state (M, C+G, G,
// wheel contact Jacobians, end-effector Jacobian, quadruped CoM and JG) as JSON arrays. The state
// file format is in docs/dynamics.md.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wbc/model.h"

namespace wbcd::tools {

/// Reads a state file into q (dim nq) and v (dim nv). Throws wbc::ConfigError naming the file
/// and the key for a missing file, broken JSON, a missing key or an array of the wrong size.
void LoadDynamicsState(const std::string& path, const wbc::Model& model, Eigen::VectorXd* q,
                       Eigen::VectorXd* v);

/// The numbers printed by the command, from wbc::TickDynamics at (q, v).
nlohmann::json DynamicsJson(const wbc::Model& model, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& v);

/// Runs the command (its command line parsed by wbcd-model's main); returns the exit status.
/// Throws wbc::ConfigError for a bad URDF or state file.
int RunDynamicsCommand(const std::string& urdf, const std::string& state, bool json);

}  // namespace wbcd::tools
