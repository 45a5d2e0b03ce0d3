#pragma once
// Mission: the reference generator of one of the paper's runs (sec. 4.1), for the controller
// (wbc::ControllerReference) at any time t. Every mission drives straight along world x at the
// DriveProfile; the end-effector plan says what the arm does (hold, door, wall).
//
//   CoM (eq. 26)        the initial quadruped CoM moved along the path (its height is the
//                       reference: 0.4735 m with the nominal posture)
//   base orientation    the initial one (level), zero rate
//   wheels (eq. 27)     x(t) / r, v(t) / r, a(t) / r added to the initial angles (rolling
//                       without slip on flat ground: the paper's motion generator, sec. 3.4)
//   end effector (29)   the plan's pose; velocity and acceleration by central differences
//                       over h = 1 ms (the plan is smooth: minimum-jerk blends)
//   posture             the nominal posture with the arm's entries from ArmIk for the plan's
//                       target in the planned base frame (warm started tick to tick)
//
// Reference is noexcept and allocates nothing.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "planner/arm_ik.h"
#include "planner/end_effector_plan.h"
#include "wbc/controller/controller_io.h"
#include "wbc/model.h"

namespace wbcd::planner {

/// The robot at the start of the mission (from the initial configuration).
struct MissionStart {
  Eigen::Vector3d p_WG0 = Eigen::Vector3d::Zero();     ///< quadruped CoM [m]
  Pose X_WE0;                                          ///< end-effector pose
  Eigen::Vector4d q_wheel0 = Eigen::Vector4d::Zero();  ///< wheel angles LF RF LH RH [rad]
  Eigen::VectorXd posture;                             ///< nominal posture (na) [rad]
  double wheel_radius_m = 0.1;
  std::string end_effector_frame = "arm_ee";
};

/// IK residuals of a plan sampled over [0, duration]: where the arm cannot follow. The first
/// sample beyond the tolerances is the problem to fix (everything after it may follow from it);
/// the worst tells how far off the plan is.
struct ReachCheck {
  double worst_position_error_m = 0.0;
  double worst_rotation_error_rad = 0.0;
  double worst_time_s = 0.0;
  bool failed = false;                ///< some sample exceeds a tolerance
  double first_failure_time_s = 0.0;  ///< the first such sample [s]
  double first_position_error_m = 0.0;
  double first_rotation_error_rad = 0.0;
};

class Mission {
 public:
  /// Keeps `model`. Throws wbc::ConfigError for a bad start (sizes, frame).
  Mission(const wbc::Model& model, const Path& path, const MissionStart& start,
          std::unique_ptr<EndEffectorPlan> plan);

  /// The references at t [s]. ref must come from wbc::Controller::MakeReference.
  void Reference(double t, wbc::ControllerReference* ref) noexcept;

  /// Samples the plan every `step_s` over [0, duration_s] with the IK; a mission whose arm
  /// cannot follow its plan is a configuration error (CheckReach throws one naming the first
  /// time, its phase and residual beyond the tolerances [m, rad], then the worst).
  ReachCheck SampleReach(double duration_s, double step_s, double position_tol_m = 2e-3,
                         double rotation_tol_rad = 0.02);
  void CheckReach(double duration_s, double position_tol_m = 2e-3, double rotation_tol_rad = 0.02);

  const EndEffectorPlan& plan() const { return *plan_; }
  const Path& path() const { return path_; }
  /// The planned base pose at t (world): the frame the paper plots the arm in (Fig. 6c).
  Pose PlannedBase(double t) const { return Pose{path_.BaseAt(t), base_R_}; }
  /// The arm joints of the last Reference (6) [rad].
  const Eigen::VectorXd& arm_posture() const { return q_arm_; }
  const ArmIkResult& last_ik() const { return last_ik_; }

 private:
  Pose TargetInBase(double t) const;

  const wbc::Model& model_;
  Path path_;
  MissionStart start_;
  std::unique_ptr<EndEffectorPlan> plan_;
  Eigen::Quaterniond base_R_ = Eigen::Quaterniond::Identity();
  ArmIk ik_;
  Eigen::VectorXd q_arm_;
  ArmIkResult last_ik_;
};

}  // namespace wbcd::planner
