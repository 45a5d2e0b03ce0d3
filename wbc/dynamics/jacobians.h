#pragma once
// Body, frame and point Jacobians and their velocity-product terms Jd*v, assembled from the
// world joint subspaces of ForwardKinematics (RBDA sec. 4.2 and 3.5; Pinocchio's
// computeJointJacobians / getFrameJacobian). Jd is never formed: Jd*v is the frame's
// acceleration at vd = 0 (from ws->A_bias), converted to the chosen frame.
//
// All functions need ForwardKinematics(model, q, v, ws) (the Jd*v ones use v; the Jacobians
// only the placements).

#include <Eigen/Core>

#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

/// How the 6-D velocity [w; v] of a frame F on body B is expressed.
enum class JacobianFrame : std::uint8_t {
  kWorld,  ///< Featherstone's spatial velocity in world coordinates (v of the body point at the
           ///< world origin)
  kBody,   ///< [w_WF_F; v_WFo_F], the twist in F's own coordinates
  kMixed,  ///< [w_WF_W; v_WFo_W], F's origin velocity and the angular velocity in world axes
};

/// 6 x nv Jacobian of frame F (pose X_BF on body `body`): J v is F's velocity in `frame`.
/// Columns outside the body's path to the root are zero.
void FrameJacobian(const Model& model, const Workspace& ws, int body, const RigidTransform& X_BF,
                   JacobianFrame frame, Eigen::Ref<Matrix6Xd> J) noexcept;

/// d/dt (J(q) v) at vd = 0 for FrameJacobian's J, the same frame convention. For kMixed the
/// linear part is the classical acceleration of F's origin in world [m/s^2].
Vector6d FrameJdotV(const Model& model, const Workspace& ws, int body, const RigidTransform& X_BF,
                    JacobianFrame frame) noexcept;

/// 3 x nv translational Jacobian of the point Q fixed on `body` (p_BQ in body coordinates):
/// J v = v_WQ_W, its velocity in world [m/s].
void PointJacobian(const Model& model, const Workspace& ws, int body, const Eigen::Vector3d& p_BQ,
                   Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> J) noexcept;

/// d/dt (J v) at vd = 0 for PointJacobian: the classical acceleration of Q in world.
Eigen::Vector3d PointJdotV(const Model& model, const Workspace& ws, int body,
                           const Eigen::Vector3d& p_BQ) noexcept;

/// Pose of a model frame (Model::frames()) in world, from the placements in the workspace.
RigidTransform FramePose(const Model& model, const Workspace& ws, int frame_index) noexcept;

}  // namespace wbc
