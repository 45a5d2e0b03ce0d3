#include "wbc/spatial/spatial_inertia.h"

namespace wbc {

Eigen::Matrix3d SpatialInertia::InertiaAboutOrigin() const {
  const Eigen::Matrix3d S = Skew(com_);
  return inertia_com_ + mass_ * S * S.transpose();
}

Eigen::Matrix<double, 6, 6> SpatialInertia::Matrix() const {
  const Eigen::Matrix3d S = Skew(com_);
  Eigen::Matrix<double, 6, 6> I;
  I.topLeftCorner<3, 3>() = inertia_com_ + mass_ * S * S.transpose();
  I.topRightCorner<3, 3>() = mass_ * S;
  I.bottomLeftCorner<3, 3>() = mass_ * S.transpose();
  I.bottomRightCorner<3, 3>() = mass_ * Eigen::Matrix3d::Identity();
  return I;
}

SpatialInertia SpatialInertia::Combined(const SpatialInertia& other) const {
  const double m = mass_ + other.mass_;
  if (m <= 0.0) return SpatialInertia();
  const Eigen::Vector3d c = (mass_ * com_ + other.mass_ * other.com_) / m;
  // Move both rotational inertias to the common centre of mass (parallel-axis theorem).
  const Eigen::Vector3d d1 = com_ - c;
  const Eigen::Vector3d d2 = other.com_ - c;
  const Eigen::Matrix3d S1 = Skew(d1);
  const Eigen::Matrix3d S2 = Skew(d2);
  const Eigen::Matrix3d I = inertia_com_ + mass_ * S1 * S1.transpose() + other.inertia_com_ +
                            other.mass_ * S2 * S2.transpose();
  return SpatialInertia(m, c, I);
}

SpatialInertia SpatialInertia::ExpressedIn(const Eigen::Matrix3d& R_AB,
                                           const Eigen::Vector3d& p_AB) const {
  return SpatialInertia(mass_, R_AB * com_ + p_AB, R_AB * inertia_com_ * R_AB.transpose());
}

}  // namespace wbc
