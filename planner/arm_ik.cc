#include "planner/arm_ik.h"

#include <algorithm>

#include "wbc/controller/tasks.h"
#include "wbc/dynamics/jacobians.h"
#include "wbc/dynamics/kinematics.h"
#include "wbc/errors.h"

namespace wbcd::planner {

ArmIk::ArmIk(const wbc::Model& model, const std::string& ee_frame, const ArmIkParams& params)
    : model_(model),
      params_(params),
      q_(model.NeutralConfiguration()),
      ws_(model),
      J_(6, model.nv()) {
  frame_ = model.FindFrame(ee_frame);
  if (frame_ < 0) throw wbc::ConfigError("arm IK: the model has no frame " + ee_frame);
  for (int b : model.arm_bodies()) arm_joints_.push_back(model.body(b).v_index - wbc::kBaseNv);
  if (arm_joints_.empty()) throw wbc::ConfigError("arm IK: the model has no arm joints");
  const int n = num_arm_joints();
  const Eigen::VectorXd lo = model.JointLowerLimits(), hi = model.JointUpperLimits();
  lower_.resize(n);
  upper_.resize(n);
  for (int k = 0; k < n; ++k) {
    lower_(k) = lo(joint_index(k));
    upper_(k) = hi(joint_index(k));
  }
  J_arm_.resize(6, n);
  dq_.resize(n);
}

Pose ArmIk::Forward(const Eigen::Ref<const Eigen::VectorXd>& q_arm) noexcept {
  for (int k = 0; k < num_arm_joints(); ++k) q_(wbc::kBaseNq + joint_index(k)) = q_arm(k);
  wbc::ForwardKinematics(model_, q_, &ws_);
  const wbc::RigidTransform X = wbc::FramePose(model_, ws_, frame_);
  return Pose{X.translation(), Eigen::Quaterniond(X.rotation())};
}

ArmIkResult ArmIk::Solve(const Pose& target, Eigen::Ref<Eigen::VectorXd> q_arm) noexcept {
  ArmIkResult result;
  const wbc::Frame& frame = model_.frames()[static_cast<std::size_t>(frame_)];
  const Eigen::Matrix3d R_target = target.R.toRotationMatrix();
  Eigen::Matrix<double, 6, 1> e;
  for (int it = 0;; ++it) {
    const Pose now = Forward(q_arm);
    // Mixed-frame error [rotation vector; position] in base axes, the rows of the kMixed
    // Jacobian (the base is the IK's world).
    e.head<3>() = wbc::RotationError(R_target, now.R.toRotationMatrix());
    e.tail<3>() = target.p - now.p;
    result.iterations = it;
    result.position_error_m = e.tail<3>().norm();
    result.rotation_error_rad = e.head<3>().norm();
    result.converged = result.position_error_m < params_.position_tolerance_m &&
                       result.rotation_error_rad < params_.rotation_tolerance_rad;
    if (result.converged || it >= params_.max_iterations) return result;

    wbc::FrameJacobian(model_, ws_, frame.body, frame.X_BF, wbc::JacobianFrame::kMixed, J_);
    for (int k = 0; k < num_arm_joints(); ++k) J_arm_.col(k) = J_.col(6 + joint_index(k));
    // Joints at a limit whose step would push through it are taken out of the Jacobian and the
    // step is solved again without them (the clamping loop of Baerlocher and Boulic 2004):
    // clamping after the step instead stalls DLS at the limit short of the best reachable pose.
    for (int pass = 0; pass <= num_arm_joints(); ++pass) {
      JJt_.noalias() = J_arm_ * J_arm_.transpose();
      JJt_.diagonal().array() += params_.damping * params_.damping;
      llt_.compute(JJt_);
      dq_.noalias() = J_arm_.transpose() * llt_.solve(e);
      bool clamped = false;
      for (int k = 0; k < num_arm_joints(); ++k) {
        const bool at_lower = q_arm(k) <= lower_(k) && dq_(k) < 0.0;
        const bool at_upper = q_arm(k) >= upper_(k) && dq_(k) > 0.0;
        if ((at_lower || at_upper) && J_arm_.col(k).squaredNorm() > 0.0) {
          J_arm_.col(k).setZero();
          clamped = true;
        }
      }
      if (!clamped) break;
    }
    const double largest = dq_.cwiseAbs().maxCoeff();
    if (largest > params_.max_step_rad) dq_ *= params_.max_step_rad / largest;
    q_arm = (q_arm + dq_).cwiseMax(lower_).cwiseMin(upper_);
  }
}

}  // namespace wbcd::planner
