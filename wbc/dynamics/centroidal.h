#pragma once
// Centre of mass and centroidal quantities of a body subset: the quadruped (base, legs, wheels;
// the paper's bodies 1..17) or the whole robot. Belhadj et al., eq. (3) and (5):
//   IG = XG' (U Mquad U') XG,   JG = inv(IG) XG' U Mquad,   hG = [kG; lG] = XG' U Mquad v,
// with G the frame at the subset's CoM whose axes are parallel to the base frame, XG = B_X_G
// (RBDA eq. 2.24) and U = [I_6 0]. JG's linear rows give the CoM velocity in base axes and its
// angular rows the "average angular velocity" inv(I_G) kG (Orin and Goswami 2008).
// JGdot_v = d/dt (JG(q) v) at vd = 0, derived from the subset's momentum rate (docs/dynamics.md).

#include <Eigen/Core>

#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

enum class BodySubset : std::uint8_t {
  kQuadruped,   ///< Model::quadruped_bodies(): the Mquad set of eq. (4)
  kWholeRobot,  ///< every body
};

/// Centroidal quantities of one subset, sized once (allocation-free updates).
struct Centroidal {
  explicit Centroidal(const Model& model);

  double mass = 0.0;                                    ///< [kg]
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();       ///< CoM in world [m]
  Eigen::Vector3d v_WG = Eigen::Vector3d::Zero();       ///< CoM velocity in world [m/s]
  Eigen::Vector3d a_WG_bias = Eigen::Vector3d::Zero();  ///< CoM acceleration at vd = 0 [m/s^2]
  Matrix6d I_G = Matrix6d::Zero();                   ///< IG: inertia at the CoM, G axes = base axes
  Matrix6Xd J_G;                                     ///< JG (6 x nv)
  Vector6d h_G = Vector6d::Zero();                   ///< hG = [kG; lG] in G [N m s; N s]
  Vector6d JGdot_v = Vector6d::Zero();               ///< d/dt (JG v) at vd = 0
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_com_W;  ///< CoM Jacobian in world (3 x nv)
};

/// Subset CoM in world [m] at the placements in the workspace.
Eigen::Vector3d CenterOfMassAtPlacements(const Model& model, const Workspace& ws,
                                         BodySubset subset) noexcept;

/// CoM of `subset` in world [m] for the configuration q (dim nq): runs ForwardKinematics(q).
/// This is the cheap call for `wbcd-model info`.
Eigen::Vector3d ComputeCenterOfMass(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    BodySubset subset, Workspace* ws) noexcept;

/// Everything of Centroidal for `subset`. Needs ForwardKinematics(q, v) and CrbaAtPlacements
/// (it reads U Mquad or U M from the workspace).
void ComputeCentroidal(const Model& model, const Workspace& ws, BodySubset subset,
                       Centroidal* out) noexcept;

}  // namespace wbc
