#pragma once
// A pose of the end-effector frame: position [m] and orientation, in the frame the user names
// (world W for the plans, base B for the IK).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wbcd::planner {

struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R = Eigen::Quaterniond::Identity();
};

/// Straight line in position and slerp in orientation, s in [0, 1].
inline Pose Interpolate(const Pose& a, const Pose& b, double s) {
  return Pose{a.p + s * (b.p - a.p), a.R.slerp(s, b.R)};
}

/// The orientation whose x axis is `x` (the tool axis, pointing into a surface) and whose z axis
/// is as close to world up as possible. x must not be vertical.
inline Eigen::Quaterniond ToolFacing(const Eigen::Vector3d& x) {
  const Eigen::Vector3d xe = x.normalized();
  const Eigen::Vector3d ye = Eigen::Vector3d::UnitZ().cross(xe).normalized();
  Eigen::Matrix3d R;
  R << xe, ye, xe.cross(ye);
  return Eigen::Quaterniond(R);
}

}  // namespace wbcd::planner
