#pragma once
// RigidBodyInertia: the spatial inertia of a rigid body (or of a composite of bodies) about the
// origin of its frame, kept as its 10 parameters: mass m, first moment h = m c and rotational
// inertia I_O about the origin. The 6x6 form (angular first, RBDA eq. 2.63) is
//   [ I_O  S(h) ; S(h)'  m 1 ].
// This is the form the recursive algorithms use: applying it to a motion vector and moving it to
// a parent frame (RBDA eq. 2.66, Table 2.5) cost a few dozen flops instead of 6x6 products.

#include <Eigen/Core>

#include "wbc/spatial/rigid_transform.h"
#include "wbc/spatial/spatial_algebra.h"
#include "wbc/spatial/spatial_inertia.h"

namespace wbc {

struct RigidBodyInertia {
  double mass = 0.0;                              ///< [kg]
  Eigen::Vector3d h = Eigen::Vector3d::Zero();    ///< first moment m c [kg m]
  Eigen::Matrix3d I_O = Eigen::Matrix3d::Zero();  ///< about the origin [kg m^2]

  static RigidBodyInertia FromSpatialInertia(const SpatialInertia& inertia) {
    RigidBodyInertia r;
    r.mass = inertia.mass();
    r.h = inertia.mass() * inertia.com();
    r.I_O = inertia.InertiaAboutOrigin();
    return r;
  }

  /// Momentum (a force vector) of the body moving with the motion vector v: [I_O w + h x v;
  /// m v + w x h].
  Vector6d operator*(const Vector6d& v) const {
    const Eigen::Vector3d w = v.head<3>();
    const Eigen::Vector3d lin = v.tail<3>();
    Vector6d f;
    f.head<3>() = I_O * w + h.cross(lin);
    f.tail<3>() = mass * lin + w.cross(h);
    return f;
  }

  /// Adds this inertia (expressed in frame B) to `parent` (expressed in P), given X_PB:
  /// parent += P_X_B^* I B_X_P (RBDA eq. 2.66, parallel-axis theorem with the first moment).
  void AddToParent(const RigidTransform& X_PB, RigidBodyInertia* parent) const {
    const Eigen::Matrix3d& R = X_PB.rotation();
    const Eigen::Vector3d& p = X_PB.translation();
    const Eigen::Vector3d h_P = R * h;
    const Eigen::Matrix3d I_rot = R * I_O * R.transpose();
    const double pp = p.squaredNorm();
    const double ph = p.dot(h_P);
    parent->mass += mass;
    parent->h += h_P + mass * p;
    parent->I_O += I_rot - mass * (p * p.transpose()) - p * h_P.transpose() - h_P * p.transpose();
    parent->I_O.diagonal().array() += mass * pp + 2.0 * ph;
  }

  /// The 6x6 matrix about the origin, angular part first.
  Matrix6d Matrix() const {
    Matrix6d M;
    Eigen::Matrix3d S;
    S << 0.0, -h.z(), h.y(), h.z(), 0.0, -h.x(), -h.y(), h.x(), 0.0;
    M.topLeftCorner<3, 3>() = I_O;
    M.topRightCorner<3, 3>() = S;
    M.bottomLeftCorner<3, 3>() = S.transpose();
    M.bottomRightCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
    return M;
  }
};

}  // namespace wbc
