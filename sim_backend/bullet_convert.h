#pragma once
// Conversions between Eigen and Bullet (built with BT_USE_DOUBLE_PRECISION: btScalar is double,
// so nothing is rounded). Frames are the caller's: these only change the type.

#include <LinearMath/btQuaternion.h>
#include <LinearMath/btVector3.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wbcd::sim {

inline btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

inline Eigen::Vector3d FromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

/// The rotation R as a unit quaternion.
inline btQuaternion ToBt(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

/// The rotation of q (normalised first: Bullet's integration lets it drift off unit length).
inline Eigen::Matrix3d FromBt(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
}

}  // namespace wbcd::sim
