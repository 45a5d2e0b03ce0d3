#include "wbc/controller/wheel_terrain.h"

#include <cmath>

namespace wbc {
namespace {

// `n` turned towards `prior` (both unit) so that their angle is at most max_tilt [rad].
Eigen::Vector3d BoundTilt(const Eigen::Vector3d& n, const Eigen::Vector3d& prior,
                          double max_tilt) noexcept {
  const double c = n.dot(prior);
  if (c >= std::cos(max_tilt)) return n;
  const Eigen::Vector3d side = n - c * prior;
  const double s = side.norm();
  if (s < 1e-12) return prior;
  return std::cos(max_tilt) * prior + std::sin(max_tilt) * side / s;
}

// The unit rolling direction a x n, or zero if the axis is along the normal.
Eigen::Vector3d Rolling(const Eigen::Vector3d& a, const Eigen::Vector3d& n) noexcept {
  const Eigen::Vector3d t = a.cross(n);
  const double norm = t.norm();
  return norm > 1e-6 ? Eigen::Vector3d(t / norm) : Eigen::Vector3d::Zero();
}

}  // namespace

void WheelTerrain::Update(const Model& model, const Workspace& ws,
                          const std::array<int, kWheels>& wheel_bodies,
                          const std::array<bool, kWheels>& in_contact,
                          const Eigen::Vector3d& prior_W, double radius_m, double dt_s) noexcept {
  const Eigen::Vector3d prior = prior_W.normalized();
  if (!initialized_) {
    for (Eigen::Vector3d& n : normal_) n = prior;
    offset_.setZero();
    initialized_ = true;
  }
  const double alpha = dt_s / (kFilterS + dt_s);
  for (int k = 0; k < kWheels; ++k) {
    const auto w = static_cast<std::size_t>(k);
    const auto b = static_cast<std::size_t>(wheel_bodies[w]);
    rate_(k) = 0.0;
    if (!in_contact[w]) continue;  // the centre's path is the terrain's only in contact
    const Eigen::Matrix3d& R = ws.X_WB[b].rotation();
    const Eigen::Vector3d a = R * model.bodies()[b].axis_B;
    const Eigen::Vector3d v_C = R * ws.V[b].tail<3>();
    const Eigen::Vector3d v_p = v_C - v_C.dot(a) * a;
    const double speed = v_p.norm();
    Eigen::Vector3d& n = normal_[w];
    if (speed > kMinSpeed) {
      Eigen::Vector3d measured = a.cross(v_p) / speed;
      if (measured.dot(prior) < 0.0) measured = -measured;
      measured = BoundTilt(measured, prior, kMaxTilt);
      n = (n + alpha * (measured - n)).normalized();
    }
    rate_(k) = v_C.dot(Rolling(a, n) - Rolling(a, prior)) / radius_m;
    offset_(k) += rate_(k) * dt_s;
  }
}

}  // namespace wbc
