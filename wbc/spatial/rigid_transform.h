#pragma once
// A rigid transform in monogram notation (wbc/README.md): X_AB is the pose of frame B in frame A.
//   R_AB  rotation that takes vectors expressed in B into A (columns: B's axes in A),
//   p_AB  position of B's origin, expressed in A [m].
// Composition: X_AC = X_AB * X_BC. A point p_B expressed in B is X_AB * p_B in A.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wbc {

class RigidTransform {
 public:
  RigidTransform() : R_(Eigen::Matrix3d::Identity()), p_(Eigen::Vector3d::Zero()) {}
  RigidTransform(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) : R_(R), p_(p) {}

  static RigidTransform Identity() { return RigidTransform(); }

  const Eigen::Matrix3d& rotation() const { return R_; }
  const Eigen::Vector3d& translation() const { return p_; }
  Eigen::Matrix3d& mutable_rotation() { return R_; }
  Eigen::Vector3d& mutable_translation() { return p_; }

  /// X_AC = X_AB * X_BC.
  RigidTransform operator*(const RigidTransform& X_BC) const {
    return RigidTransform(R_ * X_BC.R_, R_ * X_BC.p_ + p_);
  }
  /// p_A = X_AB * p_B (a point, not a free vector).
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_B) const { return R_ * p_B + p_; }

  /// X_BA from X_AB.
  RigidTransform inverse() const { return RigidTransform(R_.transpose(), -(R_.transpose() * p_)); }

 private:
  Eigen::Matrix3d R_;
  Eigen::Vector3d p_;
};

}  // namespace wbc
