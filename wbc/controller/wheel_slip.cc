#include "wbc/controller/wheel_slip.h"

#include <algorithm>

namespace wbc {

void WheelSlip::Reset() noexcept {
  slipping_.fill(false);
  above_.fill(0);
  below_.fill(0);
  speed_.fill(0.0);
  longitudinal_.fill(0.0);
}

void WheelSlip::Update(const Model& model, const Workspace& ws,
                       const std::array<int, kWheels>& wheel_bodies,
                       const std::array<bool, kWheels>& in_contact,
                       const std::array<Eigen::Vector3d, kWheels>& normal_W,
                       double radius_m) noexcept {
  for (std::size_t w = 0; w < static_cast<std::size_t>(kWheels); ++w) {
    if (!in_contact[w]) {
      speed_[w] = longitudinal_[w] = 0.0;
      slipping_[w] = false;
      above_[w] = below_[w] = 0;
      continue;
    }
    const auto b = static_cast<std::size_t>(wheel_bodies[w]);
    const Eigen::Matrix3d& R = ws.X_WB[b].rotation();
    const Eigen::Vector3d& n = normal_W[w];
    // ws.V is the body's spatial velocity in body coordinates [w; v at the body origin = C].
    const Eigen::Vector3d w_W = R * ws.V[b].head<3>();
    const Eigen::Vector3d v_C = R * ws.V[b].tail<3>();
    const Eigen::Vector3d v_P = v_C + w_W.cross(-radius_m * n);
    const Eigen::Vector3d v_t = v_P - v_P.dot(n) * n;  // in the ground plane
    const Eigen::Vector3d a = R * model.bodies()[b].axis_B;
    Eigen::Vector3d t = a.cross(n);
    const double tn = t.norm();
    longitudinal_[w] = tn > 1e-6 ? -v_t.dot(t) / tn : 0.0;  // + : the wheel spins faster
    speed_[w] = v_t.norm();
    // Counted up to what they are compared with (no overflow over a long run).
    above_[w] = speed_[w] > p_.on_speed_m_s ? std::min(above_[w] + 1, p_.confirm_ticks) : 0;
    below_[w] = speed_[w] < p_.off_speed_m_s ? std::min(below_[w] + 1, p_.release_ticks) : 0;
    if (!slipping_[w] && above_[w] >= p_.confirm_ticks) {
      slipping_[w] = true;
      ++onsets_[w];
    } else if (slipping_[w] && below_[w] >= p_.release_ticks) {
      slipping_[w] = false;
    }
    if (slipping_[w]) ++ticks_[w];
  }
}

}  // namespace wbc
