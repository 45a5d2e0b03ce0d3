#pragma once
// The inertia of one rigid body, stored as mass, centre of mass and rotational inertia about the
// centre of mass, all in the body frame B. Matrix() is Featherstone's 6x6 spatial inertia about
// B's origin with the angular part first ("Rigid Body Dynamics Algorithms", eq. 2.63):
//   I_B = [ I_c + m S(c) S(c)'   m S(c) ;  m S(c)'   m 1 ],   S(c) = skew(c).

#include <Eigen/Core>

namespace wbc {

class SpatialInertia {
 public:
  SpatialInertia()
      : mass_(0.0), com_(Eigen::Vector3d::Zero()), inertia_com_(Eigen::Matrix3d::Zero()) {}
  /// \param mass        [kg], >= 0
  /// \param com_B       centre of mass in the body frame [m]
  /// \param inertia_com rotational inertia about the centre of mass, body axes [kg m^2]
  SpatialInertia(double mass, const Eigen::Vector3d& com_B, const Eigen::Matrix3d& inertia_com)
      : mass_(mass), com_(com_B), inertia_com_(inertia_com) {}

  double mass() const { return mass_; }
  const Eigen::Vector3d& com() const { return com_; }
  const Eigen::Matrix3d& inertia_com() const { return inertia_com_; }

  /// Rotational inertia about the body origin (parallel-axis theorem) [kg m^2].
  Eigen::Matrix3d InertiaAboutOrigin() const;

  /// 6x6 spatial inertia about the body origin, angular part first.
  Eigen::Matrix<double, 6, 6> Matrix() const;

  /// The inertia of this body and `other` lumped together, both expressed in this body's frame;
  /// `other` is first moved by X_BO (pose of other's frame in this frame).
  SpatialInertia Combined(const SpatialInertia& other_in_B) const;

  /// This inertia expressed in frame A, given X_AB (rotation and translation of B in A).
  SpatialInertia ExpressedIn(const Eigen::Matrix3d& R_AB, const Eigen::Vector3d& p_AB) const;

 private:
  double mass_;
  Eigen::Vector3d com_;
  Eigen::Matrix3d inertia_com_;
};

/// skew(a) b = a x b.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

}  // namespace wbc
