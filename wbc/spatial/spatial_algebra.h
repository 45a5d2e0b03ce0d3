#pragma once
// Featherstone's 6-D spatial vectors ("Rigid Body Dynamics Algorithms", 2008, ch. 2), angular
// part first, and the action of a rigid transform (a Plücker transform) on them.
//
// A motion vector m = [w; v] (angular velocity; linear velocity of the point at the origin of
// the frame of expression). A force vector f = [n; f] (moment about that origin; force).
// For X_PB (pose of B in P, R = R_PB, p = p_PB) the Plücker transforms are (RBDA eq. 2.24-2.28)
//   motion, P coordinates -> B coordinates:  w_B = R' w_P,  v_B = R' (v_P + w_P x p)
//   force,  B coordinates -> P coordinates:  f_P = R f_B,  n_P = R n_B + p x (R f_B)
// and their inverses. The functions are small and inline: they are the inner loop of every
// algorithm in wbc/dynamics.

#include <Eigen/Core>

#include "wbc/spatial/rigid_transform.h"

namespace wbc {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix3x6d = Eigen::Matrix<double, 3, 6>;

/// Motion vector in P coordinates -> the same motion in B coordinates (B_X_P m).
inline Vector6d MotionToChild(const RigidTransform& X_PB, const Vector6d& m_P) {
  const Eigen::Matrix3d& R = X_PB.rotation();
  const Eigen::Vector3d w = m_P.head<3>();
  Vector6d m_B;
  m_B.head<3>() = R.transpose() * w;
  m_B.tail<3>() = R.transpose() * (m_P.tail<3>() + w.cross(X_PB.translation()));
  return m_B;
}

/// Motion vector in B coordinates -> the same motion in P coordinates (P_X_B m).
inline Vector6d MotionToParent(const RigidTransform& X_PB, const Vector6d& m_B) {
  const Eigen::Matrix3d& R = X_PB.rotation();
  Vector6d m_P;
  m_P.head<3>() = R * m_B.head<3>();
  m_P.tail<3>() = R * m_B.tail<3>() + X_PB.translation().cross(m_P.head<3>());
  return m_P;
}

/// Force vector in B coordinates -> the same force in P coordinates (P_X_B^* f).
inline Vector6d ForceToParent(const RigidTransform& X_PB, const Vector6d& f_B) {
  const Eigen::Matrix3d& R = X_PB.rotation();
  Vector6d f_P;
  f_P.tail<3>() = R * f_B.tail<3>();
  f_P.head<3>() = R * f_B.head<3>() + X_PB.translation().cross(f_P.tail<3>());
  return f_P;
}

/// Force vector in P coordinates -> the same force in B coordinates (B_X_P^* f).
inline Vector6d ForceToChild(const RigidTransform& X_PB, const Vector6d& f_P) {
  const Eigen::Matrix3d& R = X_PB.rotation();
  Vector6d f_B;
  f_B.tail<3>() = R.transpose() * f_P.tail<3>();
  f_B.head<3>() = R.transpose() * (f_P.head<3>() - X_PB.translation().cross(f_P.tail<3>()));
  return f_B;
}

/// The 6x6 matrix P_X_B that maps motion vectors from B to P coordinates (RBDA eq. 2.24).
/// Its transpose maps force vectors from P to B coordinates.
inline Matrix6d MotionTransformMatrix(const RigidTransform& X_PB) {
  const Eigen::Matrix3d& R = X_PB.rotation();
  const Eigen::Vector3d& p = X_PB.translation();
  Matrix6d X;
  X.topLeftCorner<3, 3>() = R;
  X.topRightCorner<3, 3>().setZero();
  X.bottomLeftCorner<3, 3>() << 0.0, -p.z(), p.y(), p.z(), 0.0, -p.x(), -p.y(), p.x(), 0.0;
  X.bottomLeftCorner<3, 3>() = X.bottomLeftCorner<3, 3>() * R;
  X.bottomRightCorner<3, 3>() = R;
  return X;
}

/// Spatial cross product for motion vectors, v x m (RBDA eq. 2.31).
inline Vector6d MotionCross(const Vector6d& v, const Vector6d& m) {
  const Eigen::Vector3d w = v.head<3>();
  Vector6d r;
  r.head<3>() = w.cross(m.head<3>());
  r.tail<3>() = w.cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return r;
}

/// Spatial cross product for force vectors, v x* f (RBDA eq. 2.32).
inline Vector6d ForceCross(const Vector6d& v, const Vector6d& f) {
  const Eigen::Vector3d w = v.head<3>();
  Vector6d r;
  r.head<3>() = w.cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  r.tail<3>() = w.cross(f.tail<3>());
  return r;
}

}  // namespace wbc
