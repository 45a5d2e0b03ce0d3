#pragma once
// The configuration manifold R^3 x S^3 x R^n of the floating-base robot: integration of a
// velocity and the difference of two configurations. The base moves on SE(3) with its body
// twist held constant over the step (the exponential map; Murray, Li and Sastry 1994, eq. 2.36,
// Lynch and Park 2017, Prop. 3.25 for its inverse), so that
//   Integrate(q, Difference(q, q2), 1) = q2   and   d/dt X_WB = X_WB [V_B]  exactly.

#include <Eigen/Core>

#include "wbc/model.h"

namespace wbc {

/// q_out = q (+) v dt.
/// \param q configuration (dim nq), quaternion x y z w
/// \param v velocity (dim nv), base twist in the base frame, angular first
/// \param dt [s]
/// \param q_out (dim nq) may alias q; its quaternion is normalised
void Integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out) noexcept;

/// v_out = q2 (-) q1: the constant velocity that moves q1 to q2 in unit time (dim nv); the base
/// part is the SE(3) logarithm of X_WB1^-1 X_WB2 (angle up to pi).
void Difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q1,
                const Eigen::Ref<const Eigen::VectorXd>& q2,
                Eigen::Ref<Eigen::VectorXd> v_out) noexcept;

}  // namespace wbc
