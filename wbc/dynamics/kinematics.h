#pragma once
// Forward kinematics of the floating-base tree (RBDA ch. 4 and Table 5.1, forward pass):
// body placements, spatial velocities and velocity-product (bias) accelerations, and the joint
// motion subspaces in world coordinates that every Jacobian is assembled from.

#include <Eigen/Core>

#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

/// Pose X_PB of body B in its parent for joint coordinate `q` (rad or m); X_PJ * X_J(q).
RigidTransform JointPlacement(const Body& body, double q) noexcept;

/// Parent placements only: ws->X_PB for every body (for the base, X_WB). This is all the CRBA
/// and the RNEA need; ws->X_WB and ws->S_W are NOT updated.
void UpdateParentPlacements(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            Workspace* ws) noexcept;

/// Body placements only: ws->X_PB, ws->X_WB and the world joint subspaces ws->S_W.
/// \param q configuration (dim model.nq): [p_WB; quaternion x y z w (normalised here); joints].
void ForwardKinematics(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       Workspace* ws) noexcept;

/// Placements, velocities ws->V (body coordinates) and bias accelerations ws->A_bias (the
/// spatial accelerations for vd = 0 and no gravity, body coordinates; RBDA eq. 5.7 with
/// c_i = v_i x S_i qd_i).
/// \param v generalized velocity (dim model.nv): [w_WB_B; v_WBo_B; joint rates].
void ForwardKinematics(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& v, Workspace* ws) noexcept;

/// Pose of the base in world from q (quaternion normalised).
RigidTransform BasePose(const Eigen::Ref<const Eigen::VectorXd>& q) noexcept;

}  // namespace wbc
