#pragma once
// Rolling wheel contacts on the plane of a ground normal n (Belhadj et al., eq. (6)-(8); world z:
// flat ground, as the paper; the controller passes its estimate, docs/controller.md, "Terrain
// under the wheels"; docs/dynamics.md, "Rolling contact").
//
// The contact point P is the lowest point of the wheel rim: P = C + d, d = -r s, where C is the
// wheel centre (the wheel body's origin), r the radius, a the spin axis in world and
// s = (n - (n.a) a) / |n - (n.a) a| the unit vector of the wheel plane closest to the ground
// normal n (world z unless given). P is not fixed on the wheel: Jc is the Jacobian of the wheel's
// material point that currently sits at P, so that rolling without slip is Jc v = 0, and Jcd v is
// the time derivative of u(t) = Jc(q(t)) v(t) with P moving over the rim (NOT the material point's
// acceleration, which has the centripetal w x (w x d)):
//   u      = v_C + w x d
//   du/dt  = a_C + wd x d + w x dd/dt,   dd/dt = -r ds/dt (s turns with the axis, da/dt = w x a).
// For an upright wheel (a orthogonal to n) dd/dt is along a and w x dd/dt is the only term the
// paper's eq. (8) keeps beyond the centre's acceleration.

#include <Eigen/Core>

#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

// Every function takes the ground normal n_W (unit, world; default z: flat ground), so that a
// slope estimate can replace it; n is taken constant in time (a plane).

/// The wheel contact point P in world [m] (placements needed).
Eigen::Vector3d WheelContactPoint(const Model& model, const Workspace& ws, int wheel_body,
                                  double radius,
                                  const Eigen::Vector3d& n_W = Eigen::Vector3d::UnitZ()) noexcept;

/// 3 x nv contact Jacobian Jc (world coordinates) of the wheel `wheel_body` with radius `radius`
/// [m]; the spin axis is the wheel joint's axis. Placements needed.
void WheelContactJacobian(const Model& model, const Workspace& ws, int wheel_body, double radius,
                          Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> Jc,
                          const Eigen::Vector3d& n_W = Eigen::Vector3d::UnitZ()) noexcept;

/// Jcd v (world, m/s^2) for WheelContactJacobian at vd = 0. ForwardKinematics(q, v) needed.
Eigen::Vector3d WheelContactJdotV(const Model& model, const Workspace& ws, int wheel_body,
                                  double radius,
                                  const Eigen::Vector3d& n_W = Eigen::Vector3d::UnitZ()) noexcept;

}  // namespace wbc
