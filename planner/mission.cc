#include "planner/mission.h"

#include <algorithm>
#include <string>

#include "wbc/controller/tasks.h"
#include "wbc/errors.h"

namespace wbcd::planner {
namespace {

constexpr double kDiffStepS = 1e-3;  // central differences of the plan [s]

}  // namespace

Mission::Mission(const wbc::Model& model, const Path& path, const MissionStart& start,
                 std::unique_ptr<EndEffectorPlan> plan)
    : model_(model),
      path_(path),
      start_(start),
      plan_(std::move(plan)),
      ik_(model, start.end_effector_frame) {
  if (plan_ == nullptr) throw wbc::ConfigError("mission: no end-effector plan");
  if (start_.posture.size() != model.num_joints()) {
    throw wbc::ConfigError("mission: the nominal posture must have one entry per joint");
  }
  if (!(start_.wheel_radius_m > 0.0)) throw wbc::ConfigError("mission: wheel radius must be > 0");
  q_arm_.resize(ik_.num_arm_joints());
  for (int k = 0; k < ik_.num_arm_joints(); ++k) q_arm_(k) = start_.posture(ik_.joint_index(k));
}

Pose Mission::TargetInBase(double t) const {
  const Pose X_WE = plan_->At(t);
  const Pose X_WB = PlannedBase(t);
  const Eigen::Quaterniond R_BW = X_WB.R.conjugate();
  return Pose{R_BW * (X_WE.p - X_WB.p), R_BW * X_WE.R};
}

void Mission::Reference(double t, wbc::ControllerReference* ref) noexcept {
  const DriveProfile& d = path_.drive;
  const Eigen::Vector3d dx(d.x(t), 0.0, 0.0), dv(d.v(t), 0.0, 0.0), da(d.a(t), 0.0, 0.0);
  ref->p_WG = start_.p_WG0 + dx;
  ref->v_WG = dv;
  ref->a_WG = da;
  ref->w_G.setZero();
  ref->R_WB = base_R_;
  ref->w_WB_W.setZero();
  const double r = start_.wheel_radius_m;
  ref->q_wheel = start_.q_wheel0 + Eigen::Vector4d::Constant(d.x(t) / r);
  ref->qd_wheel.setConstant(d.v(t) / r);
  ref->qdd_wheel.setConstant(d.a(t) / r);

  // End effector: pose and its central differences (world; angular terms in world axes).
  const Pose before = plan_->At(t - kDiffStepS), now = plan_->At(t),
             after = plan_->At(t + kDiffStepS);
  const double h = kDiffStepS;
  ref->p_WE = now.p;
  ref->v_WE = (after.p - before.p) / (2.0 * h);
  ref->a_WE = (after.p - 2.0 * now.p + before.p) / (h * h);
  ref->R_WE = now.R;
  const Eigen::Matrix3d R0 = before.R.toRotationMatrix(), R1 = now.R.toRotationMatrix(),
                        R2 = after.R.toRotationMatrix();
  ref->w_WE = wbc::RotationError(R2, R0) / (2.0 * h);
  ref->dw_WE = (wbc::RotationError(R2, R1) - wbc::RotationError(R1, R0)) / (h * h);

  const HandForceCommand force = plan_->ForceAt(t);
  ref->hand_force_mode = force.mode;
  ref->hand_force_axis_W = force.axis_W;
  ref->hand_force_n = force.force_n;

  // Posture: the nominal one with the arm where the IK puts it for this target.
  ref->posture = start_.posture;
  last_ik_ = ik_.Solve(TargetInBase(t), q_arm_);
  for (int k = 0; k < ik_.num_arm_joints(); ++k) ref->posture(ik_.joint_index(k)) = q_arm_(k);
}

ReachCheck Mission::SampleReach(double duration_s, double step_s, double position_tol_m,
                                double rotation_tol_rad) {
  ReachCheck check;
  const Eigen::VectorXd saved = q_arm_;
  for (double t = 0.0; t <= duration_s + 1e-9; t += step_s) {
    const ArmIkResult r = ik_.Solve(TargetInBase(t), q_arm_);
    if (r.position_error_m > check.worst_position_error_m ||
        r.rotation_error_rad > check.worst_rotation_error_rad) {
      check.worst_time_s = t;
    }
    check.worst_position_error_m = std::max(check.worst_position_error_m, r.position_error_m);
    check.worst_rotation_error_rad = std::max(check.worst_rotation_error_rad, r.rotation_error_rad);
    if (!check.failed &&
        (r.position_error_m > position_tol_m || r.rotation_error_rad > rotation_tol_rad)) {
      check.failed = true;
      check.first_failure_time_s = t;
      check.first_position_error_m = r.position_error_m;
      check.first_rotation_error_rad = r.rotation_error_rad;
    }
  }
  q_arm_ = saved;
  return check;
}

void Mission::CheckReach(double duration_s, double position_tol_m, double rotation_tol_rad) {
  const ReachCheck c = SampleReach(duration_s, 0.01, position_tol_m, rotation_tol_rad);
  if (!c.failed) return;
  const auto phase = [&](double t) {
    return std::string(plan_->PhaseNames()[static_cast<std::size_t>(plan_->PhaseAt(t))]);
  };
  throw wbc::ConfigError(
      "mission: the arm cannot reach the end-effector target from t = " +
      std::to_string(c.first_failure_time_s) + " s (phase " + phase(c.first_failure_time_s) +
      "): IK residual " + std::to_string(c.first_position_error_m) + " m, " +
      std::to_string(c.first_rotation_error_rad) + " rad (tolerances " +
      std::to_string(position_tol_m) + " m, " + std::to_string(rotation_tol_rad) +
      " rad); the worst at t = " + std::to_string(c.worst_time_s) + " s (phase " +
      phase(c.worst_time_s) + "): " + std::to_string(c.worst_position_error_m) + " m, " +
      std::to_string(c.worst_rotation_error_rad) + " rad");
}

}  // namespace wbcd::planner
