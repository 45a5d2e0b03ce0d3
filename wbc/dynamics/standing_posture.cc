#include "wbc/dynamics/standing_posture.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "wbc/dynamics/centroidal.h"
#include "wbc/dynamics/workspace.h"

namespace wbc {

StandingPosture ComputeStandingPosture(const Model& model, const Eigen::VectorXd& posture,
                                       double wheel_radius_m) {
  Eigen::VectorXd q = model.NeutralConfiguration();
  q.tail(model.num_joints()) = posture;
  Workspace ws(model);
  StandingPosture out;
  out.com_B = ComputeCenterOfMass(model, q, BodySubset::kQuadruped, &ws);
  // Base at the origin with identity orientation: the lowest wheel centre is radius above the
  // ground.
  double lowest = std::numeric_limits<double>::infinity();
  for (int i = 1; i < model.num_bodies(); ++i) {
    if (model.body(i).joint_type != JointType::kContinuous) continue;
    lowest = std::min(lowest, ws.X_WB[static_cast<std::size_t>(i)].translation().z());
  }
  out.base_height_m = std::isfinite(lowest) ? wheel_radius_m - lowest : 0.0;
  out.com_height_m = out.base_height_m + out.com_B.z();
  return out;
}

double StandingStartHeightM(const Model& model, const Eigen::VectorXd& posture,
                            double wheel_radius_m) {
  const double h = ComputeStandingPosture(model, posture, wheel_radius_m).base_height_m;
  return std::round(h * 1e4) / 1e4;
}

Eigen::VectorXd StandingConfiguration(const Model& model, const Eigen::VectorXd& posture,
                                      double wheel_radius_m) {
  Eigen::VectorXd q = model.NeutralConfiguration();
  q(2) = StandingStartHeightM(model, posture, wheel_radius_m);
  q.tail(model.num_joints()) = posture;
  return q;
}

}  // namespace wbc
