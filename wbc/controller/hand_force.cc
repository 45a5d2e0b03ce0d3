#include "wbc/controller/hand_force.h"

#include <algorithm>

#include "wbc/controller/tasks.h"
#include "wbc/dynamics/jacobians.h"

namespace wbc {

HandForce::HandForce(const Model& model, int frame, const HandForceParams& params,
                     const HandLoadParams& load, double dt)
    : p_(params), J6_(6, model.nv()), load_(load, dt) {
  const Frame& f = model.frames().at(static_cast<std::size_t>(frame));
  body_ = f.body;
  X_BF_ = f.X_BF;
  alpha_ = dt / (std::max(params.filter_time_s, 0.0) + dt);
  dt_ = dt;
  tau_ext_.setZero(model.nv());
  limit_distance_ = load.learn_min_limit_distance_rad;
  for (int b = body_; b > 0; b = model.bodies()[static_cast<std::size_t>(b)].parent) {
    const Body& body = model.bodies()[static_cast<std::size_t>(b)];
    if (body.joint_type != JointType::kRevolute || num_chain_ == kMaxChainJoints) continue;
    chain_[static_cast<std::size_t>(num_chain_++)] = {body.q_index, body.limits.lower,
                                                      body.limits.upper};
  }
}

bool HandForce::Settled(const ControllerState& state,
                        const ControllerReference& reference) const noexcept {
  // Mixed frame: angular rows first, world axes (J6_ of this tick).
  const Eigen::Matrix<double, 6, 1> V = J6_ * state.v;
  return (V.head<3>() - reference.w_WE).norm() <= kLoadLearnMaxRateError &&
         (V.tail<3>() - reference.v_WE).norm() <= kLoadLearnMaxSpeedError;
}

bool HandForce::NearJointLimit(const Eigen::VectorXd& q) const noexcept {
  for (int k = 0; k < num_chain_; ++k) {
    const ChainJoint& j = chain_[static_cast<std::size_t>(k)];
    if (q(j.q_index) < j.lower + limit_distance_ || q(j.q_index) > j.upper - limit_distance_) {
      return true;
    }
  }
  return false;
}

void HandForce::Reset() noexcept {
  have_filter_ = false;
  F_filt_.setZero();
  integral_ = 0.0;
  load_.Reset();
}

void HandForce::Update(const Model& model, const Workspace& ws, const ControllerState& state,
                       const ControllerReference& reference) noexcept {
  // The filter runs in every mode, so that it is settled when a force row starts.
  if (state.hand_force_measured) {
    F_filt_ = have_filter_ ? F_filt_ + alpha_ * (state.hand_force_W - F_filt_) : state.hand_force_W;
    have_filter_ = true;
  } else {
    have_filter_ = false;
    F_filt_.setZero();
  }
  if (reference.hand_force_mode != HandForceMode::kRegulate) integral_ = 0.0;
  mode_ = reference.hand_force_mode;
  tau_ext_.setZero();
  f_m_ = 0.0;
  a_n_ = 0.0;
  kv_term_ = 0.0;
  n_.setZero();
  if (mode_ == HandForceMode::kNone && !load_.enabled()) return;
  FrameJacobian(model, ws, body_, X_BF_, JacobianFrame::kMixed, J6_);
  if (mode_ != HandForceMode::kNone) UpdateRow(state, reference);
  if (load_.enabled()) {
    // The task's errors (tasks.cc, EndEffectorTask). In contact the pose error is the contact's
    // (friction, a surface where the plan did not put it), near a joint's limit the limit's,
    // while the reference accelerates the dynamics' (the payload's inertia too), and while the
    // hand moves off its reference's velocity a transient's (an impact, a recovery), not a
    // load's: the estimate holds what it learned.
    const RigidTransform X_WF = ws.X_WB[static_cast<std::size_t>(body_)] * X_BF_;
    load_.Update(X_WF.rotation(), RotationError(reference.R_WE.toRotationMatrix(), X_WF.rotation()),
                 reference.p_WE - X_WF.translation(), n_,
                 f_m_ < kContactPushN && !NearJointLimit(state.q) &&
                     reference.a_WE.norm() <= kLoadLearnMaxAccel &&
                     reference.dw_WE.norm() <= kLoadLearnMaxAngularAccel &&
                     Settled(state, reference));
    tau_ext_.noalias() += J6_.bottomRows<3>().transpose() * load_.force();
    tau_ext_.noalias() += J6_.topRows<3>().transpose() * load_.moment();
  }
}

void HandForce::UpdateRow(const ControllerState& state,
                          const ControllerReference& reference) noexcept {
  n_ = reference.hand_force_axis_W.normalized();  // the validator checked |axis| ~ 1
  f_cmd_ = std::clamp(reference.hand_force_n, 0.0, p_.max_force_n);
  // Linear rows of the mixed frame: the origin's velocity, world axes.
  kv_term_ = p_.normal_damping * n_.dot(J6_.bottomRows<3>() * state.v);
  Eigen::Vector3d F_ff = Eigen::Vector3d::Zero();
  if (state.hand_force_measured) {
    f_m_ = -n_.dot(F_filt_);
    F_ff = F_filt_;
    const double norm = F_ff.norm();
    if (norm > p_.max_force_n) F_ff *= p_.max_force_n / norm;
    // The integral takes out what the model misses (the steady force error of the P row is
    // that miss over Lambda_n kf); kept within half the a_n bound, and only while regulating
    // a contact.
    const double e = f_cmd_ - f_m_;
    // Not before the contact: an integral wound up on the way to a wall farther than planned
    // would hit it at speed (docs/results.md, "Force-regulated hand contact").
    if (mode_ == HandForceMode::kRegulate && f_m_ >= kContactPushN) {
      const double bound = 0.5 * p_.max_normal_accel_m_s2;
      integral_ = std::clamp(integral_ + p_.force_integral_gain * e * dt_, -bound, bound);
    } else {
      // Contact lost: the integral's pull back (wound up by a push above the command, a base
      // shoved toward the wall) would carry the hand away from the surface it is to find again
      // (docs/controller.md, "Force-regulated hand contact"); its push share is kept.
      integral_ = std::max(integral_, 0.0);
    }
    // kLimit: the pull back beyond the bound (ShapeLinearDemand), no damping (the hand moves
    // with what it pushes, a door).
    a_n_ = mode_ == HandForceMode::kRegulate ? p_.force_gain * e + integral_ - kv_term_
                                             : p_.force_gain * e;
  } else if (mode_ == HandForceMode::kRegulate) {
    // No measurement: the commanded force is the model's, the row only damps (open loop).
    F_ff = -f_cmd_ * n_;
    a_n_ = -kv_term_;
  }
  a_n_ = std::clamp(a_n_, -p_.max_normal_accel_m_s2, p_.max_normal_accel_m_s2);
  // F_ff acts at the contact point E + rho n (rho = contact_offset_m): the force at E's origin and
  // its moment (rho n) x F_ff about it (mixed frame: angular rows first, world axes).
  const Eigen::Vector3d moment = (p_.contact_offset_m * n_).cross(F_ff);
  tau_ext_.noalias() = J6_.bottomRows<3>().transpose() * F_ff;
  tau_ext_.noalias() += J6_.topRows<3>().transpose() * moment;
}

Eigen::Vector3d HandForce::ShapeLinearDemand(const Eigen::Vector3d& a_pd) const noexcept {
  if (mode_ == HandForceMode::kNone) return a_pd;
  const double along = n_.dot(a_pd);
  double a_n = a_n_;
  if (mode_ == HandForceMode::kLimit) {
    // The impedance's push fades out over the last kLimitMarginFraction of the bound, and
    // beyond it the force row pulls back; a demand away from the contact always passes.
    a_n = along;
    if (along > 0.0) {
      const double margin = kLimitMarginFraction * f_cmd_;
      a_n = margin > 0.0 ? along * std::clamp((f_cmd_ - f_m_) / margin, 0.0, 1.0) : 0.0;
    }
    if (f_m_ > f_cmd_) a_n = std::min(a_n, a_n_);
  }
  return a_pd + (a_n - along) * n_;
}

}  // namespace wbc
