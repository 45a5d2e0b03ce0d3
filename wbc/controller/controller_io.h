#pragma once
// What the controller reads and writes each tick. All vectors are sized at Configure; Update
// writes into them without resizing. Frames: W world (z up), B base, G quadruped CoM frame,
// E end-effector frame (monogram notation, wbc/README.md).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "common/robot_layout.h"
#include "wbc/qp/qp_problem.h"

namespace wbc {

using wbcd::common::kNumWheels;  // LF RF LH RH (common/robot_layout.h)

/// The estimated state of the robot.
struct ControllerState {
  Eigen::VectorXd q;  ///< configuration (nq): [p_WB; quaternion x y z w; joints] [m, -, rad]
  Eigen::VectorXd v;  ///< velocity (nv): [w_WB_B; v_WBo_B; joint rates] [rad/s, m/s, rad/s]
  std::array<bool, kNumWheels> wheel_in_contact = {true, true, true, true};  ///< LF RF LH RH
  Eigen::Vector3d ground_normal_W = Eigen::Vector3d::UnitZ();  ///< unit normal of the ground
  /// The force the environment applies on the hand at the end-effector frame's origin, world
  /// axes [N]: a wrist force sensor's (in simulation the contact's). Read only if
  /// hand_force_measured (docs/controller.md, "Force-regulated hand contact").
  Eigen::Vector3d hand_force_W = Eigen::Vector3d::Zero();
  bool hand_force_measured = false;
};

/// What the hand's force row does (hand_force.h).
enum class HandForceMode : std::uint8_t {
  kNone = 0,  ///< motion control in every direction (eq. 29)
  kRegulate,  ///< the push along the axis is held at hand_force_n; motion in the others
  kLimit,     ///< motion in every direction, the push along the axis at most hand_force_n
};

/// What the planner asks for. Everything in world coordinates unless stated.
struct ControllerReference {
  // Quadruped CoM (eq. 26) [m, m/s, m/s^2].
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WG = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_WG = Eigen::Vector3d::Zero();
  /// The com task's angular-rate reference, G (= base) axes [rad/s]: the base's angular
  /// velocity, or with `angular: momentum` the quadruped's average angular velocity (tasks.h).
  Eigen::Vector3d w_G = Eigen::Vector3d::Zero();
  // Base orientation (eq. 30) [-, rad/s].
  Eigen::Quaterniond R_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_WB_W = Eigen::Vector3d::Zero();
  // Wheels, LF RF LH RH (eq. 27) [rad, rad/s, rad/s^2].
  Eigen::Vector4d q_wheel = Eigen::Vector4d::Zero();
  Eigen::Vector4d qd_wheel = Eigen::Vector4d::Zero();
  Eigen::Vector4d qdd_wheel = Eigen::Vector4d::Zero();
  // End effector (eq. 29) [m, m/s, m/s^2; -, rad/s, rad/s^2].
  Eigen::Vector3d p_WE = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WE = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_WE = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R_WE = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_WE = Eigen::Vector3d::Zero();
  Eigen::Vector3d dw_WE = Eigen::Vector3d::Zero();
  /// Wheel-centre x positions relative to the base, base frame (eq. 31) [m].
  Eigen::Vector4d suspension_x_B = Eigen::Vector4d::Zero();
  /// Hand contact force (hand_force.h): the mode, the unit direction the hand pushes along
  /// (the contact's inward normal, world axes; unit within 0.1 when the mode is not kNone) and
  /// the force [N], in [0, controller.hand_force.max_force_n].
  HandForceMode hand_force_mode = HandForceMode::kNone;
  Eigen::Vector3d hand_force_axis_W = Eigen::Vector3d::Zero();
  double hand_force_n = 0.0;
  /// Joint posture (na) [rad], for the lowest-priority posture task.
  Eigen::VectorXd posture;
};

/// Why Update produced the torque it did.
enum class ControllerStatus : std::uint8_t {
  kOk = 0,         ///< the QP solved; tau is its torque
  kInvalidInput,   ///< NaN or out-of-range state or reference: tau is the safe damping torque
  kDynamicsError,  ///< M not positive definite or dependent contacts: fallback torque
  kQpFailed,       ///< the QP did not solve: last good torque decayed towards damping
};

const char* ToString(ControllerStatus status);

/// Time spent per stage of one Update [s] (zero when no clock is given).
struct StageTimes {
  double dynamics = 0.0;
  double projections = 0.0;
  double cost = 0.0;
  double qp = 0.0;
  double total = 0.0;
};

struct ControllerOutput {
  ControllerStatus status = ControllerStatus::kInvalidInput;
  Eigen::VectorXd tau;            ///< torque to send (na), clamped to the limits [N m]
  Eigen::VectorXd tau_qp;         ///< the QP's feed-forward torque (na)
  Eigen::VectorXd contact_force;  ///< predicted Fc (3 per wheel, world, zero if not in contact)
  Eigen::VectorXd task_error;     ///< xdd* - predicted xdd per stacked task row
  qp::QpStatus qp_status = qp::QpStatus::kInvalidInput;
  qp::QpInputError qp_input_error = qp::QpInputError::kNone;  ///< why, if kInvalidInput
  int qp_iterations = 0;
  int qp_active_constraints = 0;
  int consecutive_failures = 0;
  StageTimes times;
};

}  // namespace wbc
