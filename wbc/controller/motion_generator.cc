#include "wbc/controller/motion_generator.h"

#include <cmath>

#include "wbc/dynamics/crba.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/dynamics/wheel_contact.h"
#include "wbc/errors.h"

namespace wbc {

const char* ToString(MotionStatus status) {
  switch (status) {
    case MotionStatus::kOk:
      return "ok";
    case MotionStatus::kNotRealizable:
      return "not_realizable";
    case MotionStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

MotionReference::MotionReference(const Model& model)
    : v(Eigen::VectorXd::Zero(model.nv())), vd(Eigen::VectorXd::Zero(model.nv())) {}

MotionGenerator::MotionGenerator(const Model& model, const MotionGeneratorParams& params)
    : model_(model),
      params_(params),
      ws_(model),
      quadruped_(model),
      Jc_wheel_(Eigen::Matrix3Xd::Zero(3, model.nv())),
      J_base_(Matrix6Xd::Zero(6, model.nv())),
      Jc_(ContactMatrix::Zero(kMotionGeneratorContactRows, model.nv())),
      E_(Matrix6Xd::Zero(6, model.nv())),
      zero_joint_accelerations_(Eigen::VectorXd::Zero(model.num_joints())),
      E_base_inv_E_wheels_(Eigen::Matrix<double, 6, kMotionGeneratorWheels>::Zero()),
      A_base_(Eigen::Matrix<double, kMotionGeneratorContactRows, 6>::Zero()),
      A_reduced_(ReducedMatrix::Zero()) {
  if (!(params.wheel_radius_m > 0.0) || !std::isfinite(params.wheel_radius_m)) {
    throw ConfigError("MotionGenerator: wheel_radius_m = " + std::to_string(params.wheel_radius_m) +
                      " (expected a positive radius [m])");
  }
  if (!(params.velocity_tolerance > 0.0) || !(params.acceleration_tolerance > 0.0)) {
    throw ConfigError("MotionGenerator: velocity_tolerance and acceleration_tolerance must be > 0");
  }
  for (int k = 0; k < kMotionGeneratorWheels; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const std::string& name = params.wheel_joints[kk];
    const int body = model.FindJoint(name);
    if (body < 1) {
      throw ConfigError("MotionGenerator: model '" + model.name() + "' has no wheel joint '" +
                        name + "'");
    }
    const JointType type = model.body(body).joint_type;
    if (type != JointType::kContinuous && type != JointType::kRevolute) {
      throw ConfigError("MotionGenerator: wheel joint '" + name + "' is " + ToString(type) +
                        " (expected continuous or revolute)");
    }
    wheel_bodies_[kk] = body;
    wheel_columns_[kk] = model.body(body).v_index;
  }
}

void MotionGenerator::Solve(const Vector6d& target, const Vector6d& e_bias,
                            const ContactVector& c_bias, Eigen::VectorXd* full) noexcept {
  // `full` holds the given leg and arm entries and zeros in the unknowns' slots, so E full and
  // Jc full are the given joints' contributions.
  Vector6d e = target - e_bias;
  e.noalias() -= E_ * (*full);
  ContactVector c = -c_bias;
  c.noalias() -= Jc_ * (*full);
  // E_base x_base + E_wheels x_w = e  =>  x_base = inv(E_base) e - inv(E_base) E_wheels x_w;
  // substituted into the rolling rows: A_reduced x_w ~ c - A_base inv(E_base) e.
  const Vector6d base0 = E_base_lu_.solve(e);
  c.noalias() -= A_base_ * base0;
  const Eigen::Vector4d wheels = qr_.solve(c);
  full->head<6>() = base0;
  full->head<6>().noalias() -= E_base_inv_E_wheels_ * wheels;
  for (int k = 0; k < kMotionGeneratorWheels; ++k) {
    (*full)(wheel_columns_[static_cast<std::size_t>(k)]) = wheels(k);
  }
}

MotionStatus MotionGenerator::Update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v,
                                     const MotionRequest& request, MotionReference* out) noexcept {
  return Update(q, v, zero_joint_accelerations_, request, out);
}

MotionStatus MotionGenerator::Update(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& v,
                                     const Eigen::Ref<const Eigen::VectorXd>& qdd_joints,
                                     const MotionRequest& request, MotionReference* out) noexcept {
  const int nv = model_.nv();
  const bool sizes_ok = q.size() == model_.nq() && v.size() == nv &&
                        qdd_joints.size() == model_.num_joints() && out->v.size() == nv &&
                        out->vd.size() == nv;
  const bool finite = sizes_ok && q.allFinite() && v.allFinite() && qdd_joints.allFinite() &&
                      request.v_com_W.allFinite() && request.a_com_W.allFinite() &&
                      request.w_base_W.allFinite() && request.wd_base_W.allFinite();
  if (!finite || !(q.segment<4>(3).norm() > 1e-9)) {
    out->status = MotionStatus::kInvalidInput;
    out->base_twist.setZero();
    out->base_acceleration.setZero();
    out->qd_wheels.setZero();
    out->qdd_wheels.setZero();
    if (out->v.size() == nv) out->v.setZero();
    if (out->vd.size() == nv) out->vd.setZero();
    out->contact_velocity_W.setZero();
    out->contact_acceleration_W.setZero();
    out->velocity_residual = 0.0;
    out->acceleration_residual = 0.0;
    out->h_G.setZero();
    out->rank = 0;
    return out->status;
  }
  const double r = params_.wheel_radius_m;

  // The given part of the velocity: leg and arm rates; the base and wheel slots are unknowns.
  out->v = v;
  out->v.head<6>().setZero();
  for (const int col : wheel_columns_) out->v(col) = 0.0;

  // Kinematics, Mquad (eq. 4) and the quadruped CoM Jacobian (eq. 3/5) at q. The Jacobians
  // depend on q only; the velocity used here is irrelevant to them.
  ForwardKinematics(model_, q, out->v, &ws_);
  CrbaAtPlacements(model_, &ws_);
  ComputeCentroidal(model_, ws_, BodySubset::kQuadruped, &quadruped_);

  // Rolling constraint rows, eq. (7a): Jc (12 x nv), world.
  for (int k = 0; k < kMotionGeneratorWheels; ++k) {
    WheelContactJacobian(model_, ws_, wheel_bodies_[static_cast<std::size_t>(k)], r, Jc_wheel_);
    Jc_.middleRows<3>(3 * k) = Jc_wheel_;
  }
  // Hard rows: the CoM velocity lG / m of eq. (5) in world, and the base angular velocity in
  // world axes (the angular rows of the base's kMixed Jacobian).
  FrameJacobian(model_, ws_, 0, RigidTransform::Identity(), JacobianFrame::kMixed, J_base_);
  E_.topRows<3>() = quadruped_.J_com_W;
  E_.bottomRows<3>() = J_base_.topRows<3>();

  // Reduced problem: eliminate the base twist through the hard rows (E_base is invertible:
  // block triangular with R_WB on the anti-diagonal), leaving 12 x 4 in the wheel rates.
  E_base_ = E_.leftCols<6>();
  E_base_lu_.compute(E_base_);
  Eigen::Matrix<double, 6, kMotionGeneratorWheels> E_wheels;
  Eigen::Matrix<double, kMotionGeneratorContactRows, kMotionGeneratorWheels> A_wheels;
  for (int k = 0; k < kMotionGeneratorWheels; ++k) {
    const int col = wheel_columns_[static_cast<std::size_t>(k)];
    E_wheels.col(k) = E_.col(col);
    A_wheels.col(k) = Jc_.col(col);
  }
  A_base_ = Jc_.leftCols<6>();
  E_base_inv_E_wheels_ = E_base_lu_.solve(E_wheels);
  A_reduced_ = A_wheels;
  A_reduced_.noalias() -= A_base_ * E_base_inv_E_wheels_;
  qr_.compute(A_reduced_);
  out->rank = static_cast<int>(qr_.rank());

  // Velocity level: eq. (7a) Jc v = 0 (least squares) with eq. (5) J_com v = v_com (hard) and
  // the base angular velocity (hard).
  Vector6d target;
  target << request.v_com_W, request.w_base_W;
  Solve(target, Vector6d::Zero(), ContactVector::Zero(), &out->v);
  out->contact_velocity_W.noalias() = Jc_ * out->v;

  // Acceleration level at the generated velocity: eq. (7b) Jc vd + Jcd v = 0 (least squares)
  // with d/dt (5), J_com vd + Jd_com v = a_com (hard), and the base angular acceleration (hard).
  ForwardKinematics(model_, q, out->v, &ws_);
  ComputeCentroidal(model_, ws_, BodySubset::kQuadruped, &quadruped_);
  ContactVector Jcd_v;
  for (int k = 0; k < kMotionGeneratorWheels; ++k) {
    Jcd_v.segment<3>(3 * k) =
        WheelContactJdotV(model_, ws_, wheel_bodies_[static_cast<std::size_t>(k)], r);
  }
  Vector6d e_bias;
  e_bias.head<3>() = quadruped_.a_WG_bias;
  e_bias.tail<3>() =
      FrameJdotV(model_, ws_, 0, RigidTransform::Identity(), JacobianFrame::kMixed).head<3>();
  out->vd.head<6>().setZero();
  out->vd.tail(model_.num_joints()) = qdd_joints;
  for (const int col : wheel_columns_) out->vd(col) = 0.0;
  target << request.a_com_W, request.wd_base_W;
  Solve(target, e_bias, Jcd_v, &out->vd);
  out->contact_acceleration_W = Jcd_v;
  out->contact_acceleration_W.noalias() += Jc_ * out->vd;

  out->base_twist = out->v.head<6>();
  out->base_acceleration = out->vd.head<6>();
  for (int k = 0; k < kMotionGeneratorWheels; ++k) {
    const int col = wheel_columns_[static_cast<std::size_t>(k)];
    out->qd_wheels(k) = out->v(col);
    out->qdd_wheels(k) = out->vd(col);
  }
  out->velocity_residual = out->contact_velocity_W.norm();
  out->acceleration_residual = out->contact_acceleration_W.norm();
  out->h_G = quadruped_.h_G;
  out->status = out->velocity_residual <= params_.velocity_tolerance &&
                        out->acceleration_residual <= params_.acceleration_tolerance
                    ? MotionStatus::kOk
                    : MotionStatus::kNotRealizable;
  return out->status;
}

}  // namespace wbc
