#include "estimation/state_prediction.h"

#include <Eigen/Geometry>

namespace wbcd::estimation {

void PredictState(double latency_s, const Eigen::VectorXd& v, Eigen::VectorXd* q) noexcept {
  if (!(latency_s > 0.0)) return;
  const double T = latency_s;
  Eigen::VectorXd& x = *q;
  const Eigen::Quaterniond R_WB =
      Eigen::Quaterniond(x(6), x(3), x(4), x(5)).normalized();  // x y z w in q
  x.head<3>() += R_WB * v.segment<3>(3) * T;
  const Eigen::Vector3d r = v.head<3>() * T;  // rotation vector over T, base axes [rad]
  const double angle = r.norm();
  if (angle > 1e-12) {
    const Eigen::Quaterniond R =
        (R_WB * Eigen::Quaterniond(Eigen::AngleAxisd(angle, r / angle))).normalized();
    x.segment<4>(3) = R.coeffs();
  }
  const Eigen::Index na = x.size() - 7;
  x.tail(na) += v.tail(na) * T;
}

}  // namespace wbcd::estimation
