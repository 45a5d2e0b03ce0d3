#pragma once
// ArmIk: inverse kinematics of the manipulator for an end-effector pose in the base frame B,
// by damped least squares (Wampler 1986; Buss 2004) on the arm's joints only, clamped to the
// URDF position limits at every iteration. The planner uses it twice: to check at start-up that
// a mission's arm targets are reachable (a clear error naming the time otherwise), and to give
// the controller's posture task an arm posture consistent with the end-effector target (the
// paper generates the arm trajectory with KDL in the base frame, sec. 4).
//
// The legs and wheels do not move the arm's base, so the base sits at the origin of the IK's
// own configuration and only the arm entries change. Solve allocates nothing.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "planner/pose.h"
#include "wbc/dynamics/workspace.h"
#include "wbc/model.h"

namespace wbcd::planner {

struct ArmIkParams {
  int max_iterations = 50;
  double damping = 0.05;  ///< lambda of J' (J J' + lambda^2 I)^-1 [m or rad]
  double position_tolerance_m = 1e-5;
  double rotation_tolerance_rad = 1e-4;
  double max_step_rad = 0.2;  ///< largest joint change per iteration [rad]
};

struct ArmIkResult {
  bool converged = false;
  int iterations = 0;
  double position_error_m = 0.0;    ///< |p_target - p| at the end [m]
  double rotation_error_rad = 0.0;  ///< angle of R_target R' at the end [rad]
};

class ArmIk {
 public:
  /// The arm: the joints of model.arm_bodies(); the end effector: frame `ee_frame`.
  /// Throws wbc::ConfigError if the model has no arm or no such frame.
  ArmIk(const wbc::Model& model, const std::string& ee_frame, const ArmIkParams& params = {});

  /// Solves for X_BE = target starting from and writing `q_arm` (arm joints in model order, 6)
  /// [rad]. Every iterate stays inside the joint limits.
  ArmIkResult Solve(const Pose& target_B, Eigen::Ref<Eigen::VectorXd> q_arm) noexcept;

  /// End-effector pose in the base frame for the arm joints q_arm [rad].
  Pose Forward(const Eigen::Ref<const Eigen::VectorXd>& q_arm) noexcept;

  int num_arm_joints() const { return static_cast<int>(arm_joints_.size()); }
  /// Index of arm joint k among the actuated joints (velocity order minus the base).
  int joint_index(int k) const { return arm_joints_[static_cast<std::size_t>(k)]; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

 private:
  const wbc::Model& model_;
  ArmIkParams params_;
  int frame_ = -1;
  std::vector<int> arm_joints_;  // joint indices (v_index - 6)
  Eigen::VectorXd lower_, upper_;
  Eigen::VectorXd q_;  // nq, base at the origin
  wbc::Workspace ws_;
  wbc::Matrix6Xd J_;                                // 6 x nv
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_arm_;  // 6 x n_arm
  Eigen::Matrix<double, 6, 6> JJt_;
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt_;  // fixed size: no heap
  Eigen::VectorXd dq_;                           // n_arm
};

}  // namespace wbcd::planner
