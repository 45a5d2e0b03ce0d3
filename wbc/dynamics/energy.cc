#include "wbc/dynamics/energy.h"

namespace wbc {

double KineticEnergy(const Model& /*model*/, const Workspace& ws) noexcept {
  double T = 0.0;
  for (int i = 0; i < ws.num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    T += 0.5 * ws.V[k].dot(ws.inertia[k] * ws.V[k]);
  }
  return T;
}

double PotentialEnergy(const Model& /*model*/, const Workspace& ws) noexcept {
  double U = 0.0;
  for (int i = 0; i < ws.num_bodies; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const RigidTransform& X = ws.X_WB[k];
    const Eigen::Vector3d mc_W =
        X.rotation() * ws.inertia[k].h + ws.inertia[k].mass * X.translation();
    U -= ws.gravity_W.dot(mc_W);
  }
  return U;
}

}  // namespace wbc
