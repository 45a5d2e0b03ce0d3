#pragma once
// Recursive Newton-Euler inverse dynamics of the floating-base tree (Featherstone, RBDA 2008,
// Table 5.1; gravity as a fictitious base acceleration, sec. 5.3), and forward dynamics by
// qdd = inv(M) (tau - C - G) with the CRBA (RBDA sec. 6.1).
//
// Generalized forces are dual to v: the first six are the base wrench [moment; force] in base
// coordinates about the base origin, then the joint torques [N m] or forces [N].

#include <Eigen/Core>

#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbc {

/// tau = ID(q, v, vd) = M(q) vd + C(q, v) + G(q) into ws->tau (dim nv). Updates the parent
/// placements ws->X_PB for q (not X_WB); uses its own velocity and acceleration arrays.
const Eigen::VectorXd& Rnea(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& v,
                            const Eigen::Ref<const Eigen::VectorXd>& vd, Workspace* ws) noexcept;

/// C(q, v) + G(q) into ws->nle, from the kinematics already in the workspace
/// (ForwardKinematics(q, v)): reuses ws->V and ws->A_bias, one backward pass.
const Eigen::VectorXd& NonlinearEffectsAtKinematics(const Model& model, Workspace* ws) noexcept;

/// ForwardKinematics(q, v) then NonlinearEffectsAtKinematics.
const Eigen::VectorXd& NonlinearEffects(const Model& model,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& v,
                                        Workspace* ws) noexcept;

/// G(q) into ws->g at the placements already in the workspace.
const Eigen::VectorXd& GravityAtPlacements(const Model& model, Workspace* ws) noexcept;

/// ForwardKinematics(q) then GravityAtPlacements.
const Eigen::VectorXd& Gravity(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                               Workspace* ws) noexcept;

/// Forward dynamics vd = inv(M) (tau - C - G) into ws->vd: runs ForwardKinematics(q, v), the
/// CRBA, the nonlinear effects and the Cholesky factorisation (all left in the workspace).
/// \param tau generalized forces (dim nv; the first six act on the base, zero if unactuated)
/// \return ws->vd; all NaN if M is not positive definite.
const Eigen::VectorXd& ForwardDynamics(const Model& model,
                                       const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& v,
                                       const Eigen::Ref<const Eigen::VectorXd>& tau,
                                       Workspace* ws) noexcept;

}  // namespace wbc
