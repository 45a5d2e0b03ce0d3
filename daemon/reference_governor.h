#pragma once
// ReferenceGovernor: the RT thread's last word on the reference (docs/daemon.md, "Reference
// governor"). The validator (LCM thread) only knows the message; the governor knows the robot.
// Every ACTIVE tick, before the controller, it limits the reference in use relative to the
// measured state, so that no reference the validator lets through can demand more than the
// robot can follow: the CoM near the measured CoM and inside a height band, speeds and
// accelerations bounded and slew-limited, the base level within a tilt, the hand near where it
// is, inside the arm's reach, the arm posture inside the joint limits, the suspension near its
// value at ENABLE, the hand's regulated push growing and its force axis turning at bounded
// rates. A reference inside every limit passes unchanged (bit for bit): the nominal missions do
// not see the governor.
// Tick-side: noexcept, allocation-free after construction.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "daemon/config/governor_limits.h"
#include "wbc/controller/controller_io.h"

namespace wbcd {

/// The measured robot the governor compares with: world frame W [m, rad/s].
struct GovernorMeasurement {
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();            ///< quadruped CoM
  Eigen::Quaterniond R_WB = Eigen::Quaterniond::Identity();  ///< base orientation
  Eigen::Vector3d p_WE = Eigen::Vector3d::Zero();            ///< hand position
  Eigen::Quaterniond R_WE = Eigen::Quaterniond::Identity();  ///< hand orientation
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();      ///< arm root joint origin (reach centre)
  Eigen::Vector4d q_wheel = Eigen::Vector4d::Zero();   ///< wheel angles [rad]
  Eigen::Vector4d qd_wheel = Eigen::Vector4d::Zero();  ///< wheel rates [rad/s]
  /// The rate each wheel would have rolling without slip at its hub's measured velocity
  /// [rad/s]: the rate reference is kept near it, so that no reference asks a wheel to skid.
  Eigen::Vector4d qd_wheel_rolling = Eigen::Vector4d::Zero();
  Eigen::Vector3d v_WG = Eigen::Vector3d::Zero();  ///< CoM velocity [m/s] (slew start)
  double ground_z = 0.0;                           ///< mean height of the wheels' lowest points [m]
  Eigen::Vector2d p_W_hubs = Eigen::Vector2d::Zero();  ///< the wheel hubs' mean position, x y [m]
  Eigen::Vector3d w_WB = Eigen::Vector3d::Zero();      ///< base angular velocity, W [rad/s]
  /// Base angular velocity in G (= base) axes, the frame of the reference's w_G [rad/s].
  Eigen::Vector3d w_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WE = Eigen::Vector3d::Zero();  ///< hand velocity, W [m/s]
  Eigen::Vector3d w_WE = Eigen::Vector3d::Zero();  ///< hand angular velocity, W [rad/s]
};

/// The PD gains of the tasks whose demand the governor bounds (config controller.tasks: the
/// com, wheels and end_effector tasks; rows [angular; linear]). A task not in the stack has
/// zero gains: its demand is its feed-forward only.
struct GovernorGains {
  Eigen::Vector3d com_kp_angular = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_kd_angular = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_kp_linear = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_kd_linear = Eigen::Vector3d::Zero();
  double wheel_kp = 0.0;
  double wheel_kd = 0.0;
  Eigen::Vector3d ee_kp_angular = Eigen::Vector3d::Zero();
  Eigen::Vector3d ee_kd_angular = Eigen::Vector3d::Zero();
  Eigen::Vector3d ee_kp_linear = Eigen::Vector3d::Zero();
  Eigen::Vector3d ee_kd_linear = Eigen::Vector3d::Zero();
};

class ReferenceGovernor {
 public:
  /// \param posture_lower, posture_upper  joint position limits, velocity order [rad]
  /// \param wheel_radius_m  rolling radius: the wheel-rate limits are the CoM's / r [m]
  /// \param arm_offset  index of the first arm joint in the posture vector
  /// \param period_s  control period: the slew limits' time step [s]
  /// \param gains  the tasks' gains (demand limits)
  ReferenceGovernor(const GovernorLimits& limits, const GovernorGains& gains,
                    const Eigen::VectorXd& posture_lower, const Eigen::VectorXd& posture_upper,
                    double wheel_radius_m, int arm_offset, double period_s);

  /// A new control phase: the slew limits start from the measured rates and the suspension's
  /// reference point is the current reference's.
  void Reset(const GovernorMeasurement& m, const wbc::ControllerReference& ref) noexcept;
  /// Limits `*ref` in place against `m`. Returns true if anything was changed.
  bool Apply(const GovernorMeasurement& m, wbc::ControllerReference* ref) noexcept;

  const GovernorLimits& limits() const noexcept { return l_; }

 private:
  bool LimitDemands(const GovernorMeasurement& m, wbc::ControllerReference* r) noexcept;
  bool LimitHandForce(wbc::ControllerReference* r) noexcept;

  GovernorLimits l_;
  GovernorGains k_;
  Eigen::VectorXd arm_lower_;  // arm posture limits with the margin [rad]
  Eigen::VectorXd arm_upper_;
  double r_;
  int arm_offset_;
  double dt_;
  bool started_ = false;
  Eigen::Vector3d v_WG_ = Eigen::Vector3d::Zero();  // governed rates of the previous tick
  Eigen::Vector3d v_WE_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R_WE_ = Eigen::Quaterniond::Identity();
  bool wheels_disagree_ = false;  // this tick's wheel rates disagreed with its CoM velocity
  Eigen::Vector4d qd_wheel_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d suspension0_ = Eigen::Vector4d::Zero();
  // The CoM's offset from the wheel hubs' centre at Reset, heading frame [m].
  Eigen::Vector2d support0_H_ = Eigen::Vector2d::Zero();
  Eigen::Vector4d suspension_ = Eigen::Vector4d::Zero();
  // The hand's force row as governed on the previous tick: the regulated push [N] (0 with the
  // row off or bounding) and the unit axis (W), if the row was on.
  double hand_force_n_ = 0.0;
  Eigen::Vector3d hand_axis_W_ = Eigen::Vector3d::Zero();
  bool have_hand_axis_ = false;
};

}  // namespace wbcd
